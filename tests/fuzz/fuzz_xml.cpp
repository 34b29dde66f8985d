// libFuzzer target: the thesis's XML readers. The first byte picks the reader: even bytes go
// to the appendix D configuration reader (read_thesis_config), odd ones to the appendix B
// controller reader (read_controllers_xml, over the thesis operators and the sims creature).
// The rest of the input is the document. Only ParseError may escape either reader.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "xml/xml.hpp"

namespace {

/// The sims creature's sensor mapping and the thesis operators plus the optional ones.
struct ControllerSetting {
  evo::xml::XmlCreature creature = evo::xml::xml_creature(evo::sim::sims_creature());
  evo::OperatorSet ops = evo::make_operator_set({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos"},
                                                evo::sim::sims_creature().inputs());
};

}  // namespace

/// libFuzzer entry point: a selector byte, then one XML document.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const ControllerSetting setting;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      const evo::xml::ThesisConfig c = evo::xml::read_thesis_config(text, "fuzz.xml");
      (void)c.operator_set(setting.ops.inputs);
    } else {
      const evo::xml::ControllerXmlFile f =
          evo::xml::read_controllers_xml(text, "fuzz.xml", setting.ops, setting.creature);
      for (const evo::xml::ControllerXml& c : f.controllers)
        for (const evo::Genome& g : c.controller.genomes) g.validate(setting.ops);
    }
  } catch (const evo::ParseError&) {
  }
  return 0;
}
