// Internal to sim/: the check every definition's validate() makes. Never included outside
// sim/*.cpp.
#pragma once

#include <string>

#include "interp/interp.hpp"

namespace evo::sim::detail {

/// The checks of one definition struct's validate(): `require(ok, what)` throws
/// evo::UsageError "DEF: what" unless `ok`, DEF naming the struct ("WorldDef", ...).
struct DefinitionCheck {
  const char* def;  ///< the struct's name, the message's prefix
  /// Throws evo::UsageError "DEF: what" unless `ok`.
  void operator()(bool ok, const std::string& what) const {
    if (!ok) throw evo::UsageError(std::string(def) + ": " + what);
  }
};

}  // namespace evo::sim::detail
