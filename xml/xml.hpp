// evomotion xml: the thesis's two XML formats, read and written with tinyxml2.
//
//   * the configuration file of appendix D (GENETIC-CONFIG-FILE), read into a ThesisConfig;
//   * the controller file of appendix B (CONTROLLER-FILE), read and written.
//
// A layer of its own (xml/), free of Guile: the target evo_xml links evo_interp, evo_sim
// (for the creature and world types) and tinyxml2 only, so it is unit-tested and fuzzed on
// its own; the scheme layer offers it to Scheme (scheme/xml_glue.cpp). Both formats, their mappings, defaults and the split
// between warnings and errors are documented in docs/xml.md.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "interp/interp.hpp"
#include "sim/sim.hpp"

namespace tinyxml2 {
class XMLDocument;
class XMLElement;
}  // namespace tinyxml2

namespace evo::xml {

/// A remark about a file that did not stop it from loading (a discarded operator, a
/// defaulted element, an ignored unknown element).
struct Warning {
  std::string file;     ///< file name given to the reader, or empty
  int line = 0;         ///< 1-based line the remark is about
  std::string message;  ///< what happened, e.g. "unknown operator 'SQRT' discarded"
  /// "FILE:LINE: MESSAGE" (FILE omitted when empty).
  std::string text() const;
};

/// Deepest element nesting tinyxml2 9 accepts (its TINYXML2_MAX_ELEMENT_DEPTH makes it
/// refuse a 99th level). Documents nested deeper are a ParseError.
inline constexpr int kMaxElementDepth = 98;

/// Deepest genome an appendix B file can hold within kMaxElementDepth: a node at depth k
/// sits at element level 2k + 2 and its fields at 2k + 3. write_controller_xml refuses
/// deeper genomes rather than write a file that cannot be read back.
inline constexpr int kMaxXmlGenomeDepth = (kMaxElementDepth - 3) / 2;

// ---------------------------------------------------------------------------
// Appendix D: the configuration file
// ---------------------------------------------------------------------------

/// The settings of a thesis experiment (4.0.9, appendix D). Member defaults are the values
/// used for elements the file leaves out: the thesis's final experiment (5.3.1, 5.3.2),
/// its operator set (4.0.4.1), appendix F's gravity and appendix D's MaxSimSteps.
struct ThesisConfig {
  int generations = 50;  ///< Generations (5.3.1: 50)
  int population = 500;  ///< PopulationSize (5.3.1: 500)
  /// TournamentSize, CrossOverRate, MutationRate, MaxNodeGrowth and GrowthLimitType go into
  /// tournament, crossover_rate, mutation_rate and limits; every other field keeps its default.
  BreedOptions breed;
  /// Binary, then unary, then ternary operators as interp primitive names ("+", "abs", "iflz").
  std::vector<std::string> operators = {"+", "-", "*", "/", "abs", "iflz"};
  double gravity = -9.81;  ///< Physics/Gravity: acceleration along Y (m/s^2)
  int max_steps = 2500;    ///< Other/MaxSimSteps: simulation steps per evaluation
  std::vector<Warning> warnings;  ///< discarded operators, defaulted and ignored elements, in file order

