// scheme/extension.hpp: the init function of libguile-evomotion, for load-extension and for
// the executable's scm_c_register_extension.
#pragma once

namespace evo::guile {
/// Defines every primitive and foreign-object type into the current module and exports them.
/// Safe to call more than once (the types are created once).
void init_extension();
}  // namespace evo::guile

/// The symbol load-extension looks up: "evomotion_init_extension".
extern "C" void evomotion_init_extension(void);

/// Stops the viewer's GL thread if it was started (scheme/viewer_glue.cpp); the executable
/// calls it before exit() so that Mesa's and LLVM's exit-time destructors never run under a
/// thread that is still drawing.
extern "C" void evomotion_stop_viewer(void);
