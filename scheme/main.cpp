// scheme/main.cpp: the evomotion executable.
//
// It boots Guile, registers the statically linked extension (so the module's load-extension
// needs no dlopen), points %load-path at the build tree's modules when it runs from the build
// tree, and hands the command line to (evomotion main), where the modes live (docs/scheme.md).
#include "scheme/cluster_main.hpp"
#include "scheme/extension.hpp"

#include <libguile.h>

#include <clocale>

#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace {

/// The init function in the form scm_c_register_extension wants.
void init_registered(void*) { evomotion_init_extension(); }

/// Registers the built-in extension under every name a copy of (evomotion config) may ask for:
/// the build tree's library and the installed one.
void register_extension() {
  scm_c_register_extension(EVO_BUILD_EXTENSION, "evomotion_init_extension", init_registered, nullptr);
  scm_c_register_extension(EVO_INSTALLED_EXTENSION, "evomotion_init_extension", init_registered, nullptr);
}

/// True if this process is the executable in the build tree's bin directory.
bool running_from_build_tree() {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return false;
  self[n] = '\0';
  const char* slash = std::strrchr(self, '/');
  if (!slash) return false;
  const size_t dir_len = static_cast<size_t>(slash - self);
  return dir_len == std::strlen(EVO_BUILD_BIN_DIR) && std::strncmp(self, EVO_BUILD_BIN_DIR, dir_len) == 0;
}

/// Body of the catch around the Scheme entry point: (exit-status (main (command-line))).
SCM run_main(void*) {
  SCM main = scm_c_public_ref("evomotion main", "main");
  return scm_call_1(main, scm_program_arguments());
}

/// An error escaped (evomotion main) itself, e.g. the modules are missing: print it, fail.
SCM report_fatal(void*, SCM key, SCM args) {
  SCM port = scm_current_error_port();
  scm_puts("evomotion: ", port);
  scm_call_4(scm_c_public_ref("guile", "print-exception"), port, SCM_BOOL_F, key, args);
  return scm_from_int(70);
}

/// Guile's main: everything that follows scm_boot_guile.
void inner_main(void*, int argc, char** argv) {
  register_extension();
  // From the build tree: the build tree's modules first. Installed: the installed modules,
  // after whatever GUILE_LOAD_PATH and Guile's own site directories give.
  SCM load_path = scm_c_lookup("%load-path");
  SCM dirs = scm_variable_ref(load_path);
  if (running_from_build_tree())
    dirs = scm_cons(scm_from_utf8_string(EVO_BUILD_SCHEME_DIR), dirs);
  else
    dirs = scm_append(scm_list_2(dirs, scm_list_1(scm_from_utf8_string(EVO_INSTALLED_SCHEME_DIR))));
  scm_variable_set_x(load_path, dirs);
  scm_set_program_arguments(argc, argv, nullptr);
  SCM status = scm_c_catch(SCM_BOOL_T, run_main, nullptr, report_fatal, nullptr, nullptr, nullptr);
  std::exit(scm_is_integer(status) && scm_is_signed_integer(status, 0, 255) ? scm_to_int(status) : 0);
}

}  // namespace

/// Starts Guile with the (evomotion) modules; see docs/scheme.md for the modes.
int main(int argc, char** argv) {
  // Under mpirun or srun, ranks other than 0 evaluate episodes and never boot Guile.
  if (const int status = evo::guile::start_cluster(&argc, &argv); status >= 0) return status;
  // Modules run interpreted unless the user asks for auto-compilation: no compiler chatter on
  // stderr and no cache writes in the home directory for a command-line tool.
  setenv("GUILE_AUTO_COMPILE", "0", 0);
  // The user's locale for text (so ports are UTF-8 where the terminal is), but C numbers:
  // genome text, checkpoints and tables must read back the same under any locale.
  std::setlocale(LC_ALL, "");
  std::setlocale(LC_NUMERIC, "C");
  scm_boot_guile(argc, argv, inner_main, nullptr);
  return 0;  // not reached
}
