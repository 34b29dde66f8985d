// The canonical printer: Genome -> text. See docs/gp-format.md.
#include "interp/interp.hpp"

#include <charconv>
#include <cmath>

namespace evo {

std::string format_number(double v) {
  if (!std::isfinite(v))
    throw UsageError(std::string("format_number: ") + (std::isnan(v) ? "nan" : "an infinity") +
                     " has no readable text (only finite numbers can be printed)");
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

Datum Datum::symbol(std::string name) {
  Datum d;
  d.kind = Kind::Symbol;
  d.text = std::move(name);
  return d;
}

Datum Datum::boolean(bool b) { return symbol(b ? "#t" : "#f"); }

Datum Datum::real(double v) {
  Datum d;
  d.kind = Kind::Number;
  d.number = v;
  d.text = format_number(v);
  if (d.text.find_first_not_of("-0123456789") == std::string::npos) d.text += ".0";
  return d;
}

Datum Datum::integer(long long v) {
  Datum d;
  d.kind = Kind::Number;
  d.number = static_cast<double>(v);
  d.text = std::to_string(v);
  return d;
}

Datum Datum::string(std::string chars) {
  Datum d;
  d.kind = Kind::String;
  d.text = std::move(chars);
  return d;
}

Datum Datum::list(std::vector<Datum> items) {
  Datum d;
  d.kind = Kind::List;
  d.items = std::move(items);
  return d;
}

Datum Datum::vector(std::vector<Datum> items) {
  Datum d = list(std::move(items));
  d.kind = Kind::Vector;
  return d;
}

bool Datum::is_integer_literal() const {
  if (kind != Kind::Number) return false;
  std::string_view t = text;
  if (!t.empty() && (t.front() == '-' || t.front() == '+')) t.remove_prefix(1);
  return !t.empty() && t.find_first_not_of("0123456789") == std::string_view::npos;
}

namespace {

/// Canonical text of a number datum: an integer written with digits only keeps every digit
/// (leading zeros dropped; the sign kept, "-0" included), so that a seed such as 2^64 - 1 in
/// the metadata reads back exactly; any other number is format_number's shortest text.
std::string number_text(const Datum& d) {
  if (!d.is_integer_literal()) return format_number(d.number);
  std::string_view t = d.text;
  const bool negative = t.front() == '-';
  if (t.front() == '-' || t.front() == '+') t.remove_prefix(1);
  const size_t first = t.find_first_not_of('0');
  if (first == std::string_view::npos) return negative ? "-0" : "0";  // "-0" reads as -0.0: keep its sign
  return (negative ? "-" : "") + std::string(t.substr(first));
}

/// A string datum's written form, with its escapes.
std::string string_text(const std::string& chars) {
  std::string out = "\"";
  for (char c : chars) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default: out += c;
    }
  }
  return out + '"';
}

}  // namespace

std::string print_datum(const Datum& root) {
  std::string out;
  struct Item {
    const Datum* d;  // nullptr: a pending ")"
    bool space;
  };
  std::vector<Item> stack{{&root, false}};
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    if (!it.d) {
      out += ')';
      continue;
    }
    if (it.space) out += ' ';
    const Datum& d = *it.d;
    switch (d.kind) {
      case Datum::Kind::Number: out += number_text(d); break;
      case Datum::Kind::Symbol: out += d.text; break;
      case Datum::Kind::String: out += string_text(d.text); break;
      case Datum::Kind::List:
      case Datum::Kind::Vector:
        out += d.kind == Datum::Kind::Vector ? "#(" : "(";
        stack.push_back({nullptr, false});
        for (size_t i = d.items.size(); i-- > 0;) stack.push_back({&d.items[i], i > 0});
        break;
    }
  }
  return out;
}

std::string describe_datum(const Datum& d) {
  switch (d.kind) {
    case Datum::Kind::List: return "a list";
    case Datum::Kind::Vector: return "a vector";
    case Datum::Kind::Number: return "the number " + d.text;
    case Datum::Kind::String: return "the string " + string_text(d.text);
    default: return "the symbol " + d.text;
  }
}

std::string print_genome(const Genome& g, const OperatorSet& ops) {
  if (g.nodes.empty()) throw UsageError("print_genome: empty genome");
  std::string out;
  // Prefix walk over the postfix array. An entry is a node index, or
  // kClose for a pending ")". Spaces go before every argument.
  constexpr size_t kClose = static_cast<size_t>(-1);
  struct Item {
    size_t index;
    bool space;
  };
  std::vector<Item> stack{{g.nodes.size() - 1, false}};
  std::vector<size_t> children;
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    if (it.index == kClose) {
      out += ')';
      continue;
    }
    if (it.space) out += ' ';
    const Node& n = g.nodes[it.index];
    switch (n.kind) {
      case NodeKind::Const:
        out += format_number(n.value);
        break;
      case NodeKind::Input:
        if (n.slot >= ops.inputs.size())
          throw UsageError("print_genome: input slot " + std::to_string(n.slot) + " outside the operator set's " +
                           std::to_string(ops.inputs.size()) + " inputs");
        out += ops.inputs[n.slot];
        break;
      case NodeKind::Apply: {
        const Primitive& p = primitive(n.op);
        out += '(';
        out += p.name;
        stack.push_back({kClose, false});
        // Children end at i-1, then before the previous child's subtree, ...: last to first.
        children.clear();
        size_t end = it.index;  // one past the current child's last node
        for (int k = 0; k < p.arity; ++k) {
          if (end == 0) throw UsageError("print_genome: inconsistent subtree lengths");
          size_t c = end - 1;
          children.push_back(c);
          uint32_t len = g.nodes[c].length;
          if (len == 0 || len > c + 1) throw UsageError("print_genome: inconsistent subtree lengths");
          end = c + 1 - len;
        }
        for (size_t c : children) stack.push_back({c, true});  // last child pushed first
        break;
      }
    }
  }
  return out;
}

}  // namespace evo
