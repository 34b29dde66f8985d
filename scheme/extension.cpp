// scheme/extension.cpp: the entry point of libguile-evomotion.
//
// (evomotion primitives) calls (load-extension EXTENSION "evomotion_init_extension"); the init
// function defines every %-primitive and foreign-object type into that module and exports them.
// The evomotion executable registers the same function with scm_c_register_extension.
#include "scheme/extension.hpp"

#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

namespace evo::guile {

void define_primitive(const char* name, int required, int optional, int rest, scm_t_subr fn) {
  scm_c_define_gsubr(name, required, optional, rest, fn);
  scm_c_export(name, nullptr);
}

bool is_instance(SCM x, SCM type) { return SCM_STRUCTP(x) && scm_is_eq(SCM_STRUCT_VTABLE(x), type); }

namespace {

/// (%evomotion-extension-version): the version the extension was built as.
SCM prim_version() { return make_string(EVO_VERSION); }

}  // namespace

void init_extension() {
  init_boundary();
  init_operators_glue();
  init_genome_glue();
  init_controller_glue();
  init_creature_inputs();
  init_task_glue();
  init_run_glue();
  init_population_glue();
  init_xml_glue();
  init_profile_glue();
  init_gltf_glue();
  define_primitive("%evomotion-extension-version", 0, 0, 0, reinterpret_cast<scm_t_subr>(prim_version));
}

}  // namespace evo::guile

extern "C" void evomotion_init_extension(void) { evo::guile::init_extension(); }
