// evomotion xml: the thesis's controller file (appendix B), written and read.
//
// Genomes are flat postfix arrays and appendix B nests one element per node, so both
// directions walk the tree with an explicit stack.
#include <tinyxml2.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "xml/xml.hpp"

namespace evo::xml {

using detail::leaf_text;
using detail::parse_integer;
using detail::parse_real;
using detail::upper;
using tinyxml2::XMLElement;

XmlCreature xml_creature(const sim::CreatureDef& creature) {
  XmlCreature x;
  for (const sim::BodyDef& b : creature.bodies) x.bodies.push_back(b.name);
  x.body_joints.assign(creature.bodies.size(), std::string());
  for (const sim::JointDef& j : creature.joints)
    if (j.body2 >= 0 && static_cast<size_t>(j.body2) < creature.bodies.size()) x.body_joints[j.body2] = j.name;
  x.dofs = creature.dof_names();
  return x;
}

namespace {

/// The axis letters, indexed by appendix B's Axis.
constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};

/// Appendix B's node types.
constexpr const char* kTerminal = "TERMINAL";
constexpr const char* kVariable = "VARIABLE";

/// The Type of an application of `arity` arguments.
const char* apply_type(int arity) { return arity == 1 ? "UNARY" : arity == 2 ? "BINARY" : "TERNARY"; }

/// The child element names of a node of `arity` arguments, in argument order.
const std::array<const char*, 3>& child_names(int arity) {
  static const std::array<const char*, 3> unary = {"Child", "", ""};
  static const std::array<const char*, 3> binary = {"LeftChild", "RightChild", ""};
  static const std::array<const char*, 3> ternary = {"FirstChild", "SecondChild", "ThirdChild"};
  return arity == 1 ? unary : arity == 2 ? binary : ternary;
}

/// The Type of a genome node.
const char* node_type(const Node& n) {
  switch (n.kind) {
    case NodeKind::Const: return kTerminal;
    case NodeKind::Input: return kVariable;
    case NodeKind::Apply: break;
  }
  return apply_type(primitive(n.op).arity);
}

/// How an input slot is written: Function plus Axis/Joint, or Input for INPUT.
struct Sensor {
  std::string function;  ///< POSITION, ANGLE, TIME or INPUT
  int axis = -1;         ///< POSITION/ANGLE: 0..2
  int joint = -1;        ///< POSITION/ANGLE: body index
  std::string input;     ///< INPUT: the input's canonical name
};

/// The index of an axis letter, or -1.
int axis_index(std::string_view a) {
  for (size_t i = 0; i < kAxes.size(); ++i)
    if (a == kAxes[i]) return static_cast<int>(i);
  return -1;
}

/// Splits "(HEAD A B)" into its three words; false if `name` is not of that form.
bool split3(const std::string& name, std::string* head, std::string* a, std::string* b) {
  if (name.size() < 2 || name.front() != '(' || name.back() != ')') return false;
  std::vector<std::string> w;
  std::string cur;
  for (size_t i = 1; i + 1 < name.size(); ++i) {
    if (name[i] == ' ') {
      if (!cur.empty()) w.push_back(cur);
      cur.clear();
    } else {
      cur += name[i];
    }
  }
  if (!cur.empty()) w.push_back(cur);
  if (w.size() != 3) return false;
  *head = w[0], *a = w[1], *b = w[2];
  return true;
}

/// How the input `name` is written for `cr`.
Sensor sensor_of(const std::string& name, const XmlCreature& cr) {
  if (name == "time") return {"TIME", -1, -1, {}};
  std::string head, a, b;
  if (split3(name, &head, &a, &b)) {
    const int axis = axis_index(a);
    if (axis >= 0 && head == "pos") {
      for (size_t j = 0; j < cr.bodies.size(); ++j)
        if (cr.bodies[j] == b) return {"POSITION", axis, static_cast<int>(j), {}};
    } else if (axis >= 0 && head == "angle") {
      for (size_t j = 0; j < cr.body_joints.size(); ++j)
        if (!cr.body_joints[j].empty() && cr.body_joints[j] == b) return {"ANGLE", axis, static_cast<int>(j), {}};
    }
  }
  return {"INPUT", -1, -1, name};
}

/// Writes one text-only element.
void leaf(tinyxml2::XMLPrinter& p, const char* name, const std::string& text) {
  p.OpenElement(name);
  p.PushText(text.c_str());
  p.CloseElement();
}

/// Writes one NODE's fields (not its children).
void node_fields(tinyxml2::XMLPrinter& p, const Node& n, const char* parent, const OperatorSet& ops,
                 const XmlCreature& cr) {
  leaf(p, "Type", node_type(n));
  leaf(p, "Parent", parent);
  switch (n.kind) {
    case NodeKind::Const: leaf(p, "Value", format_number(n.value)); break;
    case NodeKind::Input: {
      const Sensor s = sensor_of(ops.inputs[n.slot], cr);
      leaf(p, "Function", s.function);
      if (s.axis >= 0) {
        leaf(p, "Axis", std::to_string(s.axis));
        leaf(p, "Joint", std::to_string(s.joint));
      }
      if (!s.input.empty()) leaf(p, "Input", s.input);
      break;
    }
    case NodeKind::Apply: leaf(p, "Function", detail::primitive_symbol(n.op)); break;
  }
}

/// Writes a genome's root NODE and everything under it, iteratively.
void write_genome(tinyxml2::XMLPrinter& p, const Genome& g, const OperatorSet& ops, const XmlCreature& cr) {
  struct Frame {
    size_t node;                    // index into g.nodes
    int next = 0;                   // next child to write
    std::array<size_t, 3> kids{};   // child root indices, in argument order
  };
  auto open = [&](size_t i, const char* parent) {
    Frame f{i};
    const Node& n = g.nodes[i];
    const int a = n.arity();
    size_t r = i;  // walk back from the last child
    for (int k = a - 1; k >= 0; --k) {
      r = (k == a - 1) ? i - 1 : f.kids[k + 1] - g.nodes[f.kids[k + 1]].length;
      f.kids[k] = r;
    }
    p.OpenElement("NODE");
    node_fields(p, n, parent, ops, cr);
    return f;
  };
  std::vector<Frame> stack;
  stack.push_back(open(g.nodes.size() - 1, "NULL"));
  while (!stack.empty()) {
    Frame& f = stack.back();
    const Node& n = g.nodes[f.node];
    if (f.next < n.arity()) {
      const int k = f.next++;
      const size_t child = f.kids[k];
      p.OpenElement(child_names(n.arity())[k]);
      Frame c = open(child, node_type(n));
      stack.push_back(c);  // f is not used after this
    } else {
      p.CloseElement();  // NODE
      stack.pop_back();
      if (!stack.empty()) p.CloseElement();  // the parent's child wrapper
    }
  }
}

/// Checks that `c` can be written; throws UsageError otherwise.
void check_writable(const Controller& c, const OperatorSet& ops) {
  if (c.dofs.size() != c.genomes.size())
    throw UsageError("write_controller_xml: " + std::to_string(c.dofs.size()) + " DOF names but " +
                     std::to_string(c.genomes.size()) + " genomes");
  for (size_t i = 0; i < c.genomes.size(); ++i) {
    if (c.dofs[i].empty()) throw UsageError("write_controller_xml: DOF " + std::to_string(i) + " has no name");
    c.genomes[i].validate(ops);
    const int d = c.genomes[i].depth();
    if (d > kMaxXmlGenomeDepth)
      throw UsageError("write_controller_xml: the genome of DOF " + c.dofs[i] + " has depth " + std::to_string(d) +
                       "; appendix B XML read by tinyxml2 holds at most depth " +
                       std::to_string(kMaxXmlGenomeDepth) + " (use the .gp format)");
  }
}

/// Writes one CONTROLLER element.
void write_one(tinyxml2::XMLPrinter& p, const Controller& c, const OperatorSet& ops, const XmlCreature& cr) {
  p.OpenElement("CONTROLLER");
  leaf(p, "Size", std::to_string(c.genomes.size()));
  for (size_t i = 0; i < c.genomes.size(); ++i) {
    p.OpenElement("GENOME");
    p.PushAttribute("dof", c.dofs[i].c_str());
    write_genome(p, c.genomes[i], ops, cr);
    p.CloseElement();
  }
  p.CloseElement();
}

// ---------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------

/// The fields a NODE may have, in the order NodeFields::at indexes them.
constexpr std::array<const char*, 13> kFields = {"Type",      "Parent",     "Function",  "Value",      "Axis",
                                                 "Joint",     "Input",      "Child",     "LeftChild",  "RightChild",
                                                 "FirstChild", "SecondChild", "ThirdChild"};
/// Index of the first child wrapper in kFields.
constexpr size_t kFirstWrapper = 7;

/// The reading of one file.
class ControllerReader {
 public:
  /// A reader for `file` building genomes over `ops` with `cr`'s sensors.
  ControllerReader(const std::string& file, const OperatorSet& ops, const XmlCreature& cr,
                   std::vector<Warning>& warnings)
      : file_(file), ops_(ops), cr_(cr), warnings_(warnings) {}

