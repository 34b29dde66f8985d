// Scenes (the ground plane, static boxes, endings, a target) and the bundled tasks.
#include <algorithm>
#include <cmath>
#include <string>

#include "sim/checks.hpp"
#include "sim/sim.hpp"
#include "sim/spec_values.hpp"

namespace evo::sim {

namespace {

constexpr detail::DefinitionCheck require{"SceneDef"};

}  // namespace

SceneDef ground_scene() { return SceneDef{}; }

namespace {

// The lowest y of any corner of any of the creature's boxes, in its definition.
double lowest_point(const CreatureDef& c) {
  double low = INFINITY;
  for (const BodyDef& b : c.bodies) {
    const Quat& q = b.orientation;
    // Row 1 (the y row) of the rotation matrix of q.
    const double r10 = 2 * (q.x * q.y + q.w * q.z), r11 = 1 - 2 * (q.x * q.x + q.z * q.z),
                 r12 = 2 * (q.y * q.z - q.w * q.x);
    const double half = std::fabs(r10) * b.size.x / 2 + std::fabs(r11) * b.size.y / 2 + std::fabs(r12) * b.size.z / 2;
    low = std::min(low, b.position.y - half);
  }
  return std::isfinite(low) ? low : 0.0;
}

}  // namespace

SceneDef beam_scene(const CreatureDef& c) {
  SceneDef s;
  s.name = "beam";
  s.floor_height = kBeamHeight;
  s.rest_on_floor = true;
  s.boxes.push_back({"beam", {kBeamWidth, kBeamHeight, kBeamLength}, {0.0, kBeamHeight / 2, kBeamStartZ + kBeamLength / 2}, {}});
  s.endings.push_back({SceneEnding::Kind::Touch, "ground", {}, {0.0, 0.0, 1.0}, ExitReason::GroundContact});
  s.endings.push_back({SceneEnding::Kind::Pass, "", {0.0, 0.0, kBeamStartZ + kBeamLength}, {0.0, 0.0, 1.0},
                       ExitReason::Crossed});
  place_creature(s, c);
  return s;
}

void place_creature(SceneDef& s, const CreatureDef& c) {
  // Lift the creature so that its lowest point rests on the floor (for the Sims creature,
  // whose lowest point is y = 0: by the floor height).
  if (s.rest_on_floor) s.creature_offset = {0.0, s.floor_height - lowest_point(c), 0.0};
}

const SceneBox* find_box(const SceneDef& s, std::string_view tag) {
  for (const SceneBox& b : s.boxes)
    if (b.tag == tag) return &b;
  return nullptr;
}

void set_beam_height(SceneDef& s, double h, const CreatureDef& c) {
  require(find_box(s, "beam") != nullptr, "scene " + s.name + " has no box tagged beam");
  for (SceneBox& b : s.boxes)
    if (b.tag == "beam") {
      b.size.y = h;
      b.position.y = h / 2;
    }
  s.floor_height = h;
  place_creature(s, c);
}

void set_beam_width(SceneDef& s, double w) {
  require(find_box(s, "beam") != nullptr, "scene " + s.name + " has no box tagged beam");
  for (SceneBox& b : s.boxes)
    if (b.tag == "beam") b.size.x = w;
}

void validate(const SceneDef& s) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  auto within = [&](Vec3 v, double lim) { return in(v.x, -lim, lim) && in(v.y, -lim, lim) && in(v.z, -lim, lim); };
  require(!s.name.empty(), "the scene needs a name");
  require(within(s.creature_offset, 1e4), "creature_offset must be finite and within 1e4 on each axis");
  require(in(s.floor_height, -1e4, 1e4), "floor_height must be in [-1e4, 1e4]");
  require(within(s.target, 1e9), "target must be finite and within 1e9 on each axis");
  require(!s.has_start_height || in(s.start_height, 0.0, 1e4), "start_height must be in [0, 1e4]");
  require(!s.has_start_z || in(s.start_z, -1e4, 1e4), "start_z must be in [-1e4, 1e4]");
  if (s.has_start_rotation) {
    const Quat& q = s.start_rotation;
    const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    require(std::isfinite(n) && std::fabs(n - 1.0) <= 1e-9, "start_rotation must be a unit quaternion");
  }
  require(!s.score_by_target || s.has_target, "scoring by the distance to the target needs a target");
  require(s.boxes.size() <= 10000, "a scene holds at most 10000 boxes");
  require(s.endings.size() <= 100, "a scene holds at most 100 endings");
  for (const SceneBox& b : s.boxes) {
    require(!b.tag.empty() && b.tag != "ground", "a box's tag must be a name other than ground");
    require(in(b.size.x, 1e-3, 1e4) && in(b.size.y, 1e-3, 1e4) && in(b.size.z, 1e-3, 1e4),
            "box " + b.tag + ": each extent must be in [1e-3, 1e4]");
    require(within(b.position, 1e4), "box " + b.tag + ": position must be finite and within 1e4 on each axis");
    const Quat& q = b.orientation;
    const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    require(std::isfinite(n) && std::fabs(n - 1.0) <= 1e-9, "box " + b.tag + ": orientation must be a unit quaternion");
  }
  for (const SceneEnding& e : s.endings) {
    require(e.kind == SceneEnding::Kind::Touch || e.kind == SceneEnding::Kind::Pass, "unknown ending kind");
    bool known = false;
    for (ExitReason r : exit_reasons()) known = known || r == e.exit;
    require(known && e.exit != ExitReason::Completed, "an ending's exit must be an exit reason other than completed");
    if (e.kind == SceneEnding::Kind::Touch) {
      require(e.tag == "ground" || find_box(s, e.tag) != nullptr,
              "a touch ending names tag " + e.tag + ", which no box carries (nor is it ground)");
    } else {
      require(within(e.point, 1e9), "a pass ending's point must be finite and within 1e9 on each axis");
      require(within(e.normal, 1e9) && (e.normal.x != 0 || e.normal.y != 0 || e.normal.z != 0),
              "a pass ending's normal must be finite and not zero");
    }
  }
}


