// Controller files (.gp): one (controller ...) form. See docs/gp-format.md.
#include "interp/interp.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace evo {
namespace {

/// Throws a ParseError positioned at `d`.
[[noreturn]] void fail_at(const std::string& file, const Datum& d, const std::string& message) {
  throw ParseError(file, d.line, d.column, message);
}

/// Canonical text of items [from, end) of a list, joined by single spaces.
std::string items_text(const Datum& list, size_t from) {
  std::string r;
  for (size_t i = from; i < list.items.size(); ++i) {
    if (i > from) r += ' ';
    r += print_datum(list.items[i]);
  }
  return r;
}

/// True if `s` reads back as exactly one symbol with the same text.
bool is_symbol_text(const std::string& s) {
  try {
    auto data = read_data(s);
    return data.size() == 1 && data[0].kind == Datum::Kind::Symbol && data[0].text == s;
  } catch (const ParseError&) {
    return false;
  }
}

}  // namespace

const char* const kNameRule =
    "non-empty, without spaces, control characters, parentheses, quotes, ';', ',', '#', '|' or '\\', and not a number";

bool is_name_text(std::string_view name) {
  if (name.empty()) return false;
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x21 || c == 0x7f) return false;
    switch (c) {
      case '(': case ')': case '"': case ';': case '\'': case '`': case ',': case '#': case '|': case '\\':
        return false;
      default:
        break;
    }
  }
  size_t i = 0;
  while (i < name.size() && (name[i] == '+' || name[i] == '-' || name[i] == '.')) ++i;
  if (i < name.size() && name[i] >= '0' && name[i] <= '9') return false;
  if (name == ".") return false;
  return is_symbol_text(std::string(name));
}