  /// Records a warning.
  void warn(int line, std::string message) { warnings_.push_back({file_, line, std::move(message)}); }
  /// Throws a ParseError.
  [[noreturn]] void fail(int line, const std::string& message) const { throw ParseError(file_, line, 1, message); }

  /// Reads one CONTROLLER element.
  ControllerXml controller(const XMLElement* ce) {
    ControllerXml out;
    out.line = ce->GetLineNum();
    out.declared_size = -1;
    const XMLElement* size = nullptr;
    int size_line = out.line;
    for (const XMLElement* e = ce->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      if (name == "Size") {
        if (size) fail(e->GetLineNum(), "<Size> given twice (first at line " + std::to_string(size->GetLineNum()) + ")");
        size = e;
        const std::string text = leaf_text(e, file_, &size_line);
        long long v = 0;
        if (!parse_integer(text, &v) || v < 0 || v > 1000000)
          fail(size_line, "Size: expected a non-negative integer, got '" + text + "'");
        out.declared_size = static_cast<int>(v);
      } else if (name == "GENOME") {
        const size_t index = out.controller.genomes.size();
        std::string dof = dof_name(e, index);
        for (size_t k = 0; k < out.controller.dofs.size(); ++k)
          if (out.controller.dofs[k] == dof)
            fail(e->GetLineNum(), "DOF '" + dof + "' has two GENOMEs (the other is GENOME " + std::to_string(k + 1) + ")");
        out.controller.genomes.push_back(genome(e));
        out.controller.dofs.push_back(std::move(dof));
      } else {
        warn(e->GetLineNum(), std::string("unknown element <") + e->Name() + "> in <CONTROLLER> ignored");
      }
    }
    if (out.controller.genomes.empty()) fail(out.line, "a <CONTROLLER> needs at least one <GENOME>");
    const int count = static_cast<int>(out.controller.genomes.size());
    if (!size)
      warn(out.line, "<CONTROLLER> has no <Size>");
    else if (out.declared_size != count)
      warn(size_line, "Size says " + std::to_string(out.declared_size) + " but the controller has " +
                          std::to_string(count) + (count == 1 ? " GENOME" : " GENOMEs"));
    return out;
  }

