// scheme/arguments.hpp: checking and converting primitive arguments.
//
// Two kinds of function, used at two different moments (see boundary.hpp):
//   - is_* predicates never raise and never allocate C++ objects: combine them with require()
//     at the top of a primitive, before guarded();
//   - to_* conversions build C++ values from arguments already checked; call them only inside a
//     guarded body. They throw C++ exceptions (UsageError), never Scheme errors.
#pragma once

#include <libguile.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "interp/interp.hpp"

namespace evo::guile {

/// True for a string or a symbol.
bool is_name(SCM x);
/// True for a proper list (possibly empty) whose elements all satisfy `pred`.
bool is_list_of(SCM x, bool (*pred)(SCM));
/// True for a real number (exact or inexact).
bool is_real(SCM x);
/// True for a proper list or a vector of real numbers.
bool is_real_sequence(SCM x);
/// True for an exact integer in [0, 2^64).
bool is_u64(SCM x);
/// True for an exact integer in [lo, hi].
bool is_int_in(SCM x, int lo, int hi);
/// True for a symbol.
bool is_symbol(SCM x);
/// True for a procedure.
bool is_procedure(SCM x);
/// True for (SYMBOL . VALUE): an entry of a settings, options or fields alist.
bool is_symbol_entry(SCM x);

/// The text of a string or symbol (checked by is_name), as UTF-8.
std::string to_string(SCM name);
/// The texts of a list of names (checked by is_list_of(x, is_name)).
std::vector<std::string> to_strings(SCM list);
/// The values of a list or vector of reals (checked by is_real_sequence).
std::vector<double> to_doubles(SCM sequence);
/// An exact integer checked by is_u64.
uint64_t to_u64(SCM x);
/// An integer checked by is_int_in.
int to_int(SCM x);
/// A real checked by is_real.
double to_double(SCM x);

/// The value `v` named `label` (e.g. "task setting gravity", "#:mutation") as a finite real;
/// throws UsageError "LABEL must be a real number" or "LABEL must be finite" otherwise.
double finite_real(const std::string& label, SCM v);
/// The value `v` named `label` as an int in [lo, hi]; throws UsageError
/// "LABEL must be an integer in [LO, HI]" otherwise.
int int_in(const std::string& label, SCM v, int lo, int hi);

/// The list of Scheme strings for `names`. Never raises (see boundary.hpp).
SCM make_string_list(const std::vector<std::string>& names);
/// The list of Scheme symbols for `names`. Never raises.
SCM make_symbol_list(const std::vector<std::string>& names);

/// The one converter between Scheme values and interp's Datum (the value language of the
/// definition specs, sim/spec.hpp, and of .gp files): exact integers, finite reals (an exact
/// fraction as its nearest double), symbols, #t and #f, strings, proper lists and vectors.
/// Throws UsageError "LABEL must be ..." for any other value (a non-finite number, a pair
/// that is not a list, a procedure) or nesting deeper than 1000 levels; call it inside a
/// guarded body.
evo::Datum to_datum(const std::string& label, SCM v);
/// The Scheme value of a datum: an integer literal as an exact integer, any other number as
/// a real, #t and #f as booleans, and each other kind as its Scheme kind. Never raises but
/// for lack of memory.
SCM datum_to_scm(const evo::Datum& d);

/// One row of an enum's symbol table: interp's EnumName (a value and the symbol Scheme spells
/// it with). Each enum the glue reads or writes has one such table, in the layer that owns the
/// enum (interp's kLimitTypeNames, ...; the glue's own enums here), so a value is named once.
template <class E>
using SymbolName = evo::EnumName<E>;

/// The symbol of `v` in `table`, or "" if absent.
template <class E, size_t N>
const char* symbol_of(const SymbolName<E> (&table)[N], E v) {
  for (const SymbolName<E>& row : table)
    if (row.value == v) return row.name;
  return "";
}

/// The value named `name` in `table` into `*out`; false if absent.
template <class E, size_t N>
bool value_of(const SymbolName<E> (&table)[N], std::string_view name, E* out) {
  for (const SymbolName<E>& row : table)
    if (name == row.name) {
      *out = row.value;
      return true;
    }
  return false;
}

/// The symbols of `table` for an error message: "a, b or c".
template <class E, size_t N>
std::string symbols_of(const SymbolName<E> (&table)[N]) {
  std::string out;
  for (size_t i = 0; i < N; ++i) out += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  return out;
}

}  // namespace evo::guile
