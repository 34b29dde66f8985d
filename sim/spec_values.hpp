// Internal to sim/: the datums of plain values (numbers, #t/#f, vectors, names, the enums the
// definitions hold) and the row of a plain field, for the definition tables (sim/spec.cpp).
// A reader throws evo::UsageError with what was expected ("must be ..."); the caller puts the
// setting's or field's name in front. Never included outside sim/*.cpp.
#pragma once

#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "sim/spec.hpp"

namespace evo::sim::detail {

// ---------------------------------------------------------------------------
// Datums of plain values. A reader throws UsageError with what was expected ("must be ...");
// the caller puts the setting's or field's name in front.
// ---------------------------------------------------------------------------

[[noreturn]] inline void expected(const std::string& what) { throw UsageError("must be " + what); }

inline double real_of(const Datum& v) {
  if (v.kind != Datum::Kind::Number) expected("a real number");
  return v.number;
}

inline long long integer_of(const Datum& v, long long lo, long long hi) {
  long long n = 0;
  const char* b = v.text.data();
  if (!v.text.empty() && *b == '+') ++b;
  const char* e = v.text.data() + v.text.size();
  if (!v.is_integer_literal() || std::from_chars(b, e, n).ptr != e || n < lo || n > hi)
    expected("an integer" + (lo == std::numeric_limits<int>::min() ? std::string() : " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"));
  return n;
}

inline int int_of(const Datum& v) {
  return static_cast<int>(integer_of(v, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

inline uint64_t u64_of(const Datum& v) {
  uint64_t n = 0;
  const char* b = v.text.data();
  if (!v.text.empty() && *b == '+') ++b;
  const char* e = v.text.data() + v.text.size();
  if (!v.is_integer_literal() || v.text[0] == '-' || std::from_chars(b, e, n).ptr != e)
    expected("an integer in [0, 2^64)");
  return n;
}

inline Datum u64_datum(uint64_t n) {
  Datum d = Datum::integer(0);
  d.text = std::to_string(n);
  d.number = static_cast<double>(n);
  return d;
}

inline bool bool_of(const Datum& v) {
  if (!v.is_boolean()) expected("#t or #f");
  return v.is_symbol("#t");
}

inline bool is_false(const Datum& v) { return v.is_symbol("#f"); }

/// The numbers of a vector or list of `n` reals.
inline std::vector<double> reals_of(const Datum& v, size_t n, const char* form) {
  if ((v.kind != Datum::Kind::Vector && v.kind != Datum::Kind::List) || v.items.size() != n) expected(form);
  std::vector<double> out;
  for (const Datum& x : v.items) {
    if (x.kind != Datum::Kind::Number) expected(form);
    out.push_back(x.number);
  }
  return out;
}

inline Vec3 vec3_of(const Datum& v) {
  const std::vector<double> d = reals_of(v, 3, "#(X Y Z)");
  return {d[0], d[1], d[2]};
}

inline Datum vec3_datum(const Vec3& v) { return Datum::vector({Datum::real(v.x), Datum::real(v.y), Datum::real(v.z)}); }

inline Quat quat_of(const Datum& v) {
  const std::vector<double> d = reals_of(v, 4, "#(W X Y Z)");
  return {d[0], d[1], d[2], d[3]};
}

inline Datum quat_datum(const Quat& q) {
  return Datum::vector({Datum::real(q.w), Datum::real(q.x), Datum::real(q.y), Datum::real(q.z)});
}

/// A name: a symbol (not #t or #f) or a string.
inline std::string name_of(const Datum& v) {
  if (!((v.kind == Datum::Kind::Symbol && !v.is_boolean()) || v.kind == Datum::Kind::String)) expected("a name");
  return v.text;
}

/// `s` as a symbol when it reads back as that symbol, else as a string.
inline Datum name_datum(const std::string& s) {
  try {
    const std::vector<Datum> d = read_data(s);
    if (d.size() == 1 && d[0].kind == Datum::Kind::Symbol && d[0].text == s && !d[0].is_boolean())
      return Datum::symbol(s);
  } catch (const ParseError&) {
  }
  return Datum::string(s);
}

// ---------------------------------------------------------------------------
// Names of the enums the definitions hold
// ---------------------------------------------------------------------------

inline constexpr EnumName<WorldDef::Friction> kFrictionNames[] = {
    {WorldDef::Friction::ForceLimit, "force-limit"},
    {WorldDef::Friction::Coulomb, "coulomb"},
};
inline constexpr EnumName<WorldDef::Solver> kSolverNames[] = {
    {WorldDef::Solver::Step, "step"},
    {WorldDef::Solver::QuickStep, "quickstep"},
    {WorldDef::Solver::Auto, "auto"},
};
inline constexpr EnumName<SceneEnding::Kind> kEndingNames[] = {
    {SceneEnding::Kind::Touch, "touch"},
    {SceneEnding::Kind::Pass, "pass"},
};
inline constexpr EnumName<EpisodeDef::Control> kControlNames[] = {
    {EpisodeDef::Control::Joint, "joint"},
    {EpisodeDef::Control::Simbicon, "simbicon"},
    {EpisodeDef::Control::Residual, "residual"},
};

template <class E, size_t N>
inline std::string_view name_in(const EnumName<E> (&table)[N], E v) {
  for (const EnumName<E>& r : table)
    if (r.value == v) return r.name;
  return "";
}

template <class E, size_t N>
inline bool find_in(const EnumName<E> (&table)[N], std::string_view name, E* out) {
  for (const EnumName<E>& r : table)
    if (name == r.name) {
      *out = r.value;
      return true;
    }
  return false;
}

/// "a, b or c" of a table's names.
template <class E, size_t N>
inline std::string names_of(const EnumName<E> (&table)[N]) {
  std::string out;
  for (size_t i = 0; i < N; ++i) out += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  return out;
}

template <class E, size_t N>
inline E enum_of(const EnumName<E> (&table)[N], const Datum& v) {
  E out{};
  if (v.kind != Datum::Kind::Symbol || !find_in(table, v.text, &out)) expected(names_of(table));
  return out;
}

inline ExitReason exit_of(const Datum& v) {
  ExitReason r{};
  if (v.kind != Datum::Kind::Symbol || !find_exit_reason(v.text, &r)) expected("an exit reason's name");
  return r;
}

inline Datum exit_datum(ExitReason r) { return Datum::symbol(std::string(exit_reason_name(r))); }

// ---------------------------------------------------------------------------
// A field's datum by its type, for the rows of plain fields
// ---------------------------------------------------------------------------

template <class T> T value_of(const Datum& v);
template <> inline double value_of<double>(const Datum& v) { return real_of(v); }
template <> inline int value_of<int>(const Datum& v) { return int_of(v); }
template <> inline uint64_t value_of<uint64_t>(const Datum& v) { return u64_of(v); }
template <> inline bool value_of<bool>(const Datum& v) { return bool_of(v); }
template <> inline Vec3 value_of<Vec3>(const Datum& v) { return vec3_of(v); }
template <> inline Quat value_of<Quat>(const Datum& v) { return quat_of(v); }
template <> inline std::string value_of<std::string>(const Datum& v) { return name_of(v); }
template <> inline WorldDef::Friction value_of<WorldDef::Friction>(const Datum& v) { return enum_of(kFrictionNames, v); }
template <> inline WorldDef::Solver value_of<WorldDef::Solver>(const Datum& v) { return enum_of(kSolverNames, v); }
template <> inline EpisodeDef::Control value_of<EpisodeDef::Control>(const Datum& v) { return enum_of(kControlNames, v); }
template <> inline std::vector<std::string> value_of<std::vector<std::string>>(const Datum& v) {
  if (v.kind != Datum::Kind::List) expected("a list of names");
  std::vector<std::string> out;
  for (const Datum& x : v.items) out.push_back(name_of(x));
  return out;
}

inline Datum datum_of(double v) { return Datum::real(v); }
inline Datum datum_of(int v) { return Datum::integer(v); }
inline Datum datum_of(uint64_t v) { return u64_datum(v); }
inline Datum datum_of(bool v) { return Datum::boolean(v); }
inline Datum datum_of(const Vec3& v) { return vec3_datum(v); }
inline Datum datum_of(const Quat& v) { return quat_datum(v); }
inline Datum datum_of(const std::string& v) { return Datum::string(v); }
inline Datum datum_of(WorldDef::Friction v) { return Datum::symbol(std::string(name_in(kFrictionNames, v))); }
inline Datum datum_of(WorldDef::Solver v) { return Datum::symbol(std::string(name_in(kSolverNames, v))); }
inline Datum datum_of(EpisodeDef::Control v) { return Datum::symbol(std::string(name_in(kControlNames, v))); }
inline Datum datum_of(const std::vector<std::string>& v) {
  std::vector<Datum> items;
  for (const std::string& s : v) items.push_back(Datum::string(s));
  return Datum::list(std::move(items));
}

template <class M> struct MemberOf;
template <class T, class F> struct MemberOf<F T::*> {
  using Owner = T;
  using Type = F;
};

/// The row of a plain field M (a pointer to member): its datum is its value's.
template <auto M>
constexpr FieldRow<typename MemberOf<decltype(M)>::Owner> field(const char* key, const char* doc) {
  using T = typename MemberOf<decltype(M)>::Owner;
  using F = typename MemberOf<decltype(M)>::Type;
  return {key, doc, [](T& d, const Datum& v) { d.*M = value_of<F>(v); }, [](const T& d) { return datum_of(d.*M); }};
}

// Scene boxes and endings as datums (sim/scene.cpp).

/// A scene box's datum in descriptions and definitions: (box TAG #(SX SY SZ) #(X Y Z) #(W X Y Z)),
/// the orientation left out when `short_form` and it is the identity.
Datum box_datum(const SceneBox& b, bool short_form);
/// The box of a box datum; a given orientation is normalized when `normalize`.
SceneBox box_of(const Datum& v, bool normalize);
/// An ending's whole datum in a definition: (KIND TAG #(POINT) #(NORMAL) EXIT).
Datum ending_datum(const SceneEnding& e);
/// The ending of an ending_datum.
SceneEnding ending_of(const Datum& v);

}  // namespace evo::sim::detail