// ---------------------------------------------------------------------------
// Scenes as data (sim/spec.hpp): boxes and endings as datums, scene descriptions
// ---------------------------------------------------------------------------

namespace detail {

/// A scene box's datum in descriptions and definitions: (box TAG #(SX SY SZ) #(X Y Z) #(W X Y Z)),
/// the orientation left out when `short_form` and it is the identity.
Datum box_datum(const SceneBox& b, bool short_form) {
  std::vector<Datum> items{Datum::symbol("box"), name_datum(b.tag), vec3_datum(b.size), vec3_datum(b.position)};
  if (!short_form || b.orientation != Quat{}) items.push_back(quat_datum(b.orientation));
  return Datum::list(std::move(items));
}

const char* const kBoxForm = "(box TAG #(SX SY SZ) #(X Y Z) [#(W X Y Z)])";

/// The box of a box datum; a given orientation is normalized when `normalize`.
SceneBox box_of(const Datum& v, bool normalize) {
  if (v.kind != Datum::Kind::List || (v.items.size() != 4 && v.items.size() != 5) || !v.items[0].is_symbol("box"))
    expected(kBoxForm);
  SceneBox b;
  b.tag = name_of(v.items[1]);
  b.size = vec3_of(v.items[2]);
  b.position = vec3_of(v.items[3]);
  if (v.items.size() == 5) {
    Quat q = quat_of(v.items[4]);
    if (normalize) {
      const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
      if (!std::isfinite(n) || n == 0) expected("a finite, non-zero quaternion #(W X Y Z) in " + std::string(kBoxForm));
      q = {q.w / n, q.x / n, q.y / n, q.z / n};
    }
    b.orientation = q;
  }
  return b;
}

/// An ending's whole datum in a definition: (KIND TAG #(POINT) #(NORMAL) EXIT).
Datum ending_datum(const SceneEnding& e) {
  return Datum::list({Datum::symbol(std::string(name_in(kEndingNames, e.kind))), Datum::string(e.tag),
                      vec3_datum(e.point), vec3_datum(e.normal), exit_datum(e.exit)});
}

SceneEnding ending_of(const Datum& v) {
  if (v.kind != Datum::Kind::List || v.items.size() != 5) expected("(KIND TAG #(POINT) #(NORMAL) EXIT)");
  SceneEnding e;
  e.kind = enum_of(kEndingNames, v.items[0]);
  e.tag = name_of(v.items[1]);
  e.point = vec3_of(v.items[2]);
  e.normal = vec3_of(v.items[3]);
  e.exit = exit_of(v.items[4]);
  return e;
}

}  // namespace detail

