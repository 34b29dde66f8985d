// The appendix B controller reader and writer.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "xml/xml.hpp"
#include "tests/xml/xml_test_util.hpp"

using evo::xml::read_controller_xml;
using evo::xml::read_controllers_xml;
using evo::xml::write_controller_xml;
using xml_test::line_of;
using xml_test::parse_error;
using xml_test::replaced;

namespace {

/// The Sims creature's sensor mapping.
const evo::xml::XmlCreature& sims() {
  static const evo::xml::XmlCreature c = evo::xml::xml_creature(evo::sim::sims_creature());
  return c;
}

/// The thesis's operators over the Sims creature's inputs.
const evo::OperatorSet& sims_ops() {
  static const evo::OperatorSet ops = evo::thesis_operators(evo::sim::sims_creature().inputs());
  return ops;
}

/// Appendix B's example, verbatim from the thesis.
std::string appendix_b() { return evo::read_file(xml_test::data("thesis-controller.xml")); }

/// A one-genome CONTROLLER-FILE around the NODE text `node`.
std::string one_node(const std::string& node) {
  return "<CONTROLLER-FILE>\n<CONTROLLER>\n<Size>1</Size>\n<GENOME dof=\"d\">\n" + node +
         "\n</GENOME>\n</CONTROLLER>\n</CONTROLLER-FILE>\n";
}

/// A TERMINAL node with value `v`.
std::string terminal(const std::string& v) { return "<NODE><Type>TERMINAL</Type><Value>" + v + "</Value></NODE>"; }

/// The one genome of a one-node file, printed.
std::string read_one(const std::string& text, const evo::OperatorSet& ops = sims_ops()) {
  const evo::Controller c = read_controller_xml(text, "t.xml", ops, sims());
  REQUIRE(c.genomes.size() == 1);
  return evo::print_genome(c.genomes[0], ops);
}

/// A controller of one DOF named "d" holding `text` read over `ops`.
evo::Controller single(const std::string& text, const evo::OperatorSet& ops = sims_ops()) {
  return evo::Controller{{"d"}, {evo::read_genome(text, ops)}};
}

}  // namespace

TEST_CASE("the sensor mapping of the Sims creature", "[controller]") {
  const evo::xml::XmlCreature& c = sims();
  CHECK(c.bodies ==
        std::vector<std::string>{"root", "left-upper-arm", "left-forearm", "right-upper-arm", "right-forearm"});
  CHECK(c.body_joints == std::vector<std::string>{"", "left-shoulder", "left-elbow", "right-shoulder", "right-elbow"});
  CHECK(c.dofs == evo::sim::sims_creature().dof_names());
}

TEST_CASE("appendix B's example loads to (* (abs (pos y root)) (abs 2))", "[controller]") {
  const std::string path = xml_test::data("thesis-controller.xml");
  const evo::xml::ControllerXmlFile f = read_controllers_xml(appendix_b(), path, sims_ops(), sims());
  REQUIRE(f.controllers.size() == 1);
  const evo::xml::ControllerXml& x = f.controllers[0];
  CHECK(x.declared_size == 6);
  REQUIRE(x.controller.genomes.size() == 1);
  // Without a dof attribute, GENOME i is the creature's DOF i.
  CHECK(x.controller.dofs == std::vector<std::string>{"left-shoulder-z"});
  CHECK(evo::print_genome(x.controller.genomes[0], sims_ops()) == "(* (abs (pos y root)) (abs 2))");
  // The excerpt claims 6 genomes but holds 1: a warning, not an error.
  REQUIRE(f.warnings.size() == 1);
  CHECK(f.warnings[0].message == "Size says 6 but the controller has 1 GENOME");
  CHECK(f.warnings[0].line == line_of(appendix_b(), "<Size>"));

  std::vector<evo::xml::Warning> w;
  const evo::Controller c = evo::xml::read_controller_xml_file(path, sims_ops(), sims(), &w);
  CHECK(c == x.controller);
  CHECK(w.size() == 1);
}

TEST_CASE("CRLF line ends and tabs read the same", "[controller]") {
  const std::string text = xml_test::crlf_tabs(appendix_b());
  REQUIRE(text.find("\r\n") != std::string::npos);
  REQUIRE(text.find('\t') != std::string::npos);
  CHECK(read_one(text) == "(* (abs (pos y root)) (abs 2))");
  const std::string bad = replaced(text, "<Value>2</Value>", "<Value>\r\n\t two \r\n</Value>");
  const evo::ParseError e = parse_error([&] { read_one(bad); });
  CHECK(e.line() == line_of(bad, "two"));
  CHECK(e.message() == "Value: expected a number, got 'two'");
}

