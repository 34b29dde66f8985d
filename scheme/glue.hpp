// scheme/glue.hpp: what the *_glue.cpp files share: the wrapped C++ values, their Guile
// foreign-object types and the init function of each file.
//
// Each wrapped value is immutable once wrapped: primitives return new objects rather than
// changing one, so a value seen from Scheme never changes under it. A foreign object holds
// one pointer to a heap "box"; its finalizer deletes the box. Controllers are the exception:
// a <controller> has no finalizer and points into a finalized store that it keeps alive,
// one store per wrapped population (wrap_controllers).
#pragma once

#include <libguile.h>

#include "interp/interp.hpp"
#include "scheme/arguments.hpp"

#include <initializer_list>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace evo::guile {

/// An operator set as Scheme sees it: shared, so genomes read with it can keep it.
using SharedOps = std::shared_ptr<const OperatorSet>;

/// The C++ value behind a Scheme <operator-set>.
struct OperatorSetBox {
  SharedOps ops;  ///< never null
};

/// The C++ value behind a Scheme <genome>: the genome and the operator set it was read or made
/// with, so printing and evaluation know its input names.
struct GenomeBox {
  Genome genome;  ///< the postfix genome
  SharedOps ops;  ///< never null
};

/// The C++ value behind a Scheme <controller>: one genome per DOF over one operator set, the
/// creature it drives and its metadata, i.e. exactly what a .gp file holds.
struct ControllerBox {
  Controller controller;  ///< DOF names and genomes
  SharedOps ops;          ///< the operator set of every genome; never null
  std::string creature;   ///< the creature name, e.g. "sims"
  std::vector<std::pair<std::string, std::string>> meta;  ///< (key, canonical value text)
};

/// Defines the subr `name` in the current module (the one calling load-extension) and exports
/// it; define_primitive is the typed front end.
void define_subr(const char* name, int required, int optional, scm_t_subr fn);

/// Defines the primitive `name` as `fn` in the current module (the one calling
/// load-extension) and exports it. The arity is `fn`'s parameter count, of which the last
/// `Optional` are optional (SCM_UNDEFINED when not given): define_primitive("%genome-size", f),
/// define_primitive<1>("%export-bvh", g). A primitive takes and returns SCM values only.
template <int Optional = 0, class... Args>
void define_primitive(const char* name, SCM (*fn)(Args...)) {
  static_assert((std::is_same_v<Args, SCM> && ...), "a primitive's parameters are all SCM");
  static_assert(Optional >= 0 && Optional <= static_cast<int>(sizeof...(Args)),
                "more optional parameters than the primitive has");
  define_subr(name, static_cast<int>(sizeof...(Args)) - Optional, Optional, reinterpret_cast<scm_t_subr>(fn));
}

/// The finalizer of a foreign object whose slot 0 holds the `Box*` it owns.
template <class Box>
void delete_box(SCM obj) {
  delete static_cast<Box*>(scm_foreign_object_ref(obj, 0));
}

/// Makes `type`, once (it stays #f until then; a permanent object after), the foreign-object
/// type `name` with the slots `slots` and `finalizer` (nullptr: none), and when `exported`
/// defines and exports it as <name> in the current module (each module loading the extension
/// gets the binding; the type is the same).
void define_foreign_type(SCM& type, const char* name, std::initializer_list<const char*> slots,
                         scm_t_struct_finalize finalizer, bool exported = true);

/// True if `x` is an instance of the foreign-object type `type` (exactly; no subclasses).
bool is_instance(SCM x, SCM type);

/// True if `x` is a <genome>.
bool is_genome(SCM x);
/// The box of a checked <genome>.
const GenomeBox& genome_of(SCM x);
/// Wraps a genome and its operator set in a new <genome>. Callable inside a guarded body.
SCM wrap_genome(Genome genome, SharedOps ops);

/// True if `x` is an <operator-set>.
bool is_operator_set(SCM x);
/// The operator set of a checked <operator-set>.
const SharedOps& operator_set_of(SCM x);
/// Wraps an operator set in a new <operator-set>. Callable inside a guarded body.
SCM wrap_operator_set(SharedOps ops);
/// True if two operator sets agree on primitives, input names and constant range.
bool same_operator_set(const OperatorSet& a, const OperatorSet& b);

/// True if `x` is a <controller>.
bool is_controller(SCM x);
/// The box of a checked <controller>.
const ControllerBox& controller_of(SCM x);
/// Wraps a controller in a new <controller>. Callable inside a guarded body.
SCM wrap_controller(ControllerBox box);
/// Wraps controllers in a new Scheme vector of <controller>s, all views into one finalized
/// store (one finalizer and one registered allocation for the lot). Callable inside a
/// guarded body.
SCM wrap_controllers(std::vector<ControllerBox> boxes);

/// The input slot names of a creature, by name. THE one registry of creature inputs: the sim
/// integration replaces its body by sim's CreatureDef::inputs(). Throws UsageError if unknown.
std::vector<std::string> creature_inputs(const std::string& creature);
/// The creature names creature_inputs() knows.
std::vector<std::string> known_creatures();

/// Creates the <operator-set> type (once) and defines its primitives.
void init_operators_glue();
/// Creates the <genome> type (once) and defines its primitives.
void init_genome_glue();
/// Creates the <controller> type (once) and defines its primitives.
void init_controller_glue();
/// Defines the creature-input primitives (%creature-inputs, %known-creatures).
void init_creature_inputs();
/// Creates the <cmaes> type (once) and defines the constant-tuning primitives (tune_glue.cpp).
void init_tune_glue();

/// The symbols of interp's LimitType (genome limits: #:limit, #:limit-type).
inline constexpr const auto& kLimitNames = kLimitTypeNames;

}  // namespace evo::guile
