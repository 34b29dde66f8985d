// scheme/arguments.cpp: argument predicates and conversions (see arguments.hpp).
#include "scheme/arguments.hpp"

#include "interp/interp.hpp"
#include "scheme/boundary.hpp"

#include <cmath>
#include <cstdlib>
#include <memory>

namespace evo::guile {

bool is_name(SCM x) { return scm_is_string(x) || scm_is_symbol(x); }

bool is_list_of(SCM x, bool (*pred)(SCM)) {
  if (scm_ilength(x) < 0) return false;  // improper or circular
  for (; scm_is_pair(x); x = SCM_CDR(x))
    if (!pred(SCM_CAR(x))) return false;
  return true;
}

bool is_real(SCM x) { return scm_is_real(x); }

bool is_real_sequence(SCM x) {
  if (scm_is_vector(x)) {
    const size_t n = scm_c_vector_length(x);
    for (size_t i = 0; i < n; ++i)
      if (!scm_is_real(scm_c_vector_ref(x, i))) return false;
    return true;
  }
  return is_list_of(x, is_real);
}

bool is_u64(SCM x) { return scm_is_exact_integer(x) && scm_is_unsigned_integer(x, 0, UINT64_MAX); }

bool is_int_in(SCM x, int lo, int hi) { return scm_is_exact_integer(x) && scm_is_signed_integer(x, lo, hi); }

bool is_symbol(SCM x) { return scm_is_symbol(x); }

bool is_procedure(SCM x) { return scm_is_true(scm_procedure_p(x)); }

bool is_symbol_entry(SCM x) { return scm_is_pair(x) && scm_is_symbol(SCM_CAR(x)); }

std::string to_string(SCM name) {
  SCM str = scm_is_symbol(name) ? scm_symbol_to_string(name) : name;
  size_t len = 0;
  std::unique_ptr<char, void (*)(void*)> bytes(scm_to_utf8_stringn(str, &len), std::free);
  return std::string(bytes.get(), len);
}

std::vector<std::string> to_strings(SCM list) {
  std::vector<std::string> out;
  for (; scm_is_pair(list); list = SCM_CDR(list)) out.push_back(to_string(SCM_CAR(list)));
  return out;
}

std::vector<double> to_doubles(SCM sequence) {
  std::vector<double> out;
  if (scm_is_vector(sequence)) {
    const size_t n = scm_c_vector_length(sequence);
    for (size_t i = 0; i < n; ++i) out.push_back(scm_to_double(scm_c_vector_ref(sequence, i)));
    return out;
  }
  for (; scm_is_pair(sequence); sequence = SCM_CDR(sequence)) out.push_back(scm_to_double(SCM_CAR(sequence)));
  return out;
}

uint64_t to_u64(SCM x) { return scm_to_uint64(x); }

int to_int(SCM x) { return scm_to_int(x); }

double to_double(SCM x) { return scm_to_double(x); }

double finite_real(const std::string& label, SCM v) {
  if (!scm_is_real(v)) throw UsageError(label + " must be a real number");
  const double d = scm_to_double(v);
  if (!std::isfinite(d)) throw UsageError(label + " must be finite");
  return d;
}

int int_in(const std::string& label, SCM v, int lo, int hi) {
  if (!is_int_in(v, lo, hi))
    throw UsageError(label + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return scm_to_int(v);
}

namespace {

evo::Datum to_datum_at(const std::string& label, SCM v, int depth) {
  auto refuse = [&](const std::string& what) -> void {
    throw UsageError(label + " must be " + what + ", not " + to_string(scm_object_to_string(v, SCM_UNDEFINED)));
  };
  if (depth > 1000) refuse("nested at most 1000 levels deep");
  if (scm_is_exact_integer(v)) {
    evo::Datum d = evo::Datum::integer(0);
    d.text = to_string(scm_number_to_string(v, scm_from_int(10)));
    d.number = scm_to_double(v);
    if (!std::isfinite(d.number)) refuse("an integer of at most 308 digits");
    return d;
  }
  if (scm_is_real(v)) {
    const double x = scm_to_double(v);
    if (!std::isfinite(x)) refuse("a finite number");
    return evo::Datum::real(x);
  }
  if (scm_is_bool(v)) return evo::Datum::boolean(scm_is_true(v));
  if (scm_is_symbol(v)) return evo::Datum::symbol(to_string(v));
  if (scm_is_string(v)) return evo::Datum::string(to_string(v));
  if (scm_is_vector(v)) {
    std::vector<evo::Datum> items;
    const size_t n = scm_c_vector_length(v);
    for (size_t i = 0; i < n; ++i) items.push_back(to_datum_at(label, scm_c_vector_ref(v, i), depth + 1));
    return evo::Datum::vector(std::move(items));
  }
  if (scm_is_null(v) || (scm_is_pair(v) && scm_ilength(v) >= 0)) {
    std::vector<evo::Datum> items;
    for (SCM r = v; scm_is_pair(r); r = SCM_CDR(r)) items.push_back(to_datum_at(label, SCM_CAR(r), depth + 1));
    return evo::Datum::list(std::move(items));
  }
  refuse("a number, symbol, boolean, string, list or vector");
  return {};
}

}  // namespace

evo::Datum to_datum(const std::string& label, SCM v) { return to_datum_at(label, v, 0); }

SCM datum_to_scm(const evo::Datum& d) {
  switch (d.kind) {
    case evo::Datum::Kind::Number:
      if (d.is_integer_literal()) {
        SCM n = scm_c_locale_stringn_to_number(d.text.data(), d.text.size(), 10);
        if (scm_is_true(n)) return n;
      }
      return scm_from_double(d.number);
    case evo::Datum::Kind::Symbol:
      if (d.is_boolean()) return scm_from_bool(d.text == "#t");
      return make_symbol(d.text);
    case evo::Datum::Kind::String: return make_string(d.text);
    case evo::Datum::Kind::Vector: {
      SCM out = scm_c_make_vector(d.items.size(), SCM_BOOL_F);
      for (size_t i = 0; i < d.items.size(); ++i) scm_c_vector_set_x(out, i, datum_to_scm(d.items[i]));
      return out;
    }
    case evo::Datum::Kind::List: break;
  }
  SCM out = SCM_EOL;
  for (size_t i = d.items.size(); i-- > 0;) out = scm_cons(datum_to_scm(d.items[i]), out);
  return out;
}

SCM make_string_list(const std::vector<std::string>& names) {
  SCM out = SCM_EOL;
  for (auto it = names.rbegin(); it != names.rend(); ++it) out = scm_cons(make_string(*it), out);
  return out;
}

SCM make_symbol_list(const std::vector<std::string>& names) {
  SCM out = SCM_EOL;
  for (auto it = names.rbegin(); it != names.rend(); ++it) out = scm_cons(make_symbol(*it), out);
  return out;
}

}  // namespace evo::guile