  /// The operator set of `operators` with `inputs` as slots and the thesis's constants [-5, 5].
  OperatorSet operator_set(std::vector<std::string> inputs = {}) const;
  /// `base` with gravity set to (0, gravity, 0).
  sim::WorldDef world(sim::WorldDef base = {}) const;
  /// `base` with max_steps set.
  sim::EpisodeDef episode(sim::EpisodeDef base = {}) const;
};

/// Reads an appendix D configuration from `text`; `file` names it in messages.
/// Throws ParseError (file, line; column 1 except for a mismatched end tag, which gets its
/// own column) on malformed XML, a wrong root element, a value
/// of the wrong type or out of range, an unknown GrowthLimitType, a repeated element or an
/// empty operator set. Unknown or misplaced operator symbols, unknown elements and missing
/// elements are warnings (see docs/xml.md).
ThesisConfig read_thesis_config(std::string_view text, const std::string& file = {});
/// read_thesis_config on a file's contents; std::runtime_error if it cannot be read.
ThesisConfig read_thesis_config_file(const std::string& path);

// ---------------------------------------------------------------------------
// Appendix B: the controller file
// ---------------------------------------------------------------------------

/// What appendix B's numeric sensor references mean for one creature. A VARIABLE node
/// "POSITION Axis a Joint j" is the input "(pos X B)" with X = x|y|z for a = 0|1|2 and B =
/// bodies[j]; "ANGLE Axis a Joint j" is "(angle X J)" with J = body_joints[j], the joint
/// that attaches body j to its parent (the thesis numbers bodies and joints alike, as the
/// nodes of its BVH hierarchy, appendix C).
struct XmlCreature {
  std::vector<std::string> bodies;       ///< body names, indexed by Joint
  std::vector<std::string> body_joints;  ///< per body, the joint to its parent ("" for the root)
  std::vector<std::string> dofs;         ///< names for GENOME elements without a dof attribute, in order
};

/// The sensor mapping of a creature: its bodies in order, the joint whose child is each
/// body, and its DOF names.
XmlCreature xml_creature(const sim::CreatureDef& creature);

/// One controller read from a CONTROLLER-FILE.
struct ControllerXml {
  Controller controller;  ///< the DOF names and genomes, in GENOME order
  int declared_size = 0;  ///< the Size element's value (the genome count it claims), or -1 if absent
  int line = 0;           ///< line of the CONTROLLER element
};

/// The contents of a CONTROLLER-FILE: one or more controllers (the thesis wrote whole
/// generations as backups) and the warnings reading them produced.
struct ControllerXmlFile {
  std::vector<ControllerXml> controllers;  ///< in file order
  std::vector<Warning> warnings;           ///< Size mismatches, Parent mismatches, ignored elements
};

/// Writes one controller as appendix B XML. Each GENOME carries a dof="NAME" attribute
/// (an extension the thesis's reader ignores). Inputs that are not a position or angle of
/// `creature` are written as Function TIME ("time") or INPUT with an Input element.
/// Throws UsageError if a genome is deeper than kMaxXmlGenomeDepth, the controller's DOF and
/// genome counts differ, or a genome does not validate against `ops`.
std::string write_controller_xml(const Controller& c, const OperatorSet& ops, const XmlCreature& creature);
/// Writes several controllers into one CONTROLLER-FILE, each as a CONTROLLER element.
std::string write_controllers_xml(const std::vector<Controller>& cs, const OperatorSet& ops,
                                  const XmlCreature& creature);
/// write_controller_xml into `path`, atomically (evo::write_file_atomic).
void write_controller_xml_file(const std::string& path, const Controller& c, const OperatorSet& ops,
                               const XmlCreature& creature);

/// Reads every CONTROLLER of an appendix B file. Genomes are built over `ops`: their
/// functions must be in it and their sensors must name its inputs. Throws ParseError (file,
/// line, column as for read_thesis_config) on malformed XML, nesting deeper than
/// kMaxElementDepth, a wrong root, an unknown Type or Function, a Function that does not fit
/// its Type or is not in `ops`, a missing or extra child, a bad Value, Axis or Joint, a
/// sensor that is not an input of `ops`, a repeated field, or a missing or duplicated DOF
/// name. Irrelevant fields, unknown elements and Parent or Size mismatches are warnings.
ControllerXmlFile read_controllers_xml(std::string_view text, const std::string& file, const OperatorSet& ops,
                                       const XmlCreature& creature);
/// As read_controllers_xml, but the file must hold exactly one CONTROLLER (else ParseError);
/// its warnings are appended to *warnings when given.
Controller read_controller_xml(std::string_view text, const std::string& file, const OperatorSet& ops,
                               const XmlCreature& creature, std::vector<Warning>* warnings = nullptr);
/// read_controller_xml on a file's contents; std::runtime_error if it cannot be read.
Controller read_controller_xml_file(const std::string& path, const OperatorSet& ops, const XmlCreature& creature,
                                    std::vector<Warning>* warnings = nullptr);

// ---------------------------------------------------------------------------
// Shared by both readers (xml/document.cpp); not for other callers
// ---------------------------------------------------------------------------

namespace detail {

/// Parses `text` into `doc` and returns its root element, which must be <`root_name`>.
/// Throws ParseError at tinyxml2's error line on malformed XML, nesting deeper than
/// kMaxElementDepth, a document without exactly one root element, or one whose root has
/// another name; a mismatched end tag is located exactly (line and column) by a scan of the
/// raw text.
const tinyxml2::XMLElement* parse_document(tinyxml2::XMLDocument& doc, std::string_view text, const std::string& file,
                                           std::string_view root_name);
/// `s` without leading and trailing spaces, tabs, CRs and LFs.
std::string_view trim(std::string_view s);
/// The text of a leaf element (its text children joined, comments skipped), trimmed; *line
/// gets the line of its first non-space character (the element's line if it is empty).
/// Throws ParseError if the element has child elements.
std::string leaf_text(const tinyxml2::XMLElement* e, const std::string& file, int* line);
/// 1-based line of an element's start tag.
int line_of(const tinyxml2::XMLElement* e);
/// Parses a decimal integer (optional leading '+' or '-', digits only); false if it is not one
/// or does not fit.
bool parse_integer(std::string_view s, long long* out);
/// Parses a finite real number in C syntax (optional leading '+'); false otherwise.
bool parse_real(std::string_view s, double* out);
/// ASCII upper case of `s`.
std::string upper(std::string_view s);
/// Maps an appendix D / E operator symbol to a primitive, case-insensitively: GT and LT are
/// > and <; any other primitive goes by its interp name (ABS, IFLZ, SIN...). False if unknown.
bool symbol_primitive(std::string_view symbol, Op* op);
/// The appendix B / D symbol of a primitive: + - * / GT LT, or its upper-cased name (ABS, IFLZ).
std::string primitive_symbol(Op op);

}  // namespace detail

}  // namespace evo::xml
