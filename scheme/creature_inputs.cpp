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

#include <algorithm>
#include <bit>
#include <map>
#include <mutex>
#include <optional>

namespace evo::guile {
namespace {

/// The registry: name -> definition. Plain C++ data (no SCM), guarded by a mutex because
/// several Guile threads may read controllers at once.
struct Registry {
  std::mutex mutex;
  std::map<std::string, sim::CreatureDef> creatures;
  unsigned version = 0;  ///< bumped by every registration (sensors_for_inputs' memo)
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

sim::CreatureDef figure_of(sim::CreatureDef def) {
  std::vector<std::string> groups;
  const std::string base = sim::legacy_figure_name(def.name, &groups);
  if (base == def.name) return def;
  // Only the parts whose groups the definition offers named them (a figure may be called
  // "x+balance" in its own right).
  const std::vector<std::string> on = sim::sensor_group_names(def);
  for (const std::string& g : groups)
    if (std::find(on.begin(), on.end(), g) == on.end()) return def;
  def.name = base;
  return def;
}

void register_creature(const sim::CreatureDef& def) {
  sim::CreatureDef figure = figure_of(def);
  // The registry holds figures: the groups a task switches on (balance, ref-vel) are the
  // task's, not the figure's (a controller file says which it reads: (sensors GROUP ...)).
  for (const sim::SensorGroup& g : sim::sensor_groups())
    if (g.task) figure.*g.flag = false;
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  ++r.version;
  r.creatures.insert_or_assign(figure.name, std::move(figure));
}

namespace {

/// The registered figure `name` stands for (itself, or an old NAME+balance / NAME+refvel name's
/// figure with those groups on), or none.
std::optional<sim::CreatureDef> find_figure(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = r.creatures.find(name);
  if (it != r.creatures.end()) return it->second;
  std::vector<std::string> groups;
  const std::string base = sim::legacy_figure_name(name, &groups);
  if (base == name) return std::nullopt;
  it = r.creatures.find(base);
  if (it == r.creatures.end()) return std::nullopt;
  sim::CreatureDef def = it->second;
  std::vector<std::string> on = sim::sensor_group_names(def);
  for (const std::string& g : groups)
    if (std::find(on.begin(), on.end(), g) == on.end()) on.push_back(g);
  sim::set_sensor_groups(def, on);
  return def;
}

}  // namespace

sim::CreatureDef registered_creature(const std::string& name) {
  if (std::optional<sim::CreatureDef> def = find_figure(name)) return *std::move(def);
  std::string known;
  for (const auto& n : known_creatures()) known += (known.empty() ? "" : " ") + n;
  throw UsageError("unknown creature '" + name + "'; known creatures: " + known);
}

bool is_known_creature(const std::string& name) { return find_figure(name).has_value(); }

std::string figure_name(const std::string& name) {
  if (std::optional<sim::CreatureDef> def = find_figure(name)) return def->name;
  return name;
}

std::vector<std::string> figure_inputs(const std::string& name, const std::optional<std::vector<std::string>>& sensors) {
  sim::CreatureDef def = registered_creature(name);
  if (sensors) sim::set_sensor_groups(def, *sensors);
  return def.inputs();
}

std::optional<std::vector<std::string>> sensors_for_inputs(const std::string& name, const std::vector<std::string>& inputs) {
  // Checkpoints write every controller of a population: the answer for the last (name,
  // inputs) is kept until the registry changes.
  struct Memo {
    std::mutex mutex;
    unsigned version = ~0u;
    std::string name;
    std::vector<std::string> inputs;
    std::optional<std::vector<std::string>> answer;
  };
  static Memo* memo = new Memo;
  Registry& r = registry();
  unsigned version;
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    version = r.version;
  }
  {
    std::lock_guard<std::mutex> lock(memo->mutex);
    if (memo->version == version && memo->name == name && memo->inputs == inputs) return memo->answer;
  }
  std::optional<std::vector<std::string>> answer;
  if (std::optional<sim::CreatureDef> def = find_figure(name); def && def->inputs() != inputs) {
    // The first set of groups, fewest first, whose inputs are the controller's.
    const std::span<const sim::SensorGroup> groups = sim::sensor_groups();
    std::vector<unsigned> masks;
    for (unsigned m = 0; m < (1u << groups.size()); ++m) masks.push_back(m);
    std::stable_sort(masks.begin(), masks.end(),
                     [](unsigned a, unsigned b) { return std::popcount(a) < std::popcount(b); });
    for (unsigned m : masks) {
      std::vector<std::string> names;
      for (size_t g = 0; g < groups.size(); ++g)
        if (m & (1u << g)) names.emplace_back(groups[g].name);
      sim::set_sensor_groups(*def, names);
      if (def->inputs() == inputs) {
        answer = std::move(names);
        break;
      }
    }
  }
  std::lock_guard<std::mutex> lock(memo->mutex);
  memo->version = version;
  memo->name = name;
  memo->inputs = inputs;
  memo->answer = answer;
  return answer;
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
