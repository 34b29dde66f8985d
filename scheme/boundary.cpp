// scheme/boundary.cpp: run_guarded(), Frame::call() and the non-raising constructors.
// See boundary.hpp for the rules these implement.
#include "scheme/boundary.hpp"

#include "interp/interp.hpp"

#include <cstdint>
#include <exception>
#include <string>

namespace evo::guile {
namespace {

ConditionKeys g_keys{SCM_BOOL_F, SCM_BOOL_F, SCM_BOOL_F};
/// The key a catch handler sees for an exception raised with `raise' rather than `throw'.
SCM g_exception_key = SCM_BOOL_F;
/// Guile's raise-exception procedure, to re-raise such an exception object unchanged.
SCM g_raise_exception = SCM_BOOL_F;

/// The Scheme error a failed body leaves behind: plain SCM values, nothing to destroy.
struct Raised {
  SCM key = SCM_BOOL_F;   ///< #f while nothing failed
  SCM args = SCM_EOL;     ///< the throw arguments (scm-error style, or a callback's own)
};

/// (SUBR "~A" (MESSAGE) DATA): the scm-error argument layout, so the REPL prints
/// "In procedure SUBR: MESSAGE" and handlers can read DATA.
SCM error_args(const char* subr, std::string_view message, SCM data) {
  return scm_list_4(make_string(subr), make_string("~A"), scm_list_1(make_string(message)), data);
}

/// Runs the body and turns any exception into `out`. All C++ objects of the body (and the
/// caught exception) are destroyed when this function returns; it never raises itself.
__attribute__((noinline)) SCM capture(const char* subr, BodyFn body, void* closure, Raised* out) noexcept {
  Frame frame(subr);
  try {
    return body(closure, frame);
  } catch (const SchemeRaised&) {
    // handled below, from the frame
  } catch (const evo::ParseError& e) {
    out->key = g_keys.parse;
    SCM file = e.file().empty() ? SCM_BOOL_F : make_string(e.file());
    out->args = error_args(subr, e.what(),
                           scm_list_4(file, scm_from_int(e.line()), scm_from_int(e.column()),
                                      make_string(e.message())));
  } catch (const evo::UsageError& e) {
    out->key = g_keys.usage;
    out->args = error_args(subr, e.what(), SCM_BOOL_F);
  } catch (const std::exception& e) {
    out->key = g_keys.other;
    out->args = error_args(subr, e.what(), SCM_BOOL_F);
  } catch (...) {
    out->key = g_keys.other;
    out->args = error_args(subr, "unknown C++ exception", SCM_BOOL_F);
  }
  // A Scheme callback's exception is the root cause even when C++ code on the way out
  // translated the SchemeRaised into something else: raise the original, unchanged.
  if (frame.scheme_raised()) {
    out->key = frame.pending_key();
    out->args = frame.pending_args();
  }
  return SCM_UNSPECIFIED;
}

/// The state of one Frame::call: on the C stack, where the collector sees its SCM fields.
struct CallData {
  SCM proc;
  SCM args;
  Frame* frame;
  SCM result = SCM_UNSPECIFIED;
  bool throwing = false;  ///< an exception is on its way to Frame::call's catch
};

/// Runs when control leaves the callback non-locally (dynwind unwind handler, not on a normal
/// return). A throw to Frame::call's own catch is expected; anything else is an escape by
/// abort-to-prompt that would jump over the C++ frames of the guarded body: stop it here by
/// raising an error, which Frame::call's catch (still on the dynamic stack) receives.
/// The arguments of the escape error of `subr`. Its message string is destroyed when this
/// returns, so the throw that follows jumps over no C++ object (the leak check caught that).
__attribute__((noinline)) SCM escape_error_args(const char* subr) {
  const std::string message =
      std::string("a non-local exit (an escape continuation or abort-to-prompt) from a Scheme procedure called by ") +
      subr + " is not supported: return a value or raise an exception instead";
  return error_args(subr, message, SCM_BOOL_F);
}

void on_unwind(void* data) {
  auto* d = static_cast<CallData*>(data);
  if (d->throwing) return;
  const SCM args = escape_error_args(d->frame->subr() ? d->frame->subr() : "evomotion");
  scm_throw(g_keys.usage, args);  // only SCM values are live in this frame
}

/// The body of Frame::call's scm_c_catch: the callback inside a non-rewindable dynwind.
SCM call_body(void* data) {
  auto* d = static_cast<CallData*>(data);
  scm_dynwind_begin(static_cast<scm_t_dynwind_flags>(0));  // not rewindable: re-entry is an error
  scm_dynwind_unwind_handler(on_unwind, d, static_cast<scm_t_wind_flags>(0));
  SCM result = scm_apply_0(d->proc, d->args);
  scm_dynwind_end();
  return result;
}

/// Marks the throw that is about to unwind to Frame::call's catch (pre-unwind handler).
SCM call_pre_unwind(void* data, SCM, SCM) {
  static_cast<CallData*>(data)->throwing = true;
  return SCM_UNSPECIFIED;
}

SCM call_handler(void* data, SCM key, SCM args) {
  static_cast<CallData*>(data)->frame->record(key, args);
  return SCM_UNSPECIFIED;
}

/// The continuation barrier's body: the catch around the callback.
void* barrier_body(void* data) {
  auto* d = static_cast<CallData*>(data);
  d->result = scm_c_catch(SCM_BOOL_T, call_body, d, call_handler, d, call_pre_unwind, d);
  return nullptr;
}

/// True if `s` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates).
bool valid_utf8(std::string_view s) {
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len;
    uint32_t cp;
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + len > n) return false;
    for (size_t k = 1; k < len; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
      return false;
    if (cp >= 0xD800 && cp <= 0xDFFF) return false;
    i += len;
  }
  return true;
}

}  // namespace