 private:
  /// The DOF name of GENOME number `index`: its dof attribute, else the creature's DOF.
  std::string dof_name(const XMLElement* e, size_t index) const {
    if (const char* a = e->Attribute("dof")) {
      const std::string d(detail::trim(a));
      if (d.empty()) fail(e->GetLineNum(), "GENOME: empty dof attribute");
      if (!is_name_text(d))
        fail(e->GetLineNum(), "GENOME: the dof attribute " + quoted_name(d) +
                                  " cannot be a DOF name (a name must be " + kNameRule + ")");
      return d;
    }
    if (index < cr_.dofs.size()) return cr_.dofs[index];
    fail(e->GetLineNum(), "GENOME " + std::to_string(index + 1) + " has no dof attribute and the creature has only " +
                              std::to_string(cr_.dofs.size()) + " DOFs");
  }

  /// The fields of one NODE element, by kFields index (nullptr when absent).
  struct Fields {
    std::array<const XMLElement*, kFields.size()> at{};
  };

  /// Collects a NODE's fields: repeats are errors, unknown elements warnings.
  Fields fields(const XMLElement* node) {
    Fields f;
    for (const XMLElement* e = node->FirstChildElement(); e; e = e->NextSiblingElement()) {
      size_t k = 0;
      while (k < kFields.size() && std::string_view(kFields[k]) != e->Name()) ++k;
      if (k == kFields.size()) {
        warn(e->GetLineNum(), std::string("unknown element <") + e->Name() + "> in <NODE> ignored");
      } else if (f.at[k]) {
        fail(e->GetLineNum(), std::string("<") + e->Name() + "> given twice in a NODE (first at line " +
                                  std::to_string(f.at[k]->GetLineNum()) + ")");
      } else {
        f.at[k] = e;
      }
    }
    return f;
  }

