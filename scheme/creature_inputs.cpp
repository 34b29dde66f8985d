// scheme/creature_inputs.cpp: which input slots a creature offers its controllers.
//
// THE ONE PLACE that maps a creature name to input names. Until the simulator layer is
// integrated it knows the Sims five-box creature by heart; the sim integration replaces the
// body of creature_inputs() by a lookup of sim's CreatureDef::inputs() (and known_creatures()
// by its creature registry). Everything else (read-controller's default resolver,
// creature-inputs in Scheme) goes through these two functions.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"

namespace evo::guile {
namespace {

/// The Sims creature's sensors: time, the position of each body, and each joint angle.
std::vector<std::string> sims_inputs() {
  std::vector<std::string> out{"time"};
  for (const char* body : {"root", "left-upper-arm", "left-forearm", "right-upper-arm", "right-forearm"})
    for (const char* axis : {"x", "y", "z"}) out.push_back(std::string("(pos ") + axis + " " + body + ")");
  for (const char* joint : {"left-shoulder", "right-shoulder"})
    for (const char* axis : {"z", "y"}) out.push_back(std::string("(angle ") + axis + " " + joint + ")");
  for (const char* joint : {"left-elbow", "right-elbow"}) out.push_back(std::string("(angle y ") + joint + ")");
  return out;
}

/// (%creature-inputs NAME): the input names of a creature, as strings.
SCM prim_creature_inputs(SCM name) {
  require(is_name(name), name, 1, "creature-inputs", "string or symbol");
  return guarded("creature-inputs", [&] { return make_string_list(creature_inputs(to_string(name))); });
}

/// (%known-creatures): the creature names, as symbols.
SCM prim_known_creatures() {
  return guarded("known-creatures", [&] { return make_symbol_list(known_creatures()); });
}

}  // namespace

std::vector<std::string> known_creatures() { return {"sims"}; }

std::vector<std::string> creature_inputs(const std::string& creature) {
  if (creature == "sims") return sims_inputs();
  std::string known;
  for (const auto& name : known_creatures()) known += (known.empty() ? "" : " ") + name;
  throw UsageError("unknown creature '" + creature + "'; known creatures: " + known);
}

void init_creature_inputs() {
  define_primitive("%creature-inputs", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_inputs));
  define_primitive("%known-creatures", 0, 0, 0, reinterpret_cast<scm_t_subr>(prim_known_creatures));
}

}  // namespace evo::guile
