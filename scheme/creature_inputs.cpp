// scheme/creature_inputs.cpp: which input slots a creature offers its controllers.
//
// THE ONE PLACE that maps a creature name to input names: a registry of sim CreatureDefs by
// name, holding the built-in Sims creature and every creature made from BVH in this process
// (register_creature). The input names are sim's CreatureDef::inputs(). Everything else
// (read-controller's default resolver, creature-inputs in Scheme) goes through these functions.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <map>
#include <mutex>

namespace evo::guile {
namespace {

/// The registry: name -> definition. Plain C++ data (no SCM), guarded by a mutex because
/// several Guile threads may read controllers at once.
struct Registry {
  std::mutex mutex;
  std::map<std::string, sim::CreatureDef> creatures;
};

/// The registry, with the Sims creature in it.
Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    sim::CreatureDef sims = sim::sims_creature();
    reg->creatures.emplace(sims.name, sims);
    return reg;
  }();
  return *r;
}

/// (%creature-inputs NAME-OR-CREATURE): the input names of a creature, as strings.
SCM prim_creature_inputs(SCM name) {
  require(is_name(name) || is_creature(name), name, 1, "creature-inputs", "creature, string or symbol");
  return guarded("creature-inputs", [&] {
    if (is_creature(name)) return make_string_list(creature_of(name).def.inputs());
    return make_string_list(creature_inputs(to_string(name)));
  });
}

/// (%known-creatures): the creature names, as symbols.
SCM prim_known_creatures() {
  return guarded("known-creatures", [&] { return make_symbol_list(known_creatures()); });
}

}  // namespace

void register_creature(const sim::CreatureDef& def) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.creatures.insert_or_assign(def.name, def);
}

sim::CreatureDef registered_creature(const std::string& name) {
  Registry& r = registry();
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    auto it = r.creatures.find(name);
    if (it != r.creatures.end()) return it->second;
  }
  std::string known;
  for (const auto& n : known_creatures()) known += (known.empty() ? "" : " ") + n;
  throw UsageError("unknown creature '" + name + "'; known creatures: " + known);
}

std::vector<std::string> known_creatures() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> out;
  for (const auto& [name, def] : r.creatures) out.push_back(name);
  return out;
}

std::vector<std::string> creature_inputs(const std::string& creature) {
  return registered_creature(creature).inputs();
}

void init_creature_inputs() {
  define_primitive("%creature-inputs", prim_creature_inputs);
  define_primitive("%known-creatures", prim_known_creatures);
}

}  // namespace evo::guile
