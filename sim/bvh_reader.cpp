// BVH reading: the HIERARCHY and MOTION sections of a .bvh file into a BvhSkeleton.
//
// The text is read line by line; each line is split into whitespace-separated
// tokens (spaces, tabs, a CR before the LF) with 1-based character columns.
// The hierarchy is parsed with an explicit stack of open blocks, so nesting
// depth never reaches the C++ stack. Format subset and errors: docs/sim.md.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

constexpr int kMaxDepth = 1000;  // deeper hierarchies are rejected

struct Token {
  std::string_view text;
  int column = 1;
};

// Splits a text into lines and lines into tokens, tracking line numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);  // UTF-8 byte order mark
  }
  // Reads the next line; false at end of text.
  bool next() {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line_ = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    tokens_.clear();
    int column = 1;
    size_t i = 0;
    while (i < line_.size()) {
      const char c = line_[i];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
        ++i;
        ++column;
        continue;
      }
      const size_t start = i;
      const int start_col = column;
      while (i < line_.size() && !(line_[i] == ' ' || line_[i] == '\t' || line_[i] == '\r' || line_[i] == '\v' ||
                                   line_[i] == '\f')) {
        if ((static_cast<unsigned char>(line_[i]) & 0xC0) != 0x80) ++column;  // count characters, not bytes
        ++i;
      }
      tokens_.push_back({line_.substr(start, i - start), start_col});
    }
    end_column_ = column;
    return true;
  }
  int number() const { return number_; }
  const std::vector<Token>& tokens() const { return tokens_; }
  int end_column() const { return end_column_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  std::string_view line_;
  int number_ = 0;
  int end_column_ = 1;
  std::vector<Token> tokens_;
};

// A token stream over lines for the hierarchy, with access to the rest of the current line.
class Cursor {
 public:
  Cursor(std::string_view text, const std::string& file) : lines_(text), file_(file) {}

  [[noreturn]] void fail(int line, int column, const std::string& msg) const {
    throw evo::ParseError(file_, line, column, msg);
  }
  [[noreturn]] void fail_at(const Token& t, const std::string& msg) const { fail(tok_line_, t.column, msg); }

  // Advances to the next non-empty line if the current one is used up; false at end of text.
  bool more() {
    while (idx_ >= lines_.tokens().size()) {
      if (!lines_.next()) return false;
      idx_ = 0;
      tok_line_ = lines_.number();
    }
    return true;
  }
  // The next token (more() must be true).
  const Token& peek() const { return lines_.tokens()[idx_]; }
  Token take() { return lines_.tokens()[idx_++]; }
  // Tokens left on the current line (after the cursor).
  size_t left_on_line() const { return lines_.tokens().size() - idx_; }
  int line() const { return tok_line_; }
  int end_column() const { return lines_.end_column(); }
  int lines_read() const { return lines_.number(); }
  // Moves to the next line even if tokens are left (callers check first).
  LineReader& raw() { return lines_; }
  void drop_line() { idx_ = lines_.tokens().size(); }
  const std::string& file() const { return file_; }

 private:
  LineReader lines_;
  const std::string& file_;
  size_t idx_ = 0;
  int tok_line_ = 0;
};

std::string quoted(std::string_view s) {
  std::string q(1, '\'');  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "'" + std::string
  q.append(s);
  q.push_back('\'');
  return q;
}

// Parses a finite double; throws at the token on a bad or non-finite number.
double parse_number(const Cursor& cur, int line, const Token& t, const char* what) {
  std::string_view s = t.text;
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || s[0] == '+' || p != s.data() + s.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    cur.fail(line, t.column, std::string("bad number ") + quoted(t.text) + " in " + what);
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves v untouched: strtod tells overflow (HUGE_VAL) from underflow (harmless, ~0).
    v = std::strtod(std::string(s).c_str(), nullptr);
    if (std::fabs(v) > 1.0) cur.fail(line, t.column, "number " + quoted(t.text) + " is out of range in " + what);
  }
  if (!std::isfinite(v)) cur.fail(line, t.column, "non-finite number " + quoted(t.text) + " in " + what);
  return v;
}

bool find_channel(std::string_view s, BvhChannel* out) {
  static constexpr BvhChannel all[] = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition,
                                       BvhChannel::Xrotation, BvhChannel::Yrotation, BvhChannel::Zrotation};
  for (BvhChannel c : all)
    if (bvh_channel_name(c) == s) {
      *out = c;
      return true;
    }
  return false;
}

// One open block on the parse stack: a ROOT/JOINT (joint >= 0) or an End Site (joint = owner, end_site = true).
struct Block {
  int joint = -1;
  bool end_site = false;
  bool has_offset = false;
  bool has_channels = false;
  int line = 0;  // line of the keyword that opened the block
};

