// Internal to sim/'s creature form (sim/creature_spec.cpp, sim/creature_spec_clip.cpp): the
// readers and writers every row of the form's tables is made of, the row type, and the clip's
// and source skeleton's rows (in sim/creature_spec_clip.cpp). Never included outside sim/*.cpp.
#pragma once

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "sim/spec_values.hpp"

namespace evo::sim::detail::form {

inline constexpr EnumName<Shape> kShapeNames[] = {{Shape::Box, "box"}, {Shape::Capsule, "capsule"}, {Shape::Sphere, "sphere"}};
inline constexpr EnumName<JointType> kJointTypeNames[] = {
    {JointType::Hinge, "hinge"}, {JointType::Universal, "universal"}, {JointType::Ball, "ball"}, {JointType::Fixed, "fixed"}};
inline constexpr EnumName<Motor> kMotorNames[] = {{Motor::Velocity, "velocity"}, {Motor::PD, "pd"}};
inline constexpr EnumName<BvhChannel> kChannelNames[] = {
    {BvhChannel::Xposition, "Xposition"}, {BvhChannel::Yposition, "Yposition"}, {BvhChannel::Zposition, "Zposition"},
    {BvhChannel::Xrotation, "Xrotation"}, {BvhChannel::Yrotation, "Yrotation"}, {BvhChannel::Zrotation, "Zrotation"}};

// ---------------------------------------------------------------------------
// Reading: every error a ParseError at the datum that is wrong
// ---------------------------------------------------------------------------

/// What a row reads against: the file (for errors) and the creature's body and joint names,
/// collected before any row is read (a body may name a parent defined after it).
struct Context {
  std::string file;
  std::vector<std::string> bodies, joints;
};

[[noreturn]] inline void fail(const Context& cx, const Datum& at, const std::string& what) {
  throw ParseError(cx.file, at.line, at.column, what);
}

/// Item `i` of the row (KEY ARG ...); `form` says what the row must look like.
inline const Datum& arg(const Context& cx, const Datum& row, size_t i, const char* form) {
  if (i >= row.items.size()) fail(cx, row, std::string("expected ") + form + ", found " + print_datum(row));
  return row.items[i];
}

/// The row must have exactly `n` items (its key and n - 1 arguments).
inline void arity(const Context& cx, const Datum& row, size_t n, const char* form) {
  if (row.items.size() != n) fail(cx, row, std::string("expected ") + form + ", found " + print_datum(row));
}

/// Runs a detail:: value reader (UsageError "must be ...") on `d`, as a ParseError at `d`.
template <class F>
auto at(const Context& cx, const Datum& d, const char* what, F read) -> decltype(read(d)) {
  try {
    return read(d);
  } catch (const UsageError& e) {
    fail(cx, d, std::string(what) + " " + e.what() + ", not " + print_datum(d));
  }
}

inline double real_at(const Context& cx, const Datum& row, size_t i, const char* form) {
  return at(cx, arg(cx, row, i, form), form, real_of);
}
inline int int_at(const Context& cx, const Datum& row, size_t i, const char* form) {
  return at(cx, arg(cx, row, i, form), form, int_of);
}
inline std::string name_at(const Context& cx, const Datum& row, size_t i, const char* form) {
  return at(cx, arg(cx, row, i, form), form, name_of);
}
inline Vec3 vec3_at(const Context& cx, const Datum& row, size_t i, const char* form) {
  return {real_at(cx, row, i, form), real_at(cx, row, i + 1, form), real_at(cx, row, i + 2, form)};
}
template <class E, size_t N>
E enum_at(const Context& cx, const Datum& row, size_t i, const EnumName<E> (&table)[N], const char* form) {
  const Datum& d = arg(cx, row, i, form);
  return at(cx, d, form, [&](const Datum& v) { return enum_of(table, v); });
}
/// The index of the body (or joint) a name names.
inline int index_at(const Context& cx, const Datum& row, size_t i, const std::vector<std::string>& names, const char* kind,
             const char* form) {
  const Datum& d = arg(cx, row, i, form);
  const std::string n = at(cx, d, form, name_of);
  const auto it = std::find(names.begin(), names.end(), n);
  if (it == names.end()) fail(cx, d, std::string(form) + ": no " + kind + " named " + n);
  return static_cast<int>(it - names.begin());
}
/// The numbers of the row's arguments, all of them.
inline std::vector<double> reals_after_key(const Context& cx, const Datum& row, const char* form) {
  std::vector<double> out;
  for (size_t i = 1; i < row.items.size(); ++i) out.push_back(real_at(cx, row, i, form));
  return out;
}
inline std::vector<Vec3> vec3s_after_key(const Context& cx, const Datum& row, const char* form) {
  if ((row.items.size() - 1) % 3 != 0) fail(cx, row, std::string("expected ") + form + ": a multiple of 3 numbers");
  std::vector<Vec3> out;
  for (size_t i = 1; i < row.items.size(); i += 3) out.push_back(vec3_at(cx, row, i, form));
  return out;
}

// ---------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------

inline Datum sym(std::string_view s) { return Datum::symbol(std::string(s)); }
inline Datum real(double v) { return Datum::real(v); }
template <class E, size_t N>
inline Datum enum_datum(const EnumName<E> (&table)[N], E v) { return sym(name_in(table, v)); }
/// (KEY ITEM ...)
inline Datum row(const char* key, std::vector<Datum> items) {
  items.insert(items.begin(), sym(key));
  return Datum::list(std::move(items));
}
inline void push_vec3(std::vector<Datum>& out, const Vec3& v) {
  out.push_back(real(v.x)), out.push_back(real(v.y)), out.push_back(real(v.z));
}

// ---------------------------------------------------------------------------
// The tables' rows
// ---------------------------------------------------------------------------

/// One row of a part's form (KEY ARG ...). `write` appends the part's rows of this key (none
/// for a field at a default the form leaves out, several for a repeated row); `read` reads one.
template <class T>
struct PartRow {
  const char* key;
  const char* doc;
  bool repeats;  ///< the row may occur more than once (a joint's axes)
  void (*read)(T& part, const Datum& row, const Context& cx, int& count);
  void (*write)(const T& part, const CreatureDef& c, std::vector<Datum>& out);
};

/// Reads the rows of a part (FORM HEAD... ROW ...) from item `first` on.
template <class T, size_t N>
void read_rows(T& part, const PartRow<T> (&rows)[N], const Datum& d, size_t first, const Context& cx, const char* form) {
  std::set<std::string> seen;
  int count = 0;
  for (size_t i = first; i < d.items.size(); ++i) {
    const Datum& r = d.items[i];
    const PartRow<T>* found = nullptr;
    if (r.kind == Datum::Kind::List && !r.items.empty() && r.items[0].kind == Datum::Kind::Symbol)
      for (const PartRow<T>& row : rows)
        if (r.items[0].text == row.key) found = &row;
    if (!found) {
      std::string keys;
      for (const PartRow<T>& row : rows) keys += std::string(keys.empty() ? "" : ", ") + "(" + row.key + " ...)";
      fail(cx, r, std::string("expected a row of ") + form + ": " + keys + "; found " + print_datum(r).substr(0, 60));
    }
    if (!found->repeats && !seen.insert(found->key).second) fail(cx, r, std::string("(") + found->key + " ...) given twice");
    found->read(part, r, cx, count);
  }
}

template <class T, size_t N>
void write_rows(const T& part, const PartRow<T> (&rows)[N], const CreatureDef& c, std::vector<Datum>& out) {
  for (const PartRow<T>& r : rows) r.write(part, c, out);
}

/// Reads the rows of a (reference ROW ...) form from item `first` on into `r`.
void read_reference(ReferenceClip& r, const Datum& d, size_t first, const Context& cx);
/// Appends the rows of the reference clip `r` of creature `c`.
void write_reference(const ReferenceClip& r, const CreatureDef& c, std::vector<Datum>& out);
/// Reads the rows of a (source-skeleton ROW ...) form from item `first` on into `s`.
void read_source_skeleton(BvhSkeleton& s, const Datum& d, size_t first, const Context& cx);
/// Appends the rows of the source skeleton `s` of creature `c`.
void write_source_skeleton(const BvhSkeleton& s, const CreatureDef& c, std::vector<Datum>& out);

}  // namespace evo::sim::detail::form
