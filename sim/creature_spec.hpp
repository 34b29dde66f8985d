// sim/creature_spec.hpp: the creature form (part of the contract, sim/sim.hpp; docs/sim.md,
// "The creature form"): a creature as data, read and written through one table of rows in
// sim/creature_spec.cpp, as sim/spec.hpp's tables do for the other definitions.
#pragma once

#include <string>
#include <string_view>

#include "interp/interp.hpp"
#include "sim/creature.hpp"

namespace evo::sim {

/// The creature as data: (creature NAME (body NAME ROW ...) ... (joint NAME ROW ...) ...
/// (dof NAME JOINT LABEL) ... (root BODY) (feet BODY ...) (motor velocity|pd) (motor-gain G)
/// (motor-fmax F) (pd-gains KP KD) (stop-margin M) (stop-fudge F) (sensors GROUP ...)
/// [(reference ROW ...)] [(source-skeleton ROW ...)] [(source-scale S)]), a row per field of
/// CreatureDef, BodyDef, JointDef, DofDef, ReferenceClip and BvhSkeleton; bodies and joints
/// are named, never indexed. Lossless: creature_from_datum of it is bit for bit `c`.
Datum creature_datum(const CreatureDef& c);
/// The creature a (creature ...) datum describes: CreatureDef's defaults with each row
/// present applied, then validate(CreatureDef). Throws evo::ParseError at the datum that is
/// wrong (`file`, its line and column, what was expected there), or at the (creature form for
/// a creature validate() refuses.
CreatureDef creature_from_datum(const Datum& d, const std::string& file = {});
/// The text of creature_datum, a row per line where a line would be long; read_creature reads
/// it back bit for bit.
std::string creature_text(const CreatureDef& c);
/// Reads the one (creature ...) form of `text` (ParseError otherwise, as creature_from_datum).
CreatureDef read_creature(std::string_view text, const std::string& file = {});
/// read_creature of a file's text (std::runtime_error naming the path if it cannot be read).
CreatureDef read_creature_file(const std::string& path);
/// Writes creature_text(c) to `path` atomically (evo::write_file_atomic), after validate(c).
void write_creature_file(const CreatureDef& c, const std::string& path);

}  // namespace evo::sim