  /// The text of field k of a node, which must be present.
  std::string required(const Fields& f, size_t k, const XMLElement* node, const std::string& type, int* line) const {
    if (!f.at[k]) fail(node->GetLineNum(), type + " node has no <" + kFields[k] + ">");
    return leaf_text(f.at[k], file_, line);
  }

  /// An Axis or Joint integer in [0, n).
  int index_field(const Fields& f, size_t k, const XMLElement* node, const std::string& what, size_t n) const {
    int line = 0;
    const std::string text = required(f, k, node, what, &line);
    long long v = 0;
    if (!parse_integer(text, &v)) fail(line, std::string(kFields[k]) + ": expected an integer, got '" + text + "'");
    if (v < 0 || static_cast<size_t>(v) >= n)
      fail(line, std::string(kFields[k]) + ": " + text + " is out of range [0, " + std::to_string(n) + ")" +
                     (k == 5 ? " (the creature's bodies)" : ""));
    return static_cast<int>(v);
  }

  /// The input slot a VARIABLE node names.
  uint16_t variable(const Fields& f, const XMLElement* node) const {
    int line = 0;
    const std::string fn = upper(required(f, 2, node, kVariable, &line));
    std::string name;
    if (fn == "POSITION" || fn == "ANGLE") {
      const int axis = index_field(f, 4, node, kVariable + std::string(" ") + fn, kAxes.size());
      const int joint = index_field(f, 5, node, kVariable + std::string(" ") + fn, cr_.bodies.size());
      if (fn == "POSITION") {
        name = std::string("(pos ") + kAxes[axis] + " " + cr_.bodies[joint] + ")";
      } else {
        if (cr_.body_joints[joint].empty())
          fail(line_of_field(f, 5, node), "ANGLE: body " + std::to_string(joint) + " (" + cr_.bodies[joint] +
                                              ") is not attached to a parent by a joint");
        name = std::string("(angle ") + kAxes[axis] + " " + cr_.body_joints[joint] + ")";
      }
    } else if (fn == "TIME") {
      name = "time";
    } else if (fn == "INPUT") {
      int l = 0;
      name = required(f, 6, node, "VARIABLE INPUT", &l);
    } else {
      fail(line, "unknown VARIABLE Function '" + fn + "' (expected POSITION, ANGLE, TIME or INPUT)");
    }
    const int slot = ops_.input_index(name);
    if (slot < 0) fail(line, fn + " names " + name + ", which is not an input of the operator set");
    return static_cast<uint16_t>(slot);
  }

