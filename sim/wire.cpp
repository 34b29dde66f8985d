// The wire format: tasks, controllers and run records as bytes, for backends whose episodes
// run in another process (MPI ranks). A task's world, scene and episode travel as the datums
// of their definition tables (sim/spec.hpp: every field a row), in a binary form of Datum; the
// creature's and the records' fields are listed once, in `fields()`, and the same list drives
// the encoder and the decoder, so the two cannot disagree; a static_assert on each struct's
// size stops the build when a field is added without being listed (here, or in spec.cpp's
// tables). Numbers travel as their bit patterns (little-endian hosts only: the golden hashes
// are per machine kind anyway), so a decoded value is bit-identical to the original.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "sim/sim.hpp"
#include "sim/spec.hpp"

namespace evo::sim {
namespace {

static_assert(sizeof(double) == 8 && sizeof(Vec3) == 24 && sizeof(Quat) == 32, "plain value types");

// The kind bytes of a datum on the wire, and the deepest datum a message may hold.
constexpr uint8_t kDatumReal = 0, kDatumInteger = 1, kDatumSymbol = 2, kDatumString = 3, kDatumList = 4,
                  kDatumVector = 5;
constexpr int kMaxDatumDepth = 64;

#if defined(__x86_64__) && defined(__GLIBCXX__)
// A new field in one of these structs must be added to its fields() list below:
// these sizes are the tripwire.
static_assert(sizeof(BodyDef) == 232, "BodyDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(JointDef) == 328, "JointDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(DofDef) == 40, "DofDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(ReferenceClip) == 248, "ReferenceClip changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(BvhJoint) == 128, "BvhJoint changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(BvhSkeleton) == 64, "BvhSkeleton changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(CreatureDef) == 544, "CreatureDef changed: list the new field in wire.cpp's fields()");
static_assert(sizeof(RunRecord) == 328, "RunRecord changed: list the new field in wire.cpp's fields()");
#endif

// The field lists (defined below, after the two archives that walk them).
template <class A> void fields(A& a, BodyDef& b);
template <class A> void fields(A& a, JointDef& j);
template <class A> void fields(A& a, DofDef& d);
template <class A> void fields(A& a, ReferenceClip& r);
template <class A> void fields(A& a, BvhJoint& j);
template <class A> void fields(A& a, BvhSkeleton& s);
template <class A> void fields(A& a, CreatureDef& c);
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
  /// A datum: a kind byte (kDatum*), then a number's bits, an integer's or a name's text, or
  /// a list's count and items.
  void operator()(const Datum& d) {
    switch (d.kind) {
      case Datum::Kind::Number:
        if (d.is_integer_literal()) {
          raw(kDatumInteger);
          (*this)(d.text);
        } else {
          raw(kDatumReal);
          raw(d.number);
        }
        return;
      case Datum::Kind::Symbol: raw(kDatumSymbol); return (*this)(d.text);
      case Datum::Kind::String: raw(kDatumString); return (*this)(d.text);
      case Datum::Kind::List: raw(kDatumList); break;
      case Datum::Kind::Vector: raw(kDatumVector); break;
    }
    (*this)(d.items);
  }
  /// A task: the world, scene and episode as their definitions' datums (sim/spec.hpp).
  void operator()(const TaskDef& t) {
    (*this)(world_datum(t.world));
    (*this)(t.creature);
    (*this)(scene_datum(t.scene));
    (*this)(episode_datum(t.episode));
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
  int depth = 0;
  [[noreturn]] void fail(const std::string& why) const {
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
  void operator()(Datum& d) {
    if (++depth > kMaxDatumDepth) fail("datum nested too deeply");
    switch (raw<uint8_t>()) {
      case kDatumReal:
        d.kind = Datum::Kind::Number;
        d.number = raw<double>();
        if (!std::isfinite(d.number)) fail("non-finite number");
        d.text.clear();
        break;
      case kDatumInteger:
        d.kind = Datum::Kind::Number;
        (*this)(d.text);
        if (!d.is_integer_literal()) fail("bad integer");
        d.number = std::strtod(d.text.c_str(), nullptr);
        break;
      case kDatumSymbol: d.kind = Datum::Kind::Symbol; (*this)(d.text); break;
      case kDatumString: d.kind = Datum::Kind::String; (*this)(d.text); break;
      case kDatumList: d.kind = Datum::Kind::List; (*this)(d.items); break;
      case kDatumVector: d.kind = Datum::Kind::Vector; (*this)(d.items); break;
      default: fail("bad datum kind");
    }
    --depth;
  }
  void operator()(TaskDef& t) {
    // The definitions' own errors (an unknown key, a malformed value) are the message's.
    auto definition = [&](auto from_datum) {
      Datum d;
      (*this)(d);
      try {
        return from_datum(d);
      } catch (const evo::UsageError& e) {
        fail(e.what());
      }
    };
    t.world = definition(world_from_datum);
    (*this)(t.creature);
    t.scene = definition(scene_from_datum);
    t.episode = definition(episode_from_datum);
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
  a(c.motor), a(c.pd_kp), a(c.pd_kd), a(c.gait_sensors), a(c.reference_velocities);
  a(c.folded_joints);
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
  a(r.landing_step), a(r.max_y_after_landing), a(r.max_heading), a(r.touchdowns), a(r.starts);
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
