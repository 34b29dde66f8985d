// scheme/boundary.hpp: the one place where C++ and Guile meet.
//
// The two rules (docs/scheme.md, "The boundary"):
//   1. A Scheme error is a longjmp: it must never jump over a live C++ object with a destructor.
//   2. No C++ exception may escape into Guile.
//
// Every primitive is written in three steps:
//
//   SCM prim_genome_size(SCM g) {
//     require(is_genome(g), g, 1, "genome-size", "genome");      // (a) plain C type checks
//     return guarded("genome-size", [&] {                           // (b) the C++ body
//       return scm_from_size_t(genome_of(g).genome.size());
//     });
//   }                                                               // (c) errors raised here
//
// (a) runs before any C++ object exists, so the wrong-type-arg longjmp skips nothing.
// (b) runs inside run_guarded(): every exception is caught there and turned into Scheme data,
//     all C++ objects of the body are destroyed, and only then is the Scheme error raised,
//     from a frame that holds nothing but SCM values.
// Inside a body, create Scheme values only with calls that cannot raise: the constructors
// below, scm_from_double/int/size_t/uint64, scm_cons, scm_list_n, scm_values, and the wrap_*
// functions of glue.hpp. Call Scheme procedures only through Frame::call.
#pragma once

#include <libguile.h>

#include <string_view>
#include <type_traits>

namespace evo::guile {

/// The condition keys, interned once: `evomotion-parse-error`, `evomotion-usage-error`,
/// `evomotion-error`. Valid after init_boundary().
struct ConditionKeys {
  SCM parse;  ///< evo::ParseError
  SCM usage;  ///< evo::UsageError
  SCM other;  ///< any other std::exception (and unknown C++ exceptions)
};
/// The interned condition keys.
const ConditionKeys& condition_keys();
/// Interns the condition keys; called once by the extension's init function.
void init_boundary();

/// Thrown in C++ when a Scheme procedure called through Frame::call raised. It carries no SCM:
/// the Scheme exception itself waits in the Frame, on the stack, until the C++ frames are gone,
/// and is then raised again unchanged.
struct SchemeRaised {};

/// The per-call state of one guarded body. It lives on the stack of run_guarded() (where the
/// garbage collector sees its SCM fields), never on the heap.
class Frame {
 public:
  /// A frame of the guarded body of public procedure `subr` (named in errors).
  explicit Frame(const char* subr = nullptr) : subr_(subr) {}
  /// Applies `proc` to the list `args` under scm_c_catch, inside a continuation barrier. If
  /// Scheme raises, the exception is kept here and SchemeRaised is thrown, so the C++ frames in
  /// between unwind normally. Control may leave `proc` only by returning or raising:
  /// - re-entering a continuation captured inside `proc` after it returned, or leaving it by
  ///   invoking a continuation captured outside, is Guile's continuation-barrier error
  ///   (misc-error "invoking continuation would cross continuation barrier"), never a jump
  ///   into or over C++ frames;
  /// - an escape by abort-to-prompt (call/ec, escape continuations, prompts) is stopped where
  ///   it leaves `proc` and becomes an evomotion-usage-error of `subr` ("a non-local exit ...
  ///   is not supported"), raised like any other error after the C++ frames are gone, so
  ///   nothing leaks.
  SCM call(SCM proc, SCM args);
  /// The public procedure this frame belongs to (or nullptr).
  const char* subr() const { return subr_; }
  /// True once a Scheme callback has raised.
  bool scheme_raised() const { return raised_; }
  /// The key of the pending Scheme exception (as a catch handler sees it).
  SCM pending_key() const { return key_; }
  /// The arguments of the pending Scheme exception.
  SCM pending_args() const { return args_; }
  /// Records a Scheme exception (used by Frame::call's catch handler).
  void record(SCM key, SCM args) {
    raised_ = true;
    key_ = key;
    args_ = args;
  }

 private:
  const char* subr_ = nullptr;
  bool raised_ = false;
  SCM key_ = SCM_BOOL_F;
  SCM args_ = SCM_EOL;
};

/// A guarded body behind a plain function pointer: `closure` is the caller's lambda.
using BodyFn = SCM (*)(void* closure, Frame& frame);

/// Runs `body(closure, frame)`. Returns its result, or converts whatever it threw:
/// evo::ParseError -> evomotion-parse-error with data (FILE LINE COLUMN WHAT),
/// evo::UsageError -> evomotion-usage-error, other exceptions -> evomotion-error,
/// SchemeRaised -> the callback's own Scheme exception; and raises that Scheme error only
/// after the body's C++ frames are gone. `subr` names the public procedure in messages.
SCM run_guarded(const char* subr, BodyFn body, void* closure);

/// Runs a C++ body (a lambda taking no argument or a Frame&) under run_guarded(). The lambda
/// must capture by reference only: a live closure with a destructor would be jumped over.
template <class F>
SCM guarded(const char* subr, F&& body) {
  using Fn = std::remove_reference_t<F>;
  static_assert(std::is_trivially_destructible_v<Fn>,
                "guarded(): capture by reference; the closure must not own C++ objects");
  BodyFn fn = [](void* closure, Frame& frame) -> SCM {
    Fn& f = *static_cast<Fn*>(closure);
    if constexpr (std::is_invocable_v<Fn&, Frame&>) {
      return f(frame);
    } else {
      (void)frame;
      return f();
    }
  };
  return run_guarded(subr, fn, const_cast<void*>(static_cast<const void*>(&body)));
}

// ---------------------------------------------------------------------------
// Scheme values a body may create (none of these raises, short of running out of memory)
// ---------------------------------------------------------------------------

/// A Scheme string from UTF-8 text. Bytes that are not valid UTF-8 make the whole text be
/// read as Latin-1 instead of raising a decoding error.
SCM make_string(std::string_view text);
/// A Scheme symbol named by UTF-8 text (same fallback as make_string).
SCM make_symbol(std::string_view text);

// ---------------------------------------------------------------------------
// Raising errors from plain C checks (before any C++ object exists)
// ---------------------------------------------------------------------------

/// Raises wrong-type-arg for argument `pos` of `subr` unless `ok`; `expected` names the type.
/// Call only where no C++ object with a destructor is live.
void require(bool ok, SCM obj, int pos, const char* subr, const char* expected);

}  // namespace evo::guile