TEST_CASE("200 random controllers round-trip through appendix B XML", "[controller][roundtrip]") {
  const evo::sim::CreatureDef cr = evo::sim::sims_creature();
  evo::OperatorSet ops = sims_ops();
  ops.ops.push_back(evo::Op::Sin);  // an extension primitive, written as SIN
  evo::Limits limits;
  limits.max = 40;
  evo::Rng rng(7);
  size_t nodes = 0, inputs = 0, ternary = 0;
  for (size_t i = 0; i < 200; ++i) {
    const evo::Controller c = evo::random_controller(rng, cr.dof_names(), ops, limits, i);
    const std::string text = write_controller_xml(c, ops, sims());
    std::vector<evo::xml::Warning> w;
    const evo::Controller back = read_controller_xml(text, "rt.xml", ops, sims(), &w);
    INFO(text);
    REQUIRE(back == c);
    CHECK(w.empty());
    CHECK(write_controller_xml(back, ops, sims()) == text);
    for (const evo::Genome& g : c.genomes)
      for (const evo::Node& n : g.nodes) {
        ++nodes;
        inputs += n.kind == evo::NodeKind::Input;
        ternary += n.kind == evo::NodeKind::Apply && n.op == evo::Op::Iflz;
      }
  }
  // The sample covers sensors and ternaries, not just constants.
  CHECK(nodes > 2000);
  CHECK(inputs > 100);
  CHECK(ternary > 20);
}

TEST_CASE("the writer follows appendix B's layout", "[controller]") {
  const evo::Controller c = single("(* (abs (pos y root)) (abs 2))");
  const std::string text = write_controller_xml(c, sims_ops(), sims());
  CHECK(text.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<CONTROLLER-FILE>\n    <CONTROLLER>\n"
                   "        <Size>1</Size>\n        <GENOME dof=\"d\">\n            <NODE>\n"
                   "                <Type>BINARY</Type>\n                <Parent>NULL</Parent>\n"
                   "                <Function>*</Function>\n                <LeftChild>\n",
                   0) == 0);
  CHECK(text.find("<Type>VARIABLE</Type>\n                                <Parent>UNARY</Parent>\n"
                  "                                <Function>POSITION</Function>\n"
                  "                                <Axis>1</Axis>\n"
                  "                                <Joint>0</Joint>") != std::string::npos);
  CHECK(text.find("<Type>TERMINAL</Type>\n                                <Parent>UNARY</Parent>\n"
                  "                                <Value>2</Value>") != std::string::npos);
}

TEST_CASE("argument order: LeftChild/RightChild and FirstChild/SecondChild/ThirdChild", "[controller]") {
  SECTION("binary") {
    const std::string text = one_node(
        "<NODE><Type>BINARY</Type><Function>-</Function>"
        "<RightChild>" + terminal("2") + "</RightChild><LeftChild>" + terminal("5") + "</LeftChild></NODE>");
    CHECK(read_one(text) == "(- 5 2)");
  }
  SECTION("ternary: IFLZ returns SecondChild when FirstChild < 0, else ThirdChild") {
    const std::string text = one_node(
        "<NODE><Type>TERNARY</Type><Function>IFLZ</Function>"
        "<FirstChild>" + terminal("-1") + "</FirstChild><SecondChild>" + terminal("3") +
        "</SecondChild><ThirdChild>" + terminal("4") + "</ThirdChild></NODE>");
    const evo::Controller c = read_controller_xml(text, "", sims_ops(), sims());
    CHECK(evo::print_genome(c.genomes[0], sims_ops()) == "(iflz -1 3 4)");
    const std::vector<double> in(sims_ops().inputs.size(), 0.0);
    CHECK(evo::eval_reference(c.genomes[0], in.data()) == 3.0);
    // And the writer uses the same names.
    const std::string out = write_controller_xml(c, sims_ops(), sims());
    CHECK(out.find("<FirstChild>") < out.find("<SecondChild>"));
    CHECK(out.find("<SecondChild>") < out.find("<ThirdChild>"));
    CHECK(out.find("<Value>-1</Value>") < out.find("<Value>3</Value>"));
  }
  SECTION("GT, LT, > and < as functions") {
    const std::string node = "<NODE><Type>BINARY</Type><Function>@F@</Function><LeftChild>" + terminal("1") +
                             "</LeftChild><RightChild>" + terminal("2") + "</RightChild></NODE>";
    CHECK(read_one(one_node(replaced(node, "@F@", "GT"))) == "(> 1 2)");
    CHECK(read_one(one_node(replaced(node, "@F@", "lt"))) == "(< 1 2)");
    CHECK(read_one(one_node(replaced(node, "@F@", "&gt;"))) == "(> 1 2)");
    CHECK(read_one(one_node(replaced(node, "@F@", "&lt;"))) == "(< 1 2)");
    const std::string out = write_controller_xml(single("(< 1 (> 2 3))"), sims_ops(), sims());
    CHECK(out.find("<Function>LT</Function>") != std::string::npos);
    CHECK(out.find("<Function>GT</Function>") != std::string::npos);
  }
}