const ConditionKeys& condition_keys() { return g_keys; }

void init_boundary() {
  if (scm_is_true(g_keys.parse)) return;
  g_keys.parse = scm_permanent_object(scm_from_utf8_symbol("evomotion-parse-error"));
  g_keys.usage = scm_permanent_object(scm_from_utf8_symbol("evomotion-usage-error"));
  g_keys.other = scm_permanent_object(scm_from_utf8_symbol("evomotion-error"));
  g_exception_key = scm_permanent_object(scm_from_utf8_symbol("%exception"));
  g_raise_exception = scm_permanent_object(scm_variable_ref(scm_c_public_lookup("guile", "raise-exception")));
}

SCM Frame::call(SCM proc, SCM args) {
  CallData data{proc, args, this};
  // The barrier makes continuations that would enter or leave the callback an error; the
  // catch inside it receives every exception, so the barrier itself never reports one.
  scm_c_with_continuation_barrier(barrier_body, &data);
  if (raised_) throw SchemeRaised{};
  return data.result;
}

SCM run_guarded(const char* subr, BodyFn body, void* closure) {
  Raised raised;
  SCM result = capture(subr, body, closure, &raised);
  if (scm_is_false(raised.key)) return result;
  // No C++ object is live in this frame (Raised holds only SCM values): safe to longjmp.
  if (scm_is_eq(raised.key, g_exception_key) && scm_is_pair(raised.args))
    scm_call_1(g_raise_exception, scm_car(raised.args));  // an exception object (raise), as it was
  scm_throw(raised.key, raised.args);
  return SCM_UNSPECIFIED;  // not reached
}

SCM make_string(std::string_view text) {
  if (valid_utf8(text)) return scm_from_utf8_stringn(text.data(), text.size());
  return scm_from_latin1_stringn(text.data(), text.size());
}

SCM make_symbol(std::string_view text) {
  if (valid_utf8(text)) return scm_from_utf8_symboln(text.data(), text.size());
  return scm_from_latin1_symboln(text.data(), text.size());
}

void require(bool ok, SCM obj, int pos, const char* subr, const char* expected) {
  if (!ok) scm_wrong_type_arg_msg(subr, pos, obj, expected);
}

}  // namespace evo::guile
