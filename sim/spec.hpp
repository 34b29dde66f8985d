// sim/spec.hpp: the definitions as data (part of the contract, sim/sim.hpp). Each definition
// struct of sim/model.hpp has one table of rows in sim/spec.cpp, a row per field (or per group
// of fields read together), each with its key, its documentation and how it is read from and
// written to interp's Datum: the one description of a definition's fields, which the wire
// format (sim/wire.cpp), the task settings of the hosts (the Guile glue) and the files that
// record a task (.gp metadata, checkpoints) all go through. As MuJoCo's mjxmacro.h lists
// mjModel's fields once for every use.
//
// Rows check a datum's shape (a number, #t or #f, a 3-vector, a name of a table) and never a
// range: ranges are validate()'s (sim/model.hpp), which apply_settings calls once the
// settings are all applied.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "interp/interp.hpp"
#include "sim/model.hpp"

namespace evo::sim {

// ---------------------------------------------------------------------------
// Definition tables: every field of WorldDef, SceneDef and EpisodeDef
// ---------------------------------------------------------------------------

/// One row of a definition table: a field (or a few read together) of a definition `T`.
template <class T>
struct FieldRow {
  const char* key;  ///< its name in the definition's datum, (KEY VALUE)
  const char* doc;  ///< what it is
  /// Sets the field from `value`; throws evo::UsageError on a datum of the wrong shape.
  void (*read)(T& def, const Datum& value);
  /// The field's datum.
  Datum (*write)(const T& def);
};

/// The rows of WorldDef, SceneDef and EpisodeDef, in the order their datums list them.
std::span<const FieldRow<WorldDef>> world_rows();
std::span<const FieldRow<SceneDef>> scene_rows();
std::span<const FieldRow<EpisodeDef>> episode_rows();

/// The whole definition as a datum: (world (KEY VALUE) ...), (scene ...), (episode ...), a
/// row each, in table order. Lossless: the *_from_datum of it is bit for bit the definition.
Datum world_datum(const WorldDef& w);
Datum scene_datum(const SceneDef& s);
Datum episode_datum(const EpisodeDef& e);
/// The definition a *_datum gave: the defaults with each (KEY VALUE) present applied, in
/// order. Throws evo::UsageError for another form, an unknown key or a malformed value (it
/// does not validate: validate(TaskDef) does, once the task is whole).
WorldDef world_from_datum(const Datum& d);
SceneDef scene_from_datum(const Datum& d);
EpisodeDef episode_from_datum(const Datum& d);

// ---------------------------------------------------------------------------
// Task settings: what a host sets on a TaskDef by name
// ---------------------------------------------------------------------------

/// One task setting: a row of the settings table. Its key is a symbol of a settings alist
/// and a keyword of the Scheme side's make-task and task-with (docs/scheme.md, "Task
/// settings", lists the same).
struct TaskSetting {
  const char* key;  ///< the setting's name
  const char* doc;  ///< the values it accepts and what they do
  /// Changes the task by `value`; throws evo::UsageError on a datum of the wrong shape.
  /// nullptr for `creature`, whose value is a CreatureDef (set_creature), not a datum.
  void (*read)(TaskDef& t, const Datum& value);
  /// Its value; nullptr: not reported (settings_of leaves it out).
  Datum (*write)(const TaskDef& t);
};

/// The settings table, in its order (the order settings_of reports).
std::span<const TaskSetting> task_settings();
/// The row of `key`, or nullptr.
const TaskSetting* find_task_setting(std::string_view key);
/// The keys of the table, space-separated (for messages).
std::string task_setting_keys();

/// One setting to apply: a key and its datum, or for `creature` the figure.
struct SettingValue {
  std::string key;              ///< the setting's key
  Datum value;                  ///< its value (not for `creature`)
  const CreatureDef* creature;  ///< `creature`'s value, else nullptr
};

/// Applies the settings in order, then validates the task once (a range may depend on another
/// setting: score-by target needs a target): throws evo::UsageError for an unknown key or a
/// malformed value ("task setting KEY must be ...") or a task validate() refuses, naming the
/// first setting after which the task fails so ("task setting KEY VALUE: EpisodeDef: ..."),
/// leaving `t` as it was.
void apply_settings(TaskDef& t, std::span<const SettingValue> settings);
/// apply_settings of one setting.
void apply_setting(TaskDef& t, std::string_view key, const Datum& value);
/// Every reported setting of `t` with its value, in table order.
std::vector<std::pair<std::string, Datum>> settings_of(const TaskDef& t);

/// The scene of a description (NAME CLAUSE ...), each CLAUSE (floor HEIGHT), (box TAG
/// #(SX SY SZ) #(X Y Z) [#(W X Y Z)]), (touch TAG EXIT) or (pass #(X Y Z) #(NX NY NZ) EXIT)
/// (docs/scheme.md, "Scenes"), placed for `c`; throws evo::UsageError "must be ..." on a
/// malformed one (not validated: validate(SceneDef) is).
SceneDef scene_from_description(const Datum& v, const CreatureDef& c);
/// The description of a described scene (the inverse of scene_from_description).
Datum scene_description(const SceneDef& s);

/// The `creature` setting: `c` becomes the task's figure, keeping the task's choice of sensors
/// (a stand task's balance sensors survive a change of figure), placed by the scene.
void set_creature(TaskDef& t, CreatureDef c);

/// The name of a friction model, a solver and an ending kind, as settings spell them, and the
/// inverse (false if unknown).
std::string_view friction_name(WorldDef::Friction f);
bool find_friction(std::string_view name, WorldDef::Friction* out);
std::string_view solver_name(WorldDef::Solver s);
bool find_solver(std::string_view name, WorldDef::Solver* out);
std::string_view ending_kind_name(SceneEnding::Kind k);
bool find_ending_kind(std::string_view name, SceneEnding::Kind* out);

}  // namespace evo::sim