TEST_CASE("sensors: POSITION and ANGLE by Axis and Joint, TIME and INPUT extensions", "[controller]") {
  SECTION("ANGLE Axis a Joint j is the angle of the joint attaching body j") {
    const std::string node =
        "<NODE><Type>VARIABLE</Type><Function>ANGLE</Function><Axis>@A@</Axis><Joint>@J@</Joint></NODE>";
    CHECK(read_one(one_node(replaced(replaced(node, "@A@", "2"), "@J@", "1"))) == "(angle z left-shoulder)");
    CHECK(read_one(one_node(replaced(replaced(node, "@A@", "1"), "@J@", "3"))) == "(angle y right-shoulder)");
    CHECK(read_one(one_node(replaced(replaced(node, "@A@", "1"), "@J@", "4"))) == "(angle y right-elbow)");
    const std::string out = write_controller_xml(single("(angle y left-elbow)"), sims_ops(), sims());
    CHECK(out.find("<Function>ANGLE</Function>\n                <Axis>1</Axis>\n                <Joint>2</Joint>") !=
          std::string::npos);
  }
  SECTION("POSITION") {
    const std::string node =
        "<NODE><Type>VARIABLE</Type><Function>position</Function><Axis> 2 </Axis><Joint> 4 </Joint></NODE>";
    CHECK(read_one(one_node(node)) == "(pos z right-forearm)");
  }
  SECTION("TIME and INPUT") {
    const evo::OperatorSet ops = evo::make_operator_set({"+", "*"}, {"time", "x", "(pos y root)"});
    const evo::Controller c = single("(+ time (* x (pos y root)))", ops);
    const std::string out = write_controller_xml(c, ops, sims());
    CHECK(out.find("<Function>TIME</Function>") != std::string::npos);
    CHECK(out.find("<Function>INPUT</Function>") != std::string::npos);
    CHECK(out.find("<Input>x</Input>") != std::string::npos);
    CHECK(out.find("<Function>POSITION</Function>") != std::string::npos);
    CHECK(read_controller_xml(out, "", ops, sims()) == c);
  }
  SECTION("an angle that is not a DOF of the creature is not an input") {
    const std::string text = one_node(
        "<NODE><Type>VARIABLE</Type><Function>ANGLE</Function><Axis>0</Axis><Joint>1</Joint></NODE>");
    const evo::ParseError e = parse_error([&] { read_one(text); });
    CHECK(e.message() == "ANGLE names (angle x left-shoulder), which is not an input of the operator set");
    CHECK(e.line() == 5);
  }
}

TEST_CASE("constants round-trip bit for bit", "[controller]") {
  for (const char* v : {"0.1", "-0", "1e-300", "-4.999999999999999", "5e11", "3.141592653589793", "-1e12"}) {
    INFO(v);
    const evo::Controller c = single(v);
    const evo::Controller back = read_controller_xml(write_controller_xml(c, sims_ops(), sims()), "", sims_ops(), sims());
    CHECK(back == c);
  }
}

