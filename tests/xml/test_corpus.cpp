// The bad-input corpus of the XML readers: tests/corpus/xml-config/ (appendix D,
// read_thesis_config) and tests/corpus/xml-controller/ (appendix B, read_controllers_xml over
// the thesis operators and the Sims creature). Sidecar format: tests/corpus/corpus_check.hpp.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "xml/xml.hpp"
#include "tests/corpus/corpus_check.hpp"

using namespace evo;

namespace {

/// The Sims creature's sensor mapping.
const xml::XmlCreature& sims() {
  static const xml::XmlCreature c = xml::xml_creature(sim::sims_creature());
  return c;
}

/// The thesis's operators over the Sims creature's inputs.
const OperatorSet& ops() {
  static const OperatorSet o = thesis_operators(sim::sims_creature().inputs());
  return o;
}

}  // namespace

TEST_CASE("xml-config corpus: every file gives its expected outcome", "[corpus]") {
  const std::vector<corpus::Case> cases = corpus::cases("xml-config");
  REQUIRE(cases.size() >= 12);
  for (const corpus::Case& c : cases) {
    DYNAMIC_SECTION(c.name) { corpus::check(c, [&] { xml::read_thesis_config(c.text, c.path); }); }
  }
}

TEST_CASE("xml-config corpus: CRLF line ends and tabs around values read correctly", "[corpus]") {
  const xml::ThesisConfig c = xml::read_thesis_config_file(corpus::directory("xml-config") + "/crlf-tabs.xml");
  CHECK(c.generations == 7);
  CHECK(c.population == 40);
  CHECK(c.breed.tournament == 3);
  CHECK(c.operators == std::vector<std::string>{"+", "*", "abs", "iflz"});
  CHECK(c.gravity == -9.81);
  CHECK(c.warnings.empty());
}

TEST_CASE("xml-controller corpus: every file gives its expected outcome", "[corpus]") {
  const std::vector<corpus::Case> cases = corpus::cases("xml-controller");
  REQUIRE(cases.size() >= 10);
  for (const corpus::Case& c : cases) {
    DYNAMIC_SECTION(c.name) { corpus::check(c, [&] { xml::read_controllers_xml(c.text, c.path, ops(), sims()); }); }
  }
}

TEST_CASE("xml-controller corpus: the CRLF and tab copy of thesis-controller.xml reads the same", "[corpus]") {
  const Controller crlf =
      xml::read_controller_xml_file(corpus::directory("xml-controller") + "/crlf-tabs.xml", ops(), sims());
  const Controller lf = xml::read_controller_xml_file(std::string(EVO_TEST_DATA) + "/thesis-controller.xml", ops(), sims());
  CHECK(crlf == lf);
}

TEST_CASE("xml readers: elements nested 10000 deep are a ParseError", "[corpus]") {
  std::string text = "<GENETIC-CONFIG-FILE>\n";
  for (int i = 0; i < 10000; ++i) text += "<a>";
  for (int i = 0; i < 10000; ++i) text += "</a>";
  text += "\n</GENETIC-CONFIG-FILE>\n";
  const ParseError e = corpus::error_of([&] { xml::read_thesis_config(text, "deep.xml"); });
  CHECK(e.file() == "deep.xml");
  CHECK(e.line() == 2);
  const ParseError f = corpus::error_of([&] { xml::read_controllers_xml(text, "deep.xml", ops(), sims()); });
  CHECK(f.file() == "deep.xml");
  CHECK(f.line() == 2);
}