std::string block_name(const BvhSkeleton& s, const Block& b) {
  if (b.end_site) return "End Site of " + quoted(s.joints[static_cast<size_t>(b.joint)].name);
  return (s.joints[static_cast<size_t>(b.joint)].parent < 0 ? "ROOT " : "JOINT ") +
         quoted(s.joints[static_cast<size_t>(b.joint)].name);
}

// Reads "ROOT name" / "JOINT name" through its opening brace; returns the new joint's index.
int open_joint(Cursor& cur, BvhSkeleton& s, const Token& keyword, int parent, std::set<std::string>& names) {
  const int line = cur.line();
  std::string name;
  while (cur.left_on_line() > 0 && cur.peek().text != "{") {
    if (!name.empty()) name += ' ';
    name += cur.take().text;
  }
  if (name.empty()) cur.fail(line, keyword.column, std::string(keyword.text) + " needs a name");
  if (name.find_first_of("{}") != std::string::npos)
    cur.fail(line, keyword.column, "joint name " + quoted(name) + " contains a brace");
  if (!names.insert(name).second) cur.fail(line, keyword.column, "duplicate joint name " + quoted(name));
  if (cur.left_on_line() == 0) {
    if (!cur.more()) cur.fail(cur.lines_read(), cur.end_column(), "unexpected end of file: expected '{' after " +
                                                                      std::string(keyword.text) + " " + quoted(name));
  }
  if (cur.peek().text != "{")
    cur.fail_at(cur.peek(), "expected '{' after " + std::string(keyword.text) + " " + quoted(name) + ", found " +
                                quoted(cur.peek().text));
  cur.take();
  BvhJoint j;
  j.name = name;
  j.parent = parent;
  j.line = line;
  s.joints.push_back(std::move(j));
  return static_cast<int>(s.joints.size()) - 1;
}

Vec3 read_offset(Cursor& cur, const Token& keyword) {
  const int line = cur.line();
  double v[3];
  for (int i = 0; i < 3; ++i) {
    if (cur.left_on_line() == 0) cur.fail(line, cur.end_column(), "OFFSET needs 3 numbers, found " + std::to_string(i));
    if (cur.peek().text == "}")
      cur.fail_at(cur.peek(), "OFFSET needs 3 numbers, found " + std::to_string(i));
    v[i] = parse_number(cur, line, cur.take(), "OFFSET");
  }
  (void)keyword;
  return {v[0], v[1], v[2]};
}

void read_channels(Cursor& cur, const Token& keyword, BvhJoint& j) {
  const int line = cur.line();
  if (cur.left_on_line() == 0) cur.fail(line, cur.end_column(), "CHANNELS needs a count");
  const Token count_tok = cur.take();
  int count = -1;
  const auto [p, ec] = std::from_chars(count_tok.text.data(), count_tok.text.data() + count_tok.text.size(), count);
  if (ec != std::errc() || p != count_tok.text.data() + count_tok.text.size() || count < 0 || count > 6)
    cur.fail_at(count_tok, "bad channel count " + quoted(count_tok.text) + " (expected 0 to 6)");
  std::vector<BvhChannel> ch;
  while (cur.left_on_line() > 0 && cur.peek().text != "}") {
    const Token t = cur.take();
    BvhChannel c{};
    if (!find_channel(t.text, &c))
      cur.fail_at(t, "bad channel name " + quoted(t.text) +
                         " (expected Xposition Yposition Zposition Xrotation Yrotation Zrotation)");
    for (BvhChannel seen : ch)
      if (seen == c) cur.fail_at(t, "channel " + quoted(t.text) + " repeated");
    ch.push_back(c);
  }
  if (static_cast<int>(ch.size()) != count)
    cur.fail(line, count_tok.column,
             "CHANNELS declares " + std::to_string(count) + " channels but lists " + std::to_string(ch.size()));
  (void)keyword;
  j.channels = std::move(ch);
}