TEST_CASE("bad controller XML is an error at its line", "[controller]") {
  struct Case {
    std::string from, to, message, at;  // `at`: text on the expected line (default `to`)
    int delta = 0;                      // expected line = line of `at` + delta
  };
  const std::vector<Case> cases = {
      {"<Type>UNARY</Type>", "<Type>QUATERNARY</Type>",
       "unknown Type 'QUATERNARY' (expected BINARY, UNARY, TERNARY, VARIABLE or TERMINAL)", ""},
      {"<Value>2</Value>", "<Value>two</Value>", "Value: expected a number, got 'two'", ""},
      {"<Value>2</Value>", "<Value>1e13</Value>", "Value: 1e13 is outside [-1e12, 1e12]", ""},
      {"<Value>2</Value>", "<Value>nan</Value>", "Value: expected a number, got 'nan'", ""},
      {"<Value>2</Value>", "", "TERMINAL node has no <Value>", "<Type>TERMINAL</Type>", -1},
      {"<Function>*</Function>", "<Function>POW</Function>", "unknown Function 'POW'", ""},
      {"<Function>*</Function>", "<Function>ABS</Function>", "Function ABS takes 1 argument but the node is BINARY", ""},
      {"<Function>*</Function>", "<Function>MIN</Function>", "Function MIN is not in the operator set", ""},
      {"<Function>*</Function>", "", "BINARY node has no <Function>", "<Type>BINARY</Type>", -1},
      {"<Function>POSITION</Function>", "<Function>VELOCITY</Function>",
       "unknown VARIABLE Function 'VELOCITY' (expected POSITION, ANGLE, TIME or INPUT)", ""},
      {"<Axis>1</Axis>", "<Axis>3</Axis>", "Axis: 3 is out of range [0, 3)", ""},
      {"<Axis>1</Axis>", "<Axis>y</Axis>", "Axis: expected an integer, got 'y'", ""},
      {"<Joint>0</Joint>", "<Joint>5</Joint>", "Joint: 5 is out of range [0, 5) (the creature's bodies)", ""},
      {"<Joint>0</Joint>", "", "VARIABLE POSITION node has no <Joint>", "<Type>VARIABLE</Type>", -1},
      {"<Function>POSITION</Function>", "<Function>ANGLE</Function>",
       "ANGLE: body 0 (root) is not attached to a parent by a joint", "<Joint>0</Joint>"},
      {"<Type>VARIABLE</Type>", "", "NODE has no <Type>", "<Function>POSITION</Function>", -3},
      {"<Value>2</Value>", "<Value>2</Value><Value>3</Value>", "<Value> given twice in a NODE (first at line ", ""},
      {"<Value>2</Value>", "<Value>2</Value><Child/>", "a TERMINAL node cannot have <Child>", ""},
      {"<CONTROLLER-FILE>", "<CONTROLLERS>",
       "malformed XML: end tag </CONTROLLER-FILE> does not match <CONTROLLERS> (opened at line 2)",
       "</CONTROLLER-FILE>"},
      {"<Size>6</Size>", "<Size>six</Size>", "Size: expected a non-negative integer, got 'six'", ""},
  };
  for (const Case& c : cases) {
    INFO(c.to);
    const std::string text = replaced(appendix_b(), c.from, c.to);
    const evo::ParseError e = parse_error([&] { read_one(text); });
    CHECK(e.message().find(c.message) != std::string::npos);
    CHECK(e.line() == line_of(text, c.at.empty() ? c.to : c.at) + c.delta);
    CHECK(e.file() == "t.xml");
  }
}

TEST_CASE("missing and extra children are errors", "[controller]") {
  SECTION("a BINARY node without RightChild") {
    std::string text = appendix_b();
    const size_t a = text.find("<RightChild>");
    const size_t b = text.find("</RightChild>") + std::string("</RightChild>").size();
    text.erase(a, b - a);
    const evo::ParseError e = parse_error([&] { read_one(text); });
    CHECK(e.message() == "BINARY node has no <RightChild>");
    CHECK(e.line() == line_of(text, "<Type>BINARY</Type>") - 1);
  }
  SECTION("an empty Child") {
    const std::string text = one_node("<NODE><Type>UNARY</Type><Function>ABS</Function>\n<Child>\n</Child></NODE>");
    const evo::ParseError e = parse_error([&] { read_one(text); });
    CHECK(e.message() == "<Child> holds no NODE");
    CHECK(e.line() == 6);
  }
  SECTION("two NODEs in one Child") {
    const std::string text =
        one_node("<NODE><Type>UNARY</Type><Function>ABS</Function><Child>" + terminal("1") + "\n" + terminal("2") +
                 "</Child></NODE>");
    const evo::ParseError e = parse_error([&] { read_one(text); });
    CHECK(e.message() == "<Child> holds more than one NODE");
    CHECK(e.line() == 6);
  }
  SECTION("a GENOME without NODE, a CONTROLLER without GENOME, a file without CONTROLLER") {
    CHECK(parse_error([&] { read_one("<CONTROLLER-FILE><CONTROLLER><GENOME/></CONTROLLER></CONTROLLER-FILE>"); })
              .message() == "<GENOME> holds no NODE");
    CHECK(parse_error([&] { read_one("<CONTROLLER-FILE><CONTROLLER>\n<Size>0</Size></CONTROLLER></CONTROLLER-FILE>"); })
              .message() == "a <CONTROLLER> needs at least one <GENOME>");
    CHECK(parse_error([&] { read_one("<CONTROLLER-FILE/>"); }).message() == "<CONTROLLER-FILE> holds no <CONTROLLER>");
    const evo::ParseError root = parse_error([&] { read_one("\n<GENETIC-CONFIG-FILE/>"); });
    CHECK(root.message() == "expected the root element <CONTROLLER-FILE>, got <GENETIC-CONFIG-FILE>");
    CHECK(root.line() == 2);
  }
}