using namespace detail;

const char* const kSceneClauses =
    "(floor HEIGHT), (box TAG #(SX SY SZ) #(X Y Z) [#(W X Y Z)]), (touch TAG EXIT) or (pass #(X Y Z) #(NX NY NZ) EXIT)";


SceneDef scene_from_description(const Datum& v, const CreatureDef& c) {
  if (v.kind != Datum::Kind::List || v.items.empty() || v.items[0].kind == Datum::Kind::List)
    expected("ground, beam or a scene description (NAME CLAUSE ...)");
  SceneDef s;
  s.name = name_of(v.items[0]);
  if (s.name == "ground" || s.name == "beam")
    throw UsageError("must not name a described scene ground or beam: those are the built-in scenes");
  auto end_exit = [](const Datum& e) {
    ExitReason r = exit_of(e);
    if (r == ExitReason::Completed) expected("an exit reason's name other than completed in an ending");
    return r;
  };
  for (size_t i = 1; i < v.items.size(); ++i) {
    const Datum& cl = v.items[i];
    const size_t n = cl.kind == Datum::Kind::List ? cl.items.size() : 0;
    const std::string head = n >= 1 && cl.items[0].kind == Datum::Kind::Symbol ? cl.items[0].text : "";
    if (head == "floor" && n == 2) {
      s.floor_height = real_of(cl.items[1]);
      s.rest_on_floor = true;
    } else if (head == "box" && (n == 4 || n == 5)) {
      s.boxes.push_back(box_of(cl, true));
    } else if (head == "touch" && n == 3) {
      SceneEnding e;
      e.kind = SceneEnding::Kind::Touch;
      e.tag = name_of(cl.items[1]);
      e.exit = end_exit(cl.items[2]);
      s.endings.push_back(e);
    } else if (head == "pass" && n == 4) {
      SceneEnding e;
      e.kind = SceneEnding::Kind::Pass;
      e.tag.clear();
      e.point = vec3_of(cl.items[1]);
      e.normal = vec3_of(cl.items[2]);
      e.exit = end_exit(cl.items[3]);
      s.endings.push_back(e);
    } else {
      expected(std::string("a list of clauses ") + kSceneClauses);
    }
  }
  place_creature(s, c);
  return s;
}


Datum scene_description(const SceneDef& s) {
  std::vector<Datum> out{name_datum(s.name)};
  if (s.rest_on_floor) out.push_back(Datum::list({Datum::symbol("floor"), Datum::real(s.floor_height)}));
  for (const SceneBox& b : s.boxes) out.push_back(box_datum(b, true));
  for (const SceneEnding& e : s.endings) {
    Datum kind = Datum::symbol(std::string(name_in(kEndingNames, e.kind)));
    out.push_back(e.kind == SceneEnding::Kind::Touch
                      ? Datum::list({kind, name_datum(e.tag), exit_datum(e.exit)})
                      : Datum::list({kind, vec3_datum(e.point), vec3_datum(e.normal), exit_datum(e.exit)}));
  }
  return Datum::list(std::move(out));
}

TaskDef walk_task() {
  TaskDef t;
  t.creature = sims_creature();
  t.scene = ground_scene();
  return t;
}

TaskDef beam_task() {
  TaskDef t;
  t.creature = sims_creature();
  t.scene = beam_scene(t.creature);
  return t;
}

}  // namespace evo::sim