std::string quoted_name(std::string_view name) {
  std::string out = "\"";
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

namespace {

/// Requires `d` to be a symbol and returns its text.
const std::string& expect_symbol(const std::string& file, const Datum& d, const std::string& what) {
  if (d.kind != Datum::Kind::Symbol) fail_at(file, d, "expected " + what + ", found " + describe_datum(d));
  return d.text;
}

/// Fails at `form` if the (NAME ...) form `slot` points to was already read; else records it.
void read_once(const std::string& file, const Datum*& slot, const Datum& form, const std::string& name) {
  if (slot)
    fail_at(file, form, "repeated (" + name + " ...) form; the first is at line " + std::to_string(slot->line) +
                            ", column " + std::to_string(slot->column));
  slot = &form;
}

/// The one (controller ...) form of a file's data; ParseError for none, another form or
/// trailing data.
const Datum& controller_form(const std::string& file, const std::vector<Datum>& data, const ReadOptions& opt) {
  if (data.empty())
    throw ParseError(file, opt.first_line, opt.first_column, "expected a (controller ...) form, found no data");
  const Datum& top = data[0];
  if (top.kind != Datum::Kind::List || top.items.empty() || top.items[0].kind != Datum::Kind::Symbol ||
      top.items[0].text != "controller")
    fail_at(file, top, "expected a (controller ...) form, found " + describe_datum(top));
  if (data.size() > 1)
    fail_at(file, data[1], "trailing data after the controller form: expected end of input, found " + describe_datum(data[1]));
  return top;
}

/// Reads (operators NAME...) into f.operators.
void read_operators(const std::string& file, const Datum& form, ControllerFile& f) {
  const size_t nargs = form.items.size() - 1;
  if (nargs == 0) fail_at(file, form, "(operators NAME...) needs at least one operator name");
  for (size_t k = 1; k < form.items.size(); ++k) {
    const Datum& d = form.items[k];
    const std::string& name = expect_symbol(file, d, "an operator name");
    Op op;
    if (!find_primitive(name, &op))
      fail_at(file, d, "unknown operator " + name + "; known operators: " + primitive_names_text());
    for (const auto& seen : f.operators)
      if (seen == name) fail_at(file, d, "operator " + name + " listed twice");
    f.operators.push_back(name);
  }
}

/// Reads (constants LO HI) into f.const_min and f.const_max.
void read_constants(const std::string& file, const Datum& form, ControllerFile& f) {
  const size_t nargs = form.items.size() - 1;
  if (nargs != 2) fail_at(file, form, "(constants LO HI) takes two numbers, got " + std::to_string(nargs));
  for (size_t k = 1; k <= 2; ++k) {
    const Datum& d = form.items[k];
    if (d.kind != Datum::Kind::Number) fail_at(file, d, "expected a number, found " + describe_datum(d));
    if (!(std::fabs(d.number) <= kValueLimit))
      fail_at(file, d, "constant bound " + d.text + " is outside [-" + format_number(kValueLimit) + ", " +
                           format_number(kValueLimit) + "]");
  }
  f.const_min = form.items[1].number;
  f.const_max = form.items[2].number;
  if (f.const_min > f.const_max)
    fail_at(file, form.items[1], "(constants LO HI) needs LO <= HI, got " + form.items[1].text + " > " +
                                     form.items[2].text);
}

/// Reads (meta (KEY VALUE...)...) into f.meta, each value as canonical text.
void read_meta(const std::string& file, const Datum& form, ControllerFile& f) {
  for (size_t k = 1; k < form.items.size(); ++k) {
    const Datum& e = form.items[k];
    if (e.kind != Datum::Kind::List || e.items.empty() || e.items[0].kind != Datum::Kind::Symbol)
      fail_at(file, e, "expected a meta entry (KEY VALUE...), found " + describe_datum(e));
    f.meta.emplace_back(e.items[0].text, items_text(e, 1));
  }
}

/// The (dof NAME GENOME) forms of a file, in order: their genomes are read once the operator
/// set is known.
struct DofForms {
  std::vector<const Datum*> names;                // name datum of each dof, in order
  std::vector<const Datum*> genomes;              // genome datum of each dof, in order
  std::unordered_map<std::string, size_t> index;  // DOF name -> its index

  /// Reads one (dof NAME GENOME) form, its name into f.controller.dofs.
  void read(const std::string& file, const Datum& form, ControllerFile& f) {
    const size_t nargs = form.items.size() - 1;
    if (nargs != 2) fail_at(file, form, "(dof NAME GENOME) takes a name and a genome, got " + std::to_string(nargs) + " item(s)");
    const Datum& name_d = form.items[1];
    const std::string& name = expect_symbol(file, name_d, "a DOF name");
    // The writer's name rule, so that every file that reads writes back (the fuzz oracle).
    if (!is_name_text(name))
      fail_at(file, name_d, "bad DOF name " + quoted_name(name) + " (a name must be " + kNameRule + ")");
    // A hash of the names seen: linear in the DOF count (40,000 DOFs read in well under a second).
    auto [seen, fresh] = index.emplace(name, names.size());
    if (!fresh)
      fail_at(file, name_d, "duplicate dof " + name + "; first defined at line " +
                                std::to_string(names[seen->second]->line) + ", column " +
                                std::to_string(names[seen->second]->column));
    f.controller.dofs.push_back(name);
    names.push_back(&name_d);
    genomes.push_back(&form.items[2]);
  }
};

}  // namespace

ControllerFile read_controller_file(std::string_view text, const InputResolver& inputs_for, const ReadOptions& opt) {
  if (!inputs_for) throw UsageError("read_controller_file: no InputResolver given");
  return read_controller_file(
      text, FigureInputResolver([&](const std::string& creature, const std::optional<std::vector<std::string>>&) {
        return inputs_for(creature);
      }),
      opt);
}

ControllerFile read_controller_file(std::string_view text, const FigureInputResolver& inputs_for, const ReadOptions& opt) {
  const std::string& file = opt.file;
  const std::vector<Datum> data = read_data(text, opt);
  const Datum& top = controller_form(file, data, opt);

  ControllerFile f;
  const Datum* creature_form = nullptr;
  const Datum* sensors_form = nullptr;
  const Datum* operators_form = nullptr;
  const Datum* constants_form = nullptr;
  const Datum* meta_form = nullptr;
  DofForms dofs;
  for (size_t i = 1; i < top.items.size(); ++i) {
    const Datum& form = top.items[i];
    if (form.kind != Datum::Kind::List || form.items.empty() || form.items[0].kind != Datum::Kind::Symbol)
      fail_at(file, form, "expected a form such as (creature NAME) or (dof NAME GENOME), found " + describe_datum(form));
    const std::string& head = form.items[0].text;
    if (head == "creature") {
      read_once(file, creature_form, form, head);
      if (form.items.size() != 2)
        fail_at(file, form, "(creature NAME) takes one name, got " + std::to_string(form.items.size() - 1));
      f.creature = expect_symbol(file, form.items[1], "a creature name");
      if (!is_name_text(f.creature))
        fail_at(file, form.items[1],
                "bad creature name " + quoted_name(f.creature) + " (a name must be " + kNameRule + ")");
    } else if (head == "sensors") {
      read_once(file, sensors_form, form, head);
      std::vector<std::string> groups;
      for (size_t k = 1; k < form.items.size(); ++k) {
        const std::string g = expect_symbol(file, form.items[k], "a sensor group name");
        if (!is_name_text(g))
          fail_at(file, form.items[k], "bad sensor group name " + quoted_name(g) + " (a name must be " + kNameRule + ")");
        if (std::find(groups.begin(), groups.end(), g) != groups.end())
          fail_at(file, form.items[k], "sensor group " + g + " is given twice");
        groups.push_back(g);
      }
      f.sensors = std::move(groups);
    } else if (head == "operators") {
      read_once(file, operators_form, form, head);
      read_operators(file, form, f);
    } else if (head == "constants") {
      read_once(file, constants_form, form, head);
      read_constants(file, form, f);
    } else if (head == "dof") {
      dofs.read(file, form, f);
    } else if (head == "meta") {
      read_once(file, meta_form, form, head);
      read_meta(file, form, f);
    } else {
      fail_at(file, form.items[0],
              "unknown form (" + head + " ...); expected creature, sensors, operators, constants, dof or meta");
    }
  }

  if (!creature_form) fail_at(file, top, "missing (creature NAME) in the controller");
  if (!operators_form) fail_at(file, top, "missing (operators NAME...) in the controller");
  if (dofs.genomes.empty()) fail_at(file, top, "expected at least one (dof NAME GENOME) in the controller");
  if (!inputs_for) throw UsageError("read_controller_file: no InputResolver given");

  std::vector<std::string> inputs;
  try {
    inputs = inputs_for(f.creature, f.sensors);
  } catch (const UsageError& e) {
    if (sensors_form) fail_at(file, *sensors_form, "creature " + f.creature + " with these sensors: " + e.what());
    fail_at(file, creature_form->items[1], "unknown creature " + f.creature + ": " + e.what());
  }
  OperatorSet ops = file_operator_set(f, std::move(inputs));
  for (const Datum* g : dofs.genomes) f.controller.genomes.push_back(datum_to_genome(*g, ops, file));
  return f;
}

std::string canonical_meta_value(const std::string& key, const std::string& value) {
  if (!is_symbol_text(key)) throw UsageError("write_controller_file: bad meta key \"" + key + "\"");
  // A ';' outside a string would start a comment: the rest of the value would silently not be
  // read back.
  bool in_string = false;
  for (size_t i = 0; i < value.size(); ++i) {
    if (in_string && value[i] == '\\') ++i;
    else if (value[i] == '"') in_string = !in_string;
    else if (!in_string && value[i] == ';')
      throw UsageError("write_controller_file: meta " + key + " value \"" + value +
                       "\" holds a ';', which would start a comment in a .gp file; write it in a string");
  }
  try {
    Datum wrapper;
    wrapper.kind = Datum::Kind::List;
    wrapper.items = read_data(value);
    return items_text(wrapper, 0);
  } catch (const ParseError& e) {
    throw UsageError("write_controller_file: meta " + key + " value is not readable: " + e.what());
  }
}

OperatorSet file_operator_set(const ControllerFile& f, std::vector<std::string> inputs) {
  return make_operator_set(f.operators, std::move(inputs), f.const_min, f.const_max);
}

std::string write_controller_file(const ControllerFile& f, const OperatorSet& ops) {
  const Controller& c = f.controller;
  if (!is_name_text(f.creature))
    throw UsageError("write_controller_file: bad creature name " + quoted_name(f.creature) + " (a name must be " + kNameRule + ")");
  if (f.operators.empty()) throw UsageError("write_controller_file: no operators");
  if (c.dofs.empty()) throw UsageError("write_controller_file: no DOFs");
  if (c.dofs.size() != c.genomes.size())
    throw UsageError("write_controller_file: " + std::to_string(c.dofs.size()) + " DOF names but " +
                     std::to_string(c.genomes.size()) + " genomes");
  std::string out = "(controller\n  (creature " + f.creature + ")";
  if (f.sensors) {
    out += "\n  (sensors";
    std::unordered_set<std::string_view> groups;
    for (const std::string& g : *f.sensors) {
      if (!is_name_text(g))
        throw UsageError("write_controller_file: bad sensor group name " + quoted_name(g) + " (a name must be " + kNameRule + ")");
      if (!groups.insert(g).second) throw UsageError("write_controller_file: duplicate sensor group " + g);
      out += " " + g;
    }
    out += ")";
  }
  out += "\n  (operators";
  for (const auto& name : f.operators) {
    Op op;
    if (!find_primitive(name, &op)) throw UsageError("write_controller_file: unknown operator " + name);
    out += ' ';
    out += name;
  }
  out += ")\n  (constants " + format_number(f.const_min) + " " + format_number(f.const_max) + ")";
  std::unordered_set<std::string_view> seen;
  seen.reserve(c.dofs.size());
  for (size_t i = 0; i < c.dofs.size(); ++i) {
    if (!is_name_text(c.dofs[i]))
      throw UsageError("write_controller_file: bad DOF name " + quoted_name(c.dofs[i]) + " (a name must be " + kNameRule + ")");
    if (!seen.insert(c.dofs[i]).second) throw UsageError("write_controller_file: duplicate DOF " + c.dofs[i]);
    // Refuse what the reader would refuse: the file must read back.
    const int depth = c.genomes[i].depth();
    if (depth > kMaxGenomeDepth)
      throw UsageError("write_controller_file: the genome of DOF " + c.dofs[i] + " is " + std::to_string(depth) +
                       " levels deep; a .gp file holds genomes of at most " + std::to_string(kMaxGenomeDepth) +
                       " levels, so it could not be read back");
    out += "\n  (dof " + c.dofs[i] + " " + print_genome(c.genomes[i], ops) + ")";
  }
  if (!f.meta.empty()) {
    out += "\n  (meta";
    for (const auto& [key, value] : f.meta) {
      const std::string canonical = canonical_meta_value(key, value);
      out += "\n    (" + key + (canonical.empty() ? "" : " " + canonical) + ")";
    }
    out += ")";
  }
  out += ")\n";
  return out;
}

}  // namespace evo
