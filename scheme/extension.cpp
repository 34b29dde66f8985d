// scheme/extension.cpp: the entry point of libguile-evomotion.
//
// (evomotion primitives) calls (load-extension EXTENSION "evomotion_init_extension"); the init
// function defines every %-primitive and foreign-object type into that module and exports them.
// The evomotion executable registers the same function with scm_c_register_extension.
#include "scheme/extension.hpp"

#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <iterator>
#include <string>

namespace evo::guile {

void define_subr(const char* name, int required, int optional, scm_t_subr fn) {
  scm_c_define_gsubr(name, required, optional, 0, fn);
  scm_c_export(name, nullptr);
}

void define_foreign_type(SCM& type, const char* name, std::initializer_list<const char*> slots,
                         scm_t_struct_finalize finalizer, bool exported) {
  if (scm_is_false(type)) {
    SCM slot_list = SCM_EOL;
    for (auto it = std::rbegin(slots); it != std::rend(slots); ++it)
      slot_list = scm_cons(scm_from_utf8_symbol(*it), slot_list);
    type = scm_permanent_object(scm_make_foreign_object_type(scm_from_utf8_symbol(name), slot_list, finalizer));
  }
  if (exported) {
    const std::string binding = std::string("<") + name + ">";
    scm_c_define(binding.c_str(), type);
    scm_c_export(binding.c_str(), nullptr);
  }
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
  init_clip_glue();
  init_run_glue();
  init_evaluator_glue();
  init_population_glue();
  init_xml_glue();
  init_profile_glue();
  init_gltf_glue();
  init_plot_glue();
  init_tune_glue();
  define_primitive("%evomotion-extension-version", prim_version);
}

}  // namespace evo::guile

extern "C" void evomotion_init_extension(void) { evo::guile::init_extension(); }
