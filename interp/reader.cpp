// The S-expression reader: text -> Datum -> Genome. See docs/gp-format.md.
//
// Both stages are iterative (explicit stacks), so hostile nesting gives a
// ParseError rather than a stack overflow.
#include "interp/interp.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace evo {
namespace {

/// A position in the text: byte offset plus 1-based line and column (in code points).
struct Pos {
  size_t offset = 0;
  int line = 1;
  int column = 1;
};

/// True for the bytes the reader treats as whitespace.
bool is_space(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

/// True for bytes that end an atom.
bool is_delimiter(unsigned char c) { return is_space(c) || c == '(' || c == ')' || c == ';' || c == '"'; }

/// True for the ASCII control characters the reader rejects (all but whitespace).
bool is_bad_control(unsigned char c) { return (c < 0x20 && !is_space(c)) || c == 0x7f; }

/// True if `s` matches sign? (digits ('.' digits?)? | '.' digits) ([eE] sign? digits)?.
bool valid_number_syntax(std::string_view s) {
  size_t i = 0, n = s.size();
  auto digits = [&] {
    size_t start = i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i;
    return i - start;
  };
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  size_t int_digits = digits();
  size_t frac_digits = 0;
  if (i < n && s[i] == '.') {
    ++i;
    frac_digits = digits();
  }
  if (int_digits + frac_digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

/// True if an atom is meant as a number: after any leading + - . characters comes a digit.
/// Such atoms must then be valid numbers; everything else is a symbol.
bool looks_numeric(std::string_view s) {
  size_t i = 0;
  while (i < s.size() && (s[i] == '+' || s[i] == '-' || s[i] == '.')) ++i;
  return i < s.size() && s[i] >= '0' && s[i] <= '9';
}

/// The character-level scanner: decodes and validates UTF-8 and tracks positions.
class Scanner {
 public:
  /// A scanner over `text`; the first character sits at opt.first_line/first_column.
  Scanner(std::string_view text, const ReadOptions& opt) : text_(text), opt_(opt) {
    pos_.line = opt.first_line;
    pos_.column = opt.first_column;
  }

  /// True at end of text.
  bool done() const { return pos_.offset >= text_.size(); }
  /// The current byte (only when !done()).
  unsigned char peek() const { return static_cast<unsigned char>(text_[pos_.offset]); }
  /// The byte after the current one, or 0 at the end.
  unsigned char peek_next() const {
    return pos_.offset + 1 < text_.size() ? static_cast<unsigned char>(text_[pos_.offset + 1]) : 0;
  }
  /// The current position.
  const Pos& pos() const { return pos_; }
  /// The text between two offsets.
  std::string_view slice(size_t from, size_t to) const { return text_.substr(from, to - from); }

  /// Throws a ParseError at `p`.
  [[noreturn]] void fail(const Pos& p, const std::string& message) const {
    throw ParseError(opt_.file, p.line, p.column, message);
  }

  /// Moves past one character (a whole UTF-8 sequence), validating it.
  void advance() {
    unsigned char c = peek();
    if (c < 0x80) {
      if (is_bad_control(c)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "unexpected control character U+%04X", static_cast<unsigned>(c));
        fail(pos_, buf);
      }
      ++pos_.offset;
      if (c == '\n') {
        ++pos_.line;
        pos_.column = 1;
      } else {
        ++pos_.column;
      }
      return;
    }
    size_t len = utf8_length(pos_.offset);
    pos_.offset += len;
    ++pos_.column;
  }

 private:
  /// Length of the valid UTF-8 sequence starting at `at` (lead byte >= 0x80), or throws.
  size_t utf8_length(size_t at) const {
    auto byte = [&](size_t k) -> int {
      return at + k < text_.size() ? static_cast<unsigned char>(text_[at + k]) : -1;
    };
    int b0 = byte(0);
    size_t len = 0;
    int lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (b0 >= 0xC2 && b0 <= 0xDF) {
      len = 2;
    } else if (b0 >= 0xE0 && b0 <= 0xEF) {
      len = 3;
      if (b0 == 0xE0) lo = 0xA0;  // no overlong forms
      if (b0 == 0xED) hi = 0x9F;  // no surrogates
    } else if (b0 >= 0xF0 && b0 <= 0xF4) {
      len = 4;
      if (b0 == 0xF0) lo = 0x90;  // no overlong forms
      if (b0 == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
    } else {
      bad(b0, b0 >= 0x80 && b0 <= 0xBF ? "unexpected continuation byte"
                                       : (b0 == 0xC0 || b0 == 0xC1) ? "overlong encoding"
                                                                    : "byte never valid in UTF-8");
    }
    for (size_t k = 1; k < len; ++k) {
      int b = byte(k);
      if (b < 0) bad(b0, "truncated sequence at end of input");
      int l = k == 1 ? lo : 0x80, h = k == 1 ? hi : 0xBF;
      if (b < l || b > h) {
        if (k == 1 && b >= 0x80 && b <= 0xBF)
          bad(b0, b0 == 0xED ? "encoded surrogate" : (b0 == 0xF4 ? "code point above U+10FFFF" : "overlong encoding"));
        bad(b0, "truncated sequence");
      }
    }
    return len;
  }

  /// Throws the invalid-UTF-8 error for the sequence at the current position.
  [[noreturn]] void bad(int b0, const char* why) const {
    char buf[128];
    std::snprintf(buf, sizeof buf, "invalid UTF-8 (%s; byte 0x%02X at byte offset %zu)", why, b0, pos_.offset);
    fail(pos_, buf);
  }

  std::string_view text_;
  const ReadOptions& opt_;
  Pos pos_;
};

/// Result of reading: the data and where the text ended.
struct ReadResult {
  std::vector<Datum> data;
  Pos end;
};

/// Turns one atom's text into a Number or Symbol datum (or throws at `at`).
Datum make_atom(const Scanner& s, std::string_view text, const Pos& at) {
  Datum d;
  d.line = at.line;
  d.column = at.column;
  d.text = std::string(text);
  if (!looks_numeric(text)) {
    d.kind = Datum::Kind::Symbol;
    return d;
  }
  d.kind = Datum::Kind::Number;
  if (!valid_number_syntax(text))
    s.fail(at, "bad number " + d.text + ": expected digits with an optional sign, decimal point and exponent");
  std::string_view body = text;
  if (body.front() == '+') body.remove_prefix(1);
  double v = 0.0;
  auto r = std::from_chars(body.data(), body.data() + body.size(), v);
  if (r.ec == std::errc::result_out_of_range || (r.ec == std::errc() && !std::isfinite(v)))
    s.fail(at, "number " + d.text + " is out of range (expected a finite double)");
  if (r.ec != std::errc() || r.ptr != body.data() + body.size())
    s.fail(at, "bad number " + d.text);
  d.number = v;
  return d;
}

/// Reads the string literal starting at the '"' at `at` (escapes \\ \" \n \t \r).
Datum read_string(Scanner& s, const Pos& at) {
  Datum d;
  d.kind = Datum::Kind::String;
  d.line = at.line;
  d.column = at.column;
  s.advance();
  for (;;) {
    if (s.done()) s.fail(at, "unclosed string: expected a closing \" before end of input");
    const unsigned char c = s.peek();
    const Pos here = s.pos();
    if (c == '"') {
      s.advance();
      return d;
    }
    if (c == '\\') {
      s.advance();
      const unsigned char e = s.done() ? 0 : s.peek();
      const char* escaped = e == '\\' ? "\\" : e == '"' ? "\"" : e == 'n' ? "\n" : e == 't' ? "\t" : e == 'r' ? "\r" : nullptr;
      if (!escaped) s.fail(here, "unknown escape in a string: expected \\\\, \\\", \\n, \\t or \\r");
      d.text += escaped;
      s.advance();
      continue;
    }
    s.advance();  // validates UTF-8 and control characters
    d.text += s.slice(here.offset, s.pos().offset);
  }
}

/// The iterative reader behind read_data. With `arities`, it also notes the lists that go past
/// their operator's arity, for the unclosed-"(" message; a read that ends with a list open is
/// read again with them (so a text that reads pays nothing for the notes).
ReadResult read_all(const std::string_view whole, const ReadOptions& opt, bool arities = false) {
  std::string_view text = whole;
  // A UTF-8 byte order mark at the start is accepted and skipped (as BVH and XML readers do);
  // the first character after it is at the first line and column.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  Scanner s(text, opt);
  ReadResult out;
  std::vector<Datum> open;  // lists not yet closed, outermost first
  // A .gp section form ((dof ...), (meta ...), ...) that starts inside another form rather
  // than directly in the top-level one: the likeliest place of a missing ")". The first
  // such list still open there, and where the section starts.
  Pos suspect_open, suspect_section;
  std::string suspect_head;
  // Indentation: a "(" that begins a line at column C while a list opened on an earlier line at
  // column C or further right is still open contradicts the layout (the list should have been
  // closed before it). The first such place, its innermost contradicting list, is the likely
  // place of a missing ")" in any hand-written S-expression (genomes, .gp files, sidecars).
  // open_max_column[i] is the largest column of open[0..i], so the check is O(1) per line.
  Pos indent_open, indent_line;
  bool indent_found = false;
  std::vector<int> open_max_column;
  int last_token_line = 0;
  // Arity: a list headed by a primitive's name (sin, +, iflz, ...) that receives more arguments
  // than the primitive takes has most likely swallowed what follows it because its ")" is
  // missing right after its last argument; on one line, where the layout says nothing, this is
  // the likely place. open_arity[i] is the arity of open[i]'s head (-1: not a primitive, or no
  // head yet), open_item_end[i] where open[i]'s last item ended. Each list that goes past its
  // arity is remembered once, at its first argument too many; they are only used when a "("
  // stays open (a balanced text's wrong arities are datum_to_genome's errors).
  struct Overrun {
    Pos form;       // the list's "("
    std::string op; // its head
    int arity = 0;
    Pos after;      // where its last admitted argument ends: the likely place of the ")"
    Pos extra;      // where its first argument too many starts
  };
  std::vector<Overrun> overruns;
  std::vector<int> open_arity;
  std::vector<Pos> open_item_end;
  auto emit = [&](Datum&& d) {
    if (open.empty()) {
      out.data.push_back(std::move(d));
      return;
    }
    Datum& list = open.back();
    if (!arities) {
      list.items.push_back(std::move(d));
      return;
    }
    if (list.items.empty()) {
      Op op;
      if (d.kind == Datum::Kind::Symbol && find_primitive(d.text, &op)) open_arity.back() = primitive(op).arity;
    } else if (open_arity.back() >= 0 && list.items.size() == static_cast<size_t>(open_arity.back()) + 1) {
      Overrun o;
      o.form.line = list.line;
      o.form.column = list.column;
      o.op = list.items[0].text;
      o.arity = open_arity.back();
      o.after = open_item_end.back();
      o.extra.line = d.line;
      o.extra.column = d.column;
      overruns.push_back(std::move(o));
    }
    list.items.push_back(std::move(d));
    open_item_end.back() = s.pos();
  };
  while (!s.done()) {
    unsigned char c = s.peek();
    Pos at = s.pos();
    if (is_space(c)) {
      s.advance();
    } else if (c == ';') {
      while (!s.done() && s.peek() != '\n') s.advance();
    } else if (c == '"') {
      last_token_line = at.line;
      emit(read_string(s, at));
    } else if (c == '(' || (c == '#' && s.peek_next() == '(')) {
      if (static_cast<long>(open.size()) >= static_cast<long>(opt.max_depth))
        s.fail(at, "nesting deeper than the limit of " + std::to_string(opt.max_depth) + " levels");
      if (!indent_found && at.line != last_token_line && !open.empty() && open_max_column.back() >= at.column) {
        // Every open list was opened on an earlier line (this "(" begins its line).
        size_t k = open.size();
        while (open[k - 1].column < at.column) --k;
        indent_open.line = open[k - 1].line;
        indent_open.column = open[k - 1].column;
        indent_line = at;
        indent_found = true;
      }
      last_token_line = at.line;
      Datum d;
      d.kind = c == '#' ? Datum::Kind::Vector : Datum::Kind::List;
      d.line = at.line;
      d.column = at.column;
      if (c == '#') s.advance();
      open_max_column.push_back(open.empty() ? at.column : std::max(open_max_column.back(), at.column));
      if (arities) {
        open_arity.push_back(-1);
        open_item_end.push_back(at);
      }
      open.push_back(std::move(d));
      s.advance();
    } else if (c == ')') {
      if (open.empty()) s.fail(at, "unexpected \")\": no list is open here");
      last_token_line = at.line;
      Datum d = std::move(open.back());
      open.pop_back();
      open_max_column.pop_back();
      if (arities) {
        open_arity.pop_back();
        open_item_end.pop_back();
      }
      s.advance();
      emit(std::move(d));
    } else {
      last_token_line = at.line;
      size_t from = at.offset;
      while (!s.done() && !is_delimiter(s.peek())) s.advance();
      const std::string_view atom = s.slice(from, s.pos().offset);
      // Name an invisible byte order mark instead of printing it inside a symbol.
      if (atom.find("\xEF\xBB\xBF") != std::string_view::npos)
        s.fail(at, "a byte order mark (U+FEFF) inside the text; it is accepted only at the very start");
      if (suspect_head.empty() && open.size() >= 3 && open.back().items.empty() &&
          (atom == "dof" || atom == "meta" || atom == "creature" || atom == "operators" || atom == "constants")) {
        const Datum& enclosing = open[open.size() - 2];
        suspect_open.line = enclosing.line;
        suspect_open.column = enclosing.column;
        suspect_section.line = open.back().line;
        suspect_section.column = open.back().column;
        suspect_head = atom;
      }
      emit(make_atom(s, atom, at));
    }
  }
  if (!open.empty() && !arities) return read_all(whole, opt, true);  // throws, with the arities
  if (!open.empty()) {
    // Where the other rules place the missing ")" (the form at `from`, open up to `until`), a
    // list inside that form that goes past its arity before `until` is the more precise place;
    // of several, the one whose argument too many comes first.
    const bool by_section = !suspect_head.empty();
    Pos from, until;
    if (by_section) {
      from = suspect_open;
      until = suspect_section;
    } else if (indent_found) {
      from = indent_open;
      until = indent_line;
    } else {
      from.line = std::numeric_limits<int>::min();
      until.line = std::numeric_limits<int>::max();
    }
    auto before = [](const Pos& a, const Pos& b) { return a.line < b.line || (a.line == b.line && a.column < b.column); };
    const Overrun* best = nullptr;
    for (const Overrun& o : overruns)
      if (!before(o.form, from) && before(o.extra, until) && (!best || before(o.extra, best->extra))) best = &o;
    if (best) {
      static const char* const kOrdinal[] = {"1st", "2nd", "3rd", "4th"};
      const std::string where =
          by_section ? "; a form is still open where (" + suspect_head + " starts at line " +
                           std::to_string(suspect_section.line) + ", column " + std::to_string(suspect_section.column)
          : indent_found ? "; a form is still open at line " + std::to_string(indent_line.line) + ", column " +
                               std::to_string(indent_line.column) + ", where a form starts indented no further than it"
                         : "; a list is still open at the end of the input";
      s.fail(best->after, "unclosed \"(\": expected \")\" after the " + std::to_string(best->arity) + " argument" +
                              (best->arity == 1 ? "" : "s") + " of " + best->op + ": " + best->op + " takes " +
                              std::to_string(best->arity) + ", but the (" + best->op + " opened at line " +
                              std::to_string(best->form.line) + ", column " + std::to_string(best->form.column) +
                              " goes on to a " + kOrdinal[std::min(best->arity, 3)] + " argument at line " +
                              std::to_string(best->extra.line) + ", column " + std::to_string(best->extra.column) +
                              where);
    }
  }
  if (!open.empty() && !suspect_head.empty()) {
    s.fail(suspect_open, "unclosed \"(\": the form opened here is still open where (" + suspect_head +
                             " starts at line " + std::to_string(suspect_section.line) + ", column " +
                             std::to_string(suspect_section.column) + "; expected \")\" before it");
  }
  if (!open.empty() && indent_found) {
    s.fail(indent_open, "unclosed \"(\": the form opened here is still open at line " +
                            std::to_string(indent_line.line) + ", column " + std::to_string(indent_line.column) +
                            ", where a form starts indented no further than this one; expected \")\" before it");
  }
  if (!open.empty()) {
    const Datum& d = open.back();
    Pos p;
    p.line = d.line;
    p.column = d.column;
    s.fail(p, "unclosed \"(\" opened at line " + std::to_string(d.line) + ", column " +
                  std::to_string(d.column) + ": expected \")\" before end of input");
  }
  out.end = s.pos();
  return out;
}

/// The operator names of a set, space separated.
std::string list_operators(const OperatorSet& ops) {
  std::string r;
  for (Op op : ops.ops) {
    if (!r.empty()) r += ' ';
    r += primitive(op).name;
  }
  return r.empty() ? "(none)" : r;
}

/// Up to `limit` input names of a set, preferring those whose text starts with `prefix`.
std::string list_inputs(const OperatorSet& ops, const std::string& prefix, size_t limit = 12) {
  std::vector<const std::string*> chosen;
  for (const auto& in : ops.inputs)
    if (!prefix.empty() && in.compare(0, prefix.size(), prefix) == 0 && chosen.size() < limit) chosen.push_back(&in);
  for (const auto& in : ops.inputs)
    if ((prefix.empty() || in.compare(0, prefix.size(), prefix) != 0) && chosen.size() < limit) chosen.push_back(&in);
  if (chosen.empty()) return "(none)";
  std::string r;
  for (const auto* in : chosen) {
    if (!r.empty()) r += ", ";
    r += *in;
  }
  if (ops.inputs.size() > chosen.size()) r += ", ... (" + std::to_string(ops.inputs.size()) + " in all)";
  return r;
}

/// Canonical text of a flat list of symbols/numbers, or empty if an item is a list.
std::string flat_list_text(const Datum& d) {
  std::string r = "(";
  for (size_t i = 0; i < d.items.size(); ++i) {
    const Datum& it = d.items[i];
    if (it.kind != Datum::Kind::Number && it.kind != Datum::Kind::Symbol) return {};
    if (i) r += ' ';
    r += it.kind == Datum::Kind::Number ? format_number(it.number) : it.text;
  }
  return r + ")";
}

/// True for the symbols people use for non-finite numbers.
bool is_nonfinite_spelling(const std::string& s) {
  std::string l;
  for (char c : s) l += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (!l.empty() && (l[0] == '+' || l[0] == '-')) l.erase(0, 1);
  return l == "nan" || l == "inf" || l == "infinity" || l == "inf.0" || l == "nan.0";
}

}  // namespace

std::vector<Datum> read_data(std::string_view text, const ReadOptions& opt) { return read_all(text, opt).data; }

Genome datum_to_genome(const Datum& root, const OperatorSet& ops, const std::string& file) {
  auto fail = [&](const Datum& d, const std::string& msg) -> void { throw ParseError(file, d.line, d.column, msg); };
  Genome g;
  struct Frame {
    const Datum* d;     // an application list
    size_t next;        // next argument item to visit (1-based items)
    size_t start;       // g.nodes.size() when the frame began
    Op op;
  };
  std::vector<Frame> stack;

  // Emits a terminal for `d`, or pushes a frame for an application.
  auto visit = [&](const Datum& d) {
    Node n;
    if (d.kind == Datum::Kind::Number) {
      if (!(std::fabs(d.number) <= kValueLimit))
        fail(d, "constant " + d.text + " is outside [-" + format_number(kValueLimit) + ", " +
                    format_number(kValueLimit) + "]");
      n.kind = NodeKind::Const;
      n.value = d.number;
      g.nodes.push_back(n);
      return;
    }
    if (d.kind == Datum::Kind::Symbol) {
      int slot = ops.input_index(d.text);
      if (slot >= 0) {
        n.kind = NodeKind::Input;
        n.slot = static_cast<uint16_t>(slot);
        g.nodes.push_back(n);
        return;
      }
      Op op;
      if (find_primitive(d.text, &op))
        fail(d, "operator " + d.text + " used as a terminal: expected (" + d.text + " ...) with " +
                    std::to_string(primitive(op).arity) + " argument(s), a number or an input");
      std::string hint = is_nonfinite_spelling(d.text) ? " (non-finite numbers are not allowed)" : "";
      fail(d, "unknown input " + d.text + hint + "; known inputs: " + list_inputs(ops, ""));
    }
    if (d.kind != Datum::Kind::List)
      fail(d, "expected an operator application, a number or an input, found " + describe_datum(d));
    // A list.
    if (d.items.empty()) fail(d, "empty list: expected an operator application or an input");
    const Datum& head = d.items[0];
    Op op;
    if (head.kind == Datum::Kind::Symbol && find_primitive(head.text, &op) && ops.has(op)) {
      int arity = primitive(op).arity;
      int got = static_cast<int>(d.items.size()) - 1;
      if (got != arity)
        fail(d, head.text + " expects " + std::to_string(arity) + " argument" + (arity == 1 ? "" : "s") +
                    ", got " + std::to_string(got));
      stack.push_back(Frame{&d, 1, g.nodes.size(), op});
      return;
    }
    std::string text = flat_list_text(d);
    if (!text.empty()) {
      int slot = ops.input_index(text);
      if (slot >= 0) {
        n.kind = NodeKind::Input;
        n.slot = static_cast<uint16_t>(slot);
        g.nodes.push_back(n);
        return;
      }
    }
    if (head.kind != Datum::Kind::Symbol)
      fail(head, "expected an operator at the head of the list; operators: " + list_operators(ops));
    // Does the head look like the start of some input name, e.g. "(pos ..."?
    std::string prefix = "(" + head.text + " ";
    bool input_like = false;
    for (const auto& in : ops.inputs)
      if (in.compare(0, prefix.size(), prefix) == 0 || in == "(" + head.text + ")") input_like = true;
    if (input_like)
      fail(d, "unknown input " + (text.empty() ? std::string("(" + head.text + " ...)") : text) +
                  "; known inputs: " + list_inputs(ops, prefix));
    std::string note = find_primitive(head.text, &op) ? " (not in this operator set)" : "";
    fail(head, "unknown operator " + head.text + note + "; operators: " + list_operators(ops));
  };

  visit(root);
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (f.next < f.d->items.size()) {
      const Datum& child = f.d->items[f.next++];
      visit(child);  // may push (invalidating f)
      continue;
    }
    Node n;
    n.kind = NodeKind::Apply;
    n.op = f.op;
    n.length = static_cast<uint32_t>(g.nodes.size() - f.start + 1);
    g.nodes.push_back(n);
    stack.pop_back();
  }
  return g;
}

Genome read_genome(std::string_view text, const OperatorSet& ops, const ReadOptions& opt) {
  ReadResult r = read_all(text, opt);
  if (r.data.empty()) throw ParseError(opt.file, r.end.line, r.end.column, "expected a genome, found end of input");
  if (r.data.size() > 1) {
    const Datum& extra = r.data[1];
    throw ParseError(opt.file, extra.line, extra.column,
                     "trailing data after the genome: expected end of input, found " +
                         (extra.kind == Datum::Kind::List ? std::string("a list") : extra.text));
  }
  return datum_to_genome(r.data[0], ops, opt.file);
}

}  // namespace evo