TEST_CASE("DOF names: the dof attribute, the creature's order, duplicates", "[controller]") {
  const std::string g1 = "<GENOME dof=\"left-elbow\">" + terminal("1") + "</GENOME>\n";
  const std::string g2 = "<GENOME>" + terminal("2") + "</GENOME>\n";
  SECTION("a GENOME without the attribute takes the creature's DOF at its position") {
    const evo::Controller c = read_controller_xml(
        "<CONTROLLER-FILE><CONTROLLER><Size>2</Size>\n" + g1 + g2 + "</CONTROLLER></CONTROLLER-FILE>", "", sims_ops(),
        sims());
    CHECK(c.dofs == std::vector<std::string>{"left-elbow", "left-shoulder-y"});
  }
  SECTION("a repeated DOF is an error at the second GENOME") {
    const std::string text = "<CONTROLLER-FILE><CONTROLLER>\n" + g1 + g1 + "</CONTROLLER></CONTROLLER-FILE>";
    const evo::ParseError e = parse_error([&] { read_one(text); });
    CHECK(e.message() == "DOF 'left-elbow' has two GENOMEs (the other is GENOME 1)");
    CHECK(e.line() == 3);
  }
  SECTION("more unnamed GENOMEs than the creature has DOFs") {
    std::string text = "<CONTROLLER-FILE><CONTROLLER>\n";
    for (int i = 0; i < 7; ++i) text += g2;
    text += "</CONTROLLER></CONTROLLER-FILE>";
    const evo::ParseError e = parse_error([&] { read_one(text); });
    CHECK(e.message() == "GENOME 7 has no dof attribute and the creature has only 6 DOFs");
    CHECK(e.line() == 8);
  }
}

TEST_CASE("warnings: Parent mismatches, unknown elements, irrelevant fields", "[controller]") {
  std::string text = replaced(appendix_b(), "<Parent>BINARY</Parent>", "<Parent>TERNARY</Parent>");
  text = replaced(text, "<Value>2</Value>", "<Value>2</Value><Colour>red</Colour><Axis>1</Axis>");
  std::vector<evo::xml::Warning> w;
  const evo::Controller c = read_controller_xml(text, "", sims_ops(), sims(), &w);
  CHECK(evo::print_genome(c.genomes[0], sims_ops()) == "(* (abs (pos y root)) (abs 2))");
  // In file order; a CONTROLLER's Size check comes after its genomes.
  REQUIRE(w.size() == 4);
  CHECK(w[0].message == "Parent says TERNARY but the node's parent is BINARY");
  CHECK(w[0].line == line_of(text, "<Parent>TERNARY</Parent>"));
  CHECK(w[1].message == "unknown element <Colour> in <NODE> ignored");
  CHECK(w[1].line == line_of(text, "<Colour>"));
  CHECK(w[2].message == "<Axis> has no meaning in a TERMINAL node: ignored");
  CHECK(w[3].message == "Size says 6 but the controller has 1 GENOME");
}