// The HIERARCHY section, up to and including the root's closing brace.
void read_hierarchy(Cursor& cur, BvhSkeleton& s) {
  if (!cur.more()) cur.fail(1, 1, "empty file: expected HIERARCHY");
  {
    const Token t = cur.take();
    if (t.text != "HIERARCHY") cur.fail_at(t, "expected HIERARCHY, found " + quoted(t.text));
  }
  if (!cur.more()) cur.fail(cur.lines_read(), cur.end_column(), "unexpected end of file: expected ROOT");
  std::set<std::string> names;
  {
    const Token t = cur.take();
    if (t.text != "ROOT") cur.fail_at(t, "expected ROOT, found " + quoted(t.text));
    open_joint(cur, s, t, -1, names);
  }
  std::vector<Block> stack;
  stack.push_back({0, false, false, false, s.joints[0].line});
  while (!stack.empty()) {
    if (!cur.more())
      cur.fail(cur.lines_read(), cur.end_column(),
               "unexpected end of file: " + block_name(s, stack.back()) + " opened at line " +
                   std::to_string(stack.back().line) + " is not closed (missing '}')");
    const Token t = cur.take();
    Block& b = stack.back();
    BvhJoint& j = s.joints[static_cast<size_t>(b.joint)];
    if (t.text == "}") {
      if (!b.has_offset) cur.fail_at(t, block_name(s, b) + " has no OFFSET");
      if (!b.end_site && !b.has_channels) cur.fail_at(t, block_name(s, b) + " has no CHANNELS");
      stack.pop_back();
    } else if (t.text == "OFFSET") {
      if (b.has_offset) cur.fail_at(t, "second OFFSET in " + block_name(s, b));
      const Vec3 v = read_offset(cur, t);
      (b.end_site ? j.end_site : j.offset) = v;
      b.has_offset = true;
    } else if (t.text == "CHANNELS") {
      if (b.end_site) cur.fail_at(t, "an End Site has no CHANNELS");
      if (b.has_channels) cur.fail_at(t, "second CHANNELS in " + block_name(s, b));
      read_channels(cur, t, j);
      b.has_channels = true;
    } else if (t.text == "JOINT") {
      if (b.end_site) cur.fail_at(t, "an End Site cannot contain a JOINT");
      if (static_cast<int>(stack.size()) >= kMaxDepth)
        cur.fail_at(t, "hierarchy nested deeper than " + std::to_string(kMaxDepth) + " joints");
      const int parent = b.joint;
      const int idx = open_joint(cur, s, t, parent, names);
      stack.push_back({idx, false, false, false, s.joints[static_cast<size_t>(idx)].line});
    } else if (t.text == "End") {
      const int line = cur.line();
      if (b.end_site) cur.fail_at(t, "an End Site cannot contain an End Site");
      if (cur.left_on_line() == 0 || cur.peek().text != "Site")
        cur.fail_at(t, "expected 'Site' after 'End'");
      cur.take();
      if (j.has_end_site) cur.fail_at(t, "second End Site in " + block_name(s, b));
      if (cur.left_on_line() == 0 && !cur.more())
        cur.fail(cur.lines_read(), cur.end_column(), "unexpected end of file: expected '{' after End Site");
      if (cur.peek().text != "{")
        cur.fail_at(cur.peek(), "expected '{' after End Site, found " + quoted(cur.peek().text));
      cur.take();
      j.has_end_site = true;
      stack.push_back({b.joint, true, false, false, line});
    } else if (t.text == "MOTION" || t.text == "ROOT") {
      cur.fail_at(t, "expected '}' to close " + block_name(s, b) + " (opened at line " + std::to_string(b.line) +
                         ") before " + std::string(t.text));
    } else if (t.text == "{") {
      cur.fail_at(t, "unexpected '{' in " + block_name(s, b));
    } else {
      cur.fail_at(t, "unknown keyword " + quoted(t.text) + " in " + block_name(s, b) +
                         " (expected OFFSET, CHANNELS, JOINT, End Site or '}')");
    }
  }
}

