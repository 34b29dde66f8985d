// evomotion interp: controller files (.gp), a part of the interp contract (interp/interp.hpp
// includes it at its end, and it includes interp/interp.hpp): ControllerFile, its reader and
// writer (interp/controller_file.cpp; docs/gp-format.md) and the one rule for the names a .gp
// file holds.
#pragma once

#include "interp/interp.hpp"

namespace evo {

// ---------------------------------------------------------------------------
// Controller files (.gp)
// ---------------------------------------------------------------------------

/// A controller file's contents: see docs/gp-format.md. Example:
///   (controller (creature sims) (operators + - * / abs iflz > <) (constants -5 5)
///     (dof left-shoulder-z (* (abs (pos y root)) 2))
///     (meta (fitness 3.21) (generation 42) (seed 7)))
struct ControllerFile {
  std::string creature;                 ///< (creature NAME)
  /// (sensors GROUP ...), optional: the sensor groups the controller's inputs include (the
  /// host's names: balance, gait, ref-vel), written when they are not its creature's own.
  /// Absent (nullopt): the creature's own inputs.
  std::optional<std::vector<std::string>> sensors;
  std::vector<std::string> operators;   ///< (operators NAME...), primitive names
  double const_min = -5.0;              ///< (constants LO HI), optional
  double const_max = 5.0;
  Controller controller;                ///< the (dof NAME GENOME) forms, in order
  /// (meta (KEY VALUE...)...): keys in order, values as canonical datum text.
  std::vector<std::pair<std::string, std::string>> meta;
};

/// Maps a creature name to its input slot names; throws UsageError if unknown.
using InputResolver = std::function<std::vector<std::string>(const std::string& creature)>;
/// Maps a creature name and the file's (sensors GROUP ...), if any, to its input slot names;
/// throws UsageError if unknown.
using FigureInputResolver = std::function<std::vector<std::string>(
    const std::string& creature, const std::optional<std::vector<std::string>>& sensors)>;

/// Reads a .gp file's text. Errors (ParseError) carry file, line and column:
/// missing or repeated forms, unknown forms, duplicate DOFs, bad genomes.
ControllerFile read_controller_file(std::string_view text, const InputResolver& inputs_for,
                                    const ReadOptions& opt = {});
/// The same, resolving the inputs from the creature and its (sensors GROUP ...).
ControllerFile read_controller_file(std::string_view text, const FigureInputResolver& inputs_for,
                                    const ReadOptions& opt = {});
/// The operator set a controller file declares, with `inputs` as slots.
OperatorSet file_operator_set(const ControllerFile& f, std::vector<std::string> inputs);
/// The canonical text of the metadata value `value` of `key`, as write_controller_file writes
/// it and read_controller_file reads it back; throws UsageError for a key that is not a plain
/// symbol or a value a .gp file cannot hold (a ';' or '"', unreadable text).
std::string canonical_meta_value(const std::string& key, const std::string& value);

/// Writes canonical .gp text; read_controller_file(write_controller_file(f)) == f.
std::string write_controller_file(const ControllerFile& f, const OperatorSet& ops);

/// The one rule for the names a .gp file, a checkpoint and a sensor name hold (DOF, body,
/// joint and creature names): true if `name` is non-empty, has no byte below 0x21 (spaces and
/// control characters) or 0x7f, none of ( ) " ; ' ` , # | \, does not read as a number, and
/// reads back (in .gp text and in Scheme's reader) as exactly one symbol with the same text.
/// Every layer that takes such a name checks it where it enters (sim's validate of a
/// creature, the glue's make-controller and make-expression-task, the XML controller reader).
bool is_name_text(std::string_view name);
/// What is_name_text refuses, for error messages: "non-empty, without spaces, ...".
extern const char* const kNameRule;
/// `name` quoted for an error message: in double quotes, with control characters, '"' and '\'
/// escaped (\n, \x01, ...), so a refused name cannot garble the terminal it is printed on.
std::string quoted_name(std::string_view name);

}  // namespace evo