TEST_CASE("several controllers in one file", "[controller]") {
  const std::vector<evo::Controller> cs = {single("1"), single("(abs (pos x root))"), single("(iflz 1 2 3)")};
  const std::string text = evo::xml::write_controllers_xml(cs, sims_ops(), sims());
  const evo::xml::ControllerXmlFile f = read_controllers_xml(text, "", sims_ops(), sims());
  REQUIRE(f.controllers.size() == 3);
  for (size_t i = 0; i < cs.size(); ++i) {
    CHECK(f.controllers[i].controller == cs[i]);
    CHECK(f.controllers[i].declared_size == 1);
  }
  CHECK(f.warnings.empty());
  const evo::ParseError e = parse_error([&] { read_controller_xml(text, "", sims_ops(), sims()); });
  CHECK(e.message() == "expected one <CONTROLLER>, found 3");
  CHECK(e.line() == f.controllers[1].line);
}

TEST_CASE("the depth limit: deepest writable genome round-trips, deeper ones are refused", "[controller][depth]") {
  const evo::xml::XmlCreature& cr = sims();
  auto chain = [](int depth) {
    std::string s = "1";
    for (int i = 1; i < depth; ++i) s = "(abs " + s + ")";
    return s;
  };
  const evo::Controller ok = single(chain(evo::xml::kMaxXmlGenomeDepth));
  REQUIRE(ok.genomes[0].depth() == evo::xml::kMaxXmlGenomeDepth);
  const std::string text = write_controller_xml(ok, sims_ops(), cr);
  CHECK(read_controller_xml(text, "", sims_ops(), cr) == ok);

  const evo::Controller deep = single(chain(evo::xml::kMaxXmlGenomeDepth + 1));
  CHECK_THROWS_AS(write_controller_xml(deep, sims_ops(), cr), evo::UsageError);

  // Deeper nesting: the reader refuses it with a clear message at the first level too deep.
  std::string nested = "<CONTROLLER-FILE>";
  for (int i = 0; i < 200; ++i) nested += "\n<NODE>";
  const evo::ParseError e = parse_error([&] { read_one(nested); });
  CHECK(e.message().find("nested more than 98 levels") != std::string::npos);
  CHECK(e.line() == 99);
  // A million levels: refused, not a stack overflow.
  std::string huge(6000000, ' ');
  for (size_t i = 0; i + 6 <= huge.size(); i += 6) huge.replace(i, 6, "<NODE>");
  CHECK(parse_error([&] { read_one(huge); }).message().find("nested") != std::string::npos);
}

TEST_CASE("the writer refuses inconsistent controllers", "[controller]") {
  evo::Controller c = single("1");
  c.dofs.push_back("extra");
  CHECK_THROWS_AS(write_controller_xml(c, sims_ops(), sims()), evo::UsageError);
  evo::Controller bad_slot = single("(pos x root)");
  bad_slot.genomes[0].nodes[0].slot = 999;
  CHECK_THROWS_AS(write_controller_xml(bad_slot, sims_ops(), sims()), evo::UsageError);
}

TEST_CASE("write_controller_xml_file writes atomically and reads back", "[controller]") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("evo-test-xml-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "best.xml").string();
  evo::Rng rng(3);
  const evo::Controller c =
      evo::random_controller(rng, evo::sim::sims_creature().dof_names(), sims_ops(), evo::Limits{}, 5);
  evo::xml::write_controller_xml_file(path, c, sims_ops(), sims());
  CHECK(evo::xml::read_controller_xml_file(path, sims_ops(), sims()) == c);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  CHECK(files == 1);  // no temporary left behind
  std::filesystem::remove_all(dir);
}

TEST_CASE("mutated controller files either load or raise ParseError, never anything else", "[controller][fuzz]") {
  evo::Rng rng(11);
  const evo::Controller c = evo::random_controller(rng, evo::sim::sims_creature().dof_names(), sims_ops(),
                                                   evo::Limits{evo::LimitType::Size, 30}, 2);
  const std::string base = write_controller_xml(c, sims_ops(), sims());
  const std::string alphabet = "<>/!-?= \t\r\n\"'&;0123456789.eE+-NODETYPEABSxyz";
  int loaded = 0, rejected = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::string t = xml_test::mutated(rng, base, alphabet, 3);
    try {
      const evo::xml::ControllerXmlFile f = read_controllers_xml(t, "", sims_ops(), sims());
      for (const evo::xml::ControllerXml& x : f.controllers)
        for (const evo::Genome& g : x.controller.genomes) g.validate(sims_ops());
      ++loaded;
    } catch (const evo::ParseError& e) {
      ++rejected;
      CHECK(e.line() >= 1);
    }
  }
  CHECK(loaded > 0);
  CHECK(rejected > 0);
}