  /// Line of field k, or of the node if it is absent.
  static int line_of_field(const Fields& f, size_t k, const XMLElement* node) {
    return f.at[k] ? f.at[k]->GetLineNum() : node->GetLineNum();
  }

  /// One NODE read, its children still to come.
  struct Pending {
    Node node;                                 // kind, op/value/slot
    std::string type;                          // its Type, for its children's Parent
    std::array<const XMLElement*, 3> kids{};   // the child NODE elements
    int arity = 0;
    int next = 0;
  };

  /// Reads a NODE's own fields and finds its child NODEs. `parent` is the Type of its parent
  /// ("NULL" for a root).
  Pending node(const XMLElement* e, const std::string& parent) {
    const Fields f = fields(e);
    Pending p;
    int line = 0;
    if (!f.at[0]) fail(e->GetLineNum(), "NODE has no <Type>");
    const std::string type = upper(leaf_text(f.at[0], file_, &line));
    p.type = type;
    bool used[kFields.size()] = {};
    used[0] = used[1] = true;
    if (type == kTerminal) {
      int vl = 0;
      const std::string text = required(f, 3, e, type, &vl);
      double v = 0;
      if (!parse_real(text, &v)) fail(vl, "Value: expected a number, got '" + text + "'");
      if (std::fabs(v) > kValueLimit) fail(vl, "Value: " + text + " is outside [-1e12, 1e12]");
      p.node.kind = NodeKind::Const;
      p.node.value = v;
      used[3] = true;
    } else if (type == kVariable) {
      p.node.kind = NodeKind::Input;
      p.node.slot = variable(f, e);
      used[2] = used[4] = used[5] = used[6] = true;
    } else if (type == "UNARY" || type == "BINARY" || type == "TERNARY") {
      const int arity = type == "UNARY" ? 1 : type == "BINARY" ? 2 : 3;
      int fl = 0;
      const std::string sym = required(f, 2, e, type, &fl);
      Op op{};
      if (!detail::symbol_primitive(sym, &op)) fail(fl, "unknown Function '" + sym + "'");
      const int a = primitive(op).arity;
      if (a != arity) fail(fl, "Function " + sym + " takes " + std::to_string(a) + " argument" + (a == 1 ? "" : "s") +
                                   " but the node is " + type);
      if (!ops_.has(op)) fail(fl, "Function " + sym + " is not in the operator set");
      p.node.kind = NodeKind::Apply;
      p.node.op = op;
      p.arity = arity;
      used[2] = true;
      const std::array<const char*, 3>& names = child_names(arity);
      for (int k = 0; k < arity; ++k) {
        size_t w = kFirstWrapper;
        while (std::string_view(kFields[w]) != names[k]) ++w;
        used[w] = true;
        if (!f.at[w]) fail(e->GetLineNum(), type + " node has no <" + names[k] + ">");
        p.kids[k] = child_node(f.at[w]);
      }
    } else {
      fail(line, "unknown Type '" + type + "' (expected BINARY, UNARY, TERNARY, VARIABLE or TERMINAL)");
    }
    for (size_t k = 0; k < kFields.size(); ++k) {
      if (!f.at[k] || used[k]) continue;
      if (k >= kFirstWrapper) fail(f.at[k]->GetLineNum(), "a " + type + " node cannot have <" + kFields[k] + ">");
      warn(f.at[k]->GetLineNum(), std::string("<") + kFields[k] + "> has no meaning in a " + type + " node: ignored");
    }
    if (f.at[1]) {
      int pl = 0;
      const std::string said = upper(leaf_text(f.at[1], file_, &pl));
      if (said != parent) warn(pl, "Parent says " + said + " but the node's parent is " + parent);
    }
    return p;
  }

