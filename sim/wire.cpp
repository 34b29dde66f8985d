// The wire format: tasks, controllers and run records as bytes, for backends whose episodes
// run in another process (MPI ranks). Each struct's fields are listed once, in `fields()`,
// and the same list drives the encoder and the decoder, so the two cannot disagree; a
// static_assert on each struct's size stops the build when a field is added without being
// listed here. Numbers travel as their bit patterns (little-endian hosts only: the golden
// hashes are per machine kind anyway), so a decoded value is bit-identical to the original.
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim {
namespace {

static_assert(sizeof(double) == 8 && sizeof(Vec3) == 24 && sizeof(Quat) == 32, "plain value types");

#if defined(__x86_64__) && defined(__GLIBCXX__)
// A new field in one of these structs must be added to its fields() list below:
// these sizes are the tripwire.
static_assert(sizeof(WorldDef) == 168, "WorldDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(BodyDef) == 232, "BodyDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(JointDef) == 328, "JointDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(DofDef) == 40, "DofDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(ReferenceClip) == 248, "ReferenceClip changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(BvhJoint) == 128, "BvhJoint changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(BvhSkeleton) == 64, "BvhSkeleton changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(CreatureDef) == 520, "CreatureDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(SceneBox) == 112, "SceneBox changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(SceneEnding) == 96, "SceneEnding changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(SceneDef) == 224, "SceneDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(EpisodeDef) == 272, "EpisodeDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(RunRecord) == 304, "RunRecord changed: list the new field in wire.cpp's fields()");
#endif

// The field lists (defined below, after the two archives that walk them).
template <class A> void fields(A& a, WorldDef& w);
template <class A> void fields(A& a, BodyDef& b);
template <class A> void fields(A& a, JointDef& j);
template <class A> void fields(A& a, DofDef& d);
template <class A> void fields(A& a, ReferenceClip& r);
template <class A> void fields(A& a, BvhJoint& j);
template <class A> void fields(A& a, BvhSkeleton& s);
template <class A> void fields(A& a, CreatureDef& c);
template <class A> void fields(A& a, SceneBox& b);
template <class A> void fields(A& a, SceneEnding& e);
template <class A> void fields(A& a, SceneDef& s);
template <class A> void fields(A& a, EpisodeDef& e);
template <class A> void fields(A& a, TaskDef& t);
template <class A> void fields(A& a, Trace& t);
template <class A> void fields(A& a, RunRecord& r);
template <class A> void fields(A& a, evo::Node& n);
template <class A> void fields(A& a, evo::Genome& g);
template <class A> void fields(A& a, evo::Controller& c);

/// Appends values to a byte string.
struct Writer {
  std::string& out;
  template <class T>
  void raw(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &v, sizeof(T));
  }
  void operator()(const double& v) { raw(v); }
  void operator()(const int& v) { raw(static_cast<int64_t>(v)); }
  void operator()(const long& v) { raw(static_cast<int64_t>(v)); }
  void operator()(const uint64_t& v) { raw(v); }
  void operator()(const uint32_t& v) { raw(v); }
  void operator()(const uint16_t& v) { raw(v); }
  void operator()(const bool& v) { raw(static_cast<uint8_t>(v ? 1 : 0)); }
  template <class E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
  void operator()(const E& v) {
    raw(static_cast<uint8_t>(v));
  }
  void operator()(const Vec3& v) {
    raw(v.x), raw(v.y), raw(v.z);
  }
  void operator()(const Quat& q) {
    raw(q.w), raw(q.x), raw(q.y), raw(q.z);
  }
  void operator()(const std::string& s) {
    raw(static_cast<uint64_t>(s.size()));
    out.append(s);
  }
  template <class T>
  void operator()(const std::vector<T>& v) {
    raw(static_cast<uint64_t>(v.size()));
    for (const T& x : v) (*this)(x);
  }
  template <class T, std::enable_if_t<std::is_class_v<T>, int> = 0>
  void operator()(const T& v) {
    fields(*this, const_cast<T&>(v));  // fields() only reads through a Writer
  }
  template <class T, size_t N>
  void operator()(const T (&a)[N]) {
    for (const T& x : a) (*this)(x);
  }
};

/// Reads values back; throws UsageError on truncated or malformed input.
struct Reader {
  std::string_view in;
  size_t at = 0;
  const char* what;
  [[noreturn]] void fail(const char* why) const {
    throw evo::UsageError(std::string("decode ") + what + ": " + why + " at byte " + std::to_string(at));
  }
  template <class T>
  T raw() {
    if (in.size() - at < sizeof(T)) fail("truncated message");
    T v;
    std::memcpy(&v, in.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  uint64_t count(size_t min_bytes_each) {
    const uint64_t n = raw<uint64_t>();
    if (min_bytes_each && n > (in.size() - at) / min_bytes_each) fail("count larger than the message");
    return n;
  }
  void operator()(double& v) { v = raw<double>(); }
  void operator()(int& v) { v = static_cast<int>(raw<int64_t>()); }
  void operator()(long& v) { v = static_cast<long>(raw<int64_t>()); }
  void operator()(uint64_t& v) { v = raw<uint64_t>(); }
  void operator()(uint32_t& v) { v = raw<uint32_t>(); }
  void operator()(uint16_t& v) { v = raw<uint16_t>(); }
  void operator()(bool& v) {
    const uint8_t b = raw<uint8_t>();
    if (b > 1) fail("bad boolean");
    v = b == 1;
  }
  template <class E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
  void operator()(E& v) {
    v = static_cast<E>(raw<uint8_t>());
  }
  void operator()(Vec3& v) { v.x = raw<double>(), v.y = raw<double>(), v.z = raw<double>(); }
  void operator()(Quat& q) { q.w = raw<double>(), q.x = raw<double>(), q.y = raw<double>(), q.z = raw<double>(); }
  void operator()(std::string& s) {
    const uint64_t n = count(1);
    s.assign(in.substr(at, n));
    at += n;
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    const uint64_t n = count(1);
    v.assign(n, T{});
    for (T& x : v) (*this)(x);
  }
  template <class T, std::enable_if_t<std::is_class_v<T>, int> = 0>
  void operator()(T& v) {
    fields(*this, v);
  }
  template <class T, size_t N>
  void operator()(T (&a)[N]) {
    for (T& x : a) (*this)(x);
  }
};

// The field lists: every field of every struct, in one order for both directions.

template <class A>
void fields(A& a, WorldDef& w) {
  a(w.gravity), a(w.step), a(w.linear_damping), a(w.angular_damping), a(w.max_angular_speed);
  a(w.contact_max_correcting_vel), a(w.contact_surface_layer), a(w.cfm), a(w.erp);
  a(w.mu), a(w.mu2), a(w.bounce), a(w.bounce_vel), a(w.soft_cfm), a(w.soft_erp);
  a(w.soft_cfm_on), a(w.soft_erp_on), a(w.max_contacts_per_pair), a(w.self_collision), a(w.friction);
  a(w.solver), a(w.quickstep_iterations), a(w.quickstep_w), a(w.nonfoot_contacts_per_pair);
}
template <class A>
void fields(A& a, BodyDef& b) {
  a(b.name), a(b.size), a(b.density), a(b.position), a(b.orientation), a(b.parent), a(b.source_name);
  a(b.source_origin), a(b.has_tip), a(b.tip), a(b.shape), a(b.mass);
}
template <class A>
void fields(A& a, JointDef& j) {
  a(j.name), a(j.type), a(j.body1), a(j.body2), a(j.anchor), a(j.axis), a(j.axis_label), a(j.lo), a(j.hi), a(j.fmax);
  a(j.kp), a(j.kd);
}
template <class A>
void fields(A& a, DofDef& d) {
  a(d.name), a(d.joint), a(d.axis);
}
template <class A>
void fields(A& a, ReferenceClip& r) {
  a(r.name), a(r.frame_time), a(r.frames), a(r.angles), a(r.root), a(r.start_position), a(r.start_orientation), a(r.root_up), a(r.grounded);
  a(r.root_turn), a(r.wrap), a(r.cycle_shift);
}
template <class A>
void fields(A& a, BvhJoint& j) {
  a(j.name), a(j.parent), a(j.offset), a(j.channels), a(j.has_end_site), a(j.end_site), a(j.line);
}
template <class A>
void fields(A& a, BvhSkeleton& s) {
  a(s.joints), a(s.frames), a(s.frame_time), a(s.motion);
}
template <class A>
void fields(A& a, CreatureDef& c) {
  a(c.name), a(c.bodies), a(c.joints), a(c.dofs), a(c.root), a(c.motor_gain), a(c.motor_fmax), a(c.stop_margin);
  a(c.stop_fudge), a(c.feet), a(c.balance_sensors), a(c.reference), a(c.source_skeleton), a(c.source_scale);
  a(c.motor), a(c.pd_kp), a(c.pd_kd), a(c.gait_sensors);
}
template <class A>
void fields(A& a, SceneBox& b) {
  a(b.tag), a(b.size), a(b.position), a(b.orientation);
}
template <class A>
void fields(A& a, SceneEnding& e) {
  a(e.kind), a(e.tag), a(e.point), a(e.normal), a(e.exit);
}
template <class A>
void fields(A& a, SceneDef& s) {
  a(s.name), a(s.creature_offset), a(s.floor_height), a(s.rest_on_floor), a(s.boxes), a(s.endings);
  a(s.has_target), a(s.target), a(s.has_start_height), a(s.start_height), a(s.has_start_z), a(s.start_z);
  a(s.has_start_rotation), a(s.start_rotation), a(s.score_by_target);
}
template <class A>
void fields(A& a, EpisodeDef& e) {
  a(e.max_steps), a(e.max_height_on), a(e.max_height_factor), a(e.inactivity_on), a(e.inactivity_period);
  a(e.inactivity_min_move), a(e.inactivity_min_move_lengths), a(e.fallen_on), a(e.fallen_fraction),
  a(e.fallen_contact_on), a(e.off_clip_on), a(e.off_clip_distance), a(e.forward_on), a(e.forward_min), a(e.horizontal_on), a(e.horizontal_min);
  a(e.ground_contact_on), a(e.constraints_fail), a(e.wall_seconds), a(e.max_abs_position), a(e.max_linear_speed);
  a(e.max_angular_speed), a(e.fail_on_saturated_output), a(e.output_limit), a(e.trace);
  a(e.push_force), a(e.push_interval), a(e.push_duration), a(e.push_seed);
  a(e.gait_first_stance), a(e.gait_dwell), a(e.gait_timeout), a(e.control), a(e.simbicon_torso_kp), a(e.simbicon_torso_kd);
  a(e.clip_start), a(e.clip_velocities);
}
template <class A>
void fields(A& a, TaskDef& t) {
  a(t.world), a(t.creature), a(t.scene), a(t.episode);
}
template <class A>
void fields(A& a, Trace& t) {
  a(t.name), a(t.values);
}
template <class A>
void fields(A& a, RunRecord& r) {
  a(r.steps), a(r.exit), a(r.failed), a(r.start_pos), a(r.final_pos), a(r.max_pos), a(r.min_pos), a(r.mean_pos);
  a(r.heading_change);
  a(r.min_forward), a(r.min_up), a(r.energy), a(r.ground_contacts), a(r.final_target_distance);
  a(r.min_target_distance), a(r.trajectory_hash), a(r.traces), a(r.pose_error), a(r.root_error), a(r.reference_final_pos);
  a(r.landing_step), a(r.max_y_after_landing), a(r.max_heading), a(r.touchdowns);
}
template <class A>
void fields(A& a, evo::Node& n) {
  a(n.value), a(n.length), a(n.slot), a(n.kind), a(n.op);
}
template <class A>
void fields(A& a, evo::Genome& g) {
  a(g.nodes);
}
template <class A>
void fields(A& a, evo::Controller& c) {
  a(c.dofs), a(c.genomes);
}

template <class T>
void encode_into(std::string& out, const T& v) {
  Writer w{out};
  w(v);
}

template <class T>
T decode_whole(std::string_view bytes, const char* what) {
  Reader r{bytes, 0, what};
  T v{};
  r(v);
  if (r.at != bytes.size()) r.fail("trailing bytes");
  return v;
}

}  // namespace

void encode(std::string& out, const TaskDef& task) { encode_into(out, task); }
void encode(std::string& out, const evo::Controller& c) { encode_into(out, c); }
void encode(std::string& out, const RunRecord& r) { encode_into(out, r); }

TaskDef decode_task(std::string_view bytes) {
  TaskDef t = decode_whole<TaskDef>(bytes, "task");
  // A decoded task is used as it is: check it as any task is checked.
  validate(t);
  return t;
}

evo::Controller decode_controller(std::string_view bytes) {
  evo::Controller c = decode_whole<evo::Controller>(bytes, "controller");
  if (c.dofs.size() != c.genomes.size()) throw evo::UsageError("decode controller: DOF and genome counts differ");
  return c;
}

RunRecord decode_run_record(std::string_view bytes) { return decode_whole<RunRecord>(bytes, "run record"); }

}  // namespace evo::sim