// The MOTION section: header lines and exactly `frames` rows, then only blank lines.
void read_motion(Cursor& cur, BvhSkeleton& s) {
  if (!cur.more()) cur.fail(cur.lines_read(), cur.end_column(), "unexpected end of file: expected MOTION");
  {
    const Token t = cur.take();
    if (t.text == "ROOT") cur.fail_at(t, "only one ROOT is supported");
    if (t.text != "MOTION") cur.fail_at(t, "expected MOTION after the hierarchy, found " + quoted(t.text));
    if (cur.left_on_line() > 0) cur.fail_at(cur.peek(), "unexpected " + quoted(cur.peek().text) + " after MOTION");
  }
  // Frames: N
  if (!cur.more()) cur.fail(cur.lines_read(), cur.end_column(), "unexpected end of file: expected 'Frames:'");
  int frames_line = 0;
  Token frames_tok;
  {
    const Token t = cur.take();
    if (t.text != "Frames:") cur.fail_at(t, "expected 'Frames:', found " + quoted(t.text));
    frames_line = cur.line();
    if (cur.left_on_line() == 0) cur.fail(frames_line, cur.end_column(), "'Frames:' needs a count");
    frames_tok = cur.take();
    long n = -1;
    const auto [p, ec] = std::from_chars(frames_tok.text.data(), frames_tok.text.data() + frames_tok.text.size(), n);
    if (ec != std::errc() || p != frames_tok.text.data() + frames_tok.text.size() || n < 0 || n > 100000000)
      cur.fail_at(frames_tok, "bad frame count " + quoted(frames_tok.text));
    s.frames = static_cast<int>(n);
    if (cur.left_on_line() > 0) cur.fail_at(cur.peek(), "unexpected " + quoted(cur.peek().text) + " after the frame count");
  }
  // Frame Time: T
  if (!cur.more()) cur.fail(cur.lines_read(), cur.end_column(), "unexpected end of file: expected 'Frame Time:'");
  {
    const Token t = cur.take();
    if (t.text != "Frame" || cur.left_on_line() == 0 || cur.peek().text != "Time:")
      cur.fail_at(t, "expected 'Frame Time:', found " + quoted(t.text));
    cur.take();
    const int line = cur.line();
    if (cur.left_on_line() == 0) cur.fail(line, cur.end_column(), "'Frame Time:' needs a number");
    const Token v = cur.take();
    s.frame_time = parse_number(cur, line, v, "Frame Time");
    if (!(s.frame_time > 0.0)) cur.fail(line, v.column, "Frame Time must be positive");
    if (cur.left_on_line() > 0) cur.fail_at(cur.peek(), "unexpected " + quoted(cur.peek().text) + " after the frame time");
  }
  const int nch = s.channel_count();
  if (s.frames > 0 && nch == 0) cur.fail(frames_line, frames_tok.column, "motion rows given for a hierarchy with no channels");
  s.motion.clear();
  // Reserve what the header promises only up to a bound: a file may claim 1e8 frames of 18
  // channels (12.7 GB) and hold three rows. Beyond the bound the vector grows with the rows
  // the file really has, and a short file fails below with "the file ends after ...".
  constexpr size_t kReserveCap = size_t{1} << 20;  // values (8 MB)
  s.motion.reserve(std::min(static_cast<size_t>(s.frames) * static_cast<size_t>(nch), kReserveCap));
  int rows = 0;
  LineReader& lines = cur.raw();
  while (lines.next()) {
    const auto& toks = lines.tokens();
    if (toks.empty()) continue;
    if (rows == s.frames)
      cur.fail(lines.number(), toks[0].column,
               "trailing text after the last of " + std::to_string(s.frames) + " motion rows (Frames: says " +
                   std::to_string(s.frames) + ")");
    if (static_cast<int>(toks.size()) < nch)
      cur.fail(lines.number(), lines.end_column(),
               "motion row " + std::to_string(rows + 1) + " has " + std::to_string(toks.size()) + " values, expected " +
                   std::to_string(nch));
    if (static_cast<int>(toks.size()) > nch)
      cur.fail(lines.number(), toks[static_cast<size_t>(nch)].column,
               "motion row " + std::to_string(rows + 1) + " has " + std::to_string(toks.size()) + " values, expected " +
                   std::to_string(nch));
    for (const Token& t : toks) s.motion.push_back(parse_number(cur, lines.number(), t, "motion data"));
    ++rows;
  }
  if (rows < s.frames)
    cur.fail(frames_line, frames_tok.column,
             "Frames: says " + std::to_string(s.frames) + " but the file ends after " + std::to_string(rows) +
                 " motion rows (line " + std::to_string(lines.number()) + ")");
}

}  // namespace

std::string_view bvh_channel_name(BvhChannel c) {
  switch (c) {
    case BvhChannel::Xposition: return "Xposition";
    case BvhChannel::Yposition: return "Yposition";
    case BvhChannel::Zposition: return "Zposition";
    case BvhChannel::Xrotation: return "Xrotation";
    case BvhChannel::Yrotation: return "Yrotation";
    case BvhChannel::Zrotation: return "Zrotation";
  }
  return "?";
}

bool bvh_is_rotation(BvhChannel c) {
  return c == BvhChannel::Xrotation || c == BvhChannel::Yrotation || c == BvhChannel::Zrotation;
}

int bvh_channel_axis(BvhChannel c) {
  switch (c) {
    case BvhChannel::Xposition:
    case BvhChannel::Xrotation: return 0;
    case BvhChannel::Yposition:
    case BvhChannel::Yrotation: return 1;
    case BvhChannel::Zposition:
    case BvhChannel::Zrotation: return 2;
  }
  return 0;
}

int BvhSkeleton::channel_count() const {
  size_t n = 0;
  for (const BvhJoint& j : joints) n += j.channels.size();
  return static_cast<int>(n);
}

int BvhSkeleton::joint_index(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<int> BvhSkeleton::children(int j) const {
  std::vector<int> out;
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].parent == j) out.push_back(static_cast<int>(i));
  return out;
}

BvhSkeleton read_bvh(std::string_view text, const std::string& file) {
  BvhSkeleton s;
  Cursor cur(text, file);
  read_hierarchy(cur, s);
  read_motion(cur, s);
  return s;
}

BvhSkeleton read_bvh_file(const std::string& path) { return read_bvh(evo::read_file(path), path); }

}  // namespace evo::sim