  /// The one NODE inside a child wrapper (or a GENOME).
  const XMLElement* child_node(const XMLElement* wrapper) {
    const XMLElement* found = nullptr;
    for (const XMLElement* e = wrapper->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (std::string_view(e->Name()) != "NODE") {
        warn(e->GetLineNum(), std::string("unknown element <") + e->Name() + "> in <" + wrapper->Name() + "> ignored");
        continue;
      }
      if (found) fail(e->GetLineNum(), std::string("<") + wrapper->Name() + "> holds more than one NODE");
      found = e;
    }
    if (!found) fail(wrapper->GetLineNum(), std::string("<") + wrapper->Name() + "> holds no NODE");
    return found;
  }

  /// Reads one GENOME element into a postfix genome, iteratively.
  Genome genome(const XMLElement* ge) {
    Genome g;
    std::vector<Pending> stack;
    stack.push_back(node(child_node(ge), "NULL"));
    while (!stack.empty()) {
      Pending& top = stack.back();
      if (top.next < top.arity) {
        const XMLElement* kid = top.kids[top.next++];
        const std::string parent = top.type;
        stack.push_back(node(kid, parent));  // top is not used after this
      } else {
        g.nodes.push_back(top.node);
        stack.pop_back();
      }
    }
    recompute_lengths(g);
    g.validate(ops_);
    return g;
  }

  const std::string& file_;
  const OperatorSet& ops_;
  const XmlCreature& cr_;
  std::vector<Warning>& warnings_;
};

}  // namespace

std::string write_controllers_xml(const std::vector<Controller>& cs, const OperatorSet& ops,
                                  const XmlCreature& creature) {
  for (const Controller& c : cs) check_writable(c, ops);
  tinyxml2::XMLPrinter p;
  p.PushDeclaration("xml version=\"1.0\" encoding=\"UTF-8\"");
  p.OpenElement("CONTROLLER-FILE");
  for (const Controller& c : cs) write_one(p, c, ops, creature);
  p.CloseElement();
  return std::string(p.CStr(), static_cast<size_t>(p.CStrSize() - 1));
}

std::string write_controller_xml(const Controller& c, const OperatorSet& ops, const XmlCreature& creature) {
  return write_controllers_xml({c}, ops, creature);
}

void write_controller_xml_file(const std::string& path, const Controller& c, const OperatorSet& ops,
                               const XmlCreature& creature) {
  write_file_atomic(path, write_controller_xml(c, ops, creature));
}

ControllerXmlFile read_controllers_xml(std::string_view text, const std::string& file, const OperatorSet& ops,
                                       const XmlCreature& creature) {
  tinyxml2::XMLDocument doc;
  const XMLElement* root = detail::parse_document(doc, text, file, "CONTROLLER-FILE");
  ControllerXmlFile out;
  ControllerReader r(file, ops, creature, out.warnings);
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::string_view(e->Name()) == "CONTROLLER")
      out.controllers.push_back(r.controller(e));
    else
      r.warn(e->GetLineNum(), std::string("unknown element <") + e->Name() + "> in <CONTROLLER-FILE> ignored");
  }
  if (out.controllers.empty()) throw ParseError(file, root->GetLineNum(), 1, "<CONTROLLER-FILE> holds no <CONTROLLER>");
  return out;
}

Controller read_controller_xml(std::string_view text, const std::string& file, const OperatorSet& ops,
                               const XmlCreature& creature, std::vector<Warning>* warnings) {
  ControllerXmlFile f = read_controllers_xml(text, file, ops, creature);
  if (f.controllers.size() != 1)
    throw ParseError(file, f.controllers[1].line, 1,
                     "expected one <CONTROLLER>, found " + std::to_string(f.controllers.size()));
  if (warnings) warnings->insert(warnings->end(), f.warnings.begin(), f.warnings.end());
  return std::move(f.controllers.front().controller);
}

Controller read_controller_xml_file(const std::string& path, const OperatorSet& ops, const XmlCreature& creature,
                                    std::vector<Warning>* warnings) {
  return read_controller_xml(read_file(path), path, ops, creature, warnings);
}

}  // namespace evo::xml
