// scheme/main.cpp: the evomotion executable.
//
// It boots Guile, registers the statically linked extension (so the module's load-extension
// needs no dlopen), puts the modules found relative to the executable (bin/../scheme in a
// build tree, bin/../share/guile/site/3.0 in an install prefix; either may have been copied or
// moved) first on %load-path, and hands the command line to (evomotion main), where the modes
// live (docs/scheme.md).
#include "scheme/cluster_main.hpp"
#include "scheme/extension.hpp"

#include <libguile.h>

#include <algorithm>
#include <clocale>
#include <cstdio>
#include <string>
#include <vector>

#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

/// The name the built-in extension is registered under; (evomotion builtin) gives it to
/// (evomotion config).
constexpr const char* kBuiltinExtension = "evomotion-builtin";

/// The init function in the form scm_c_register_extension wants.
void init_registered(void*) { evomotion_init_extension(); }

/// Body of (evomotion builtin): %evomotion-builtin-extension, the name to load-extension.
void init_builtin_module(void*) {
  scm_c_define("%evomotion-builtin-extension", scm_from_utf8_string(kBuiltinExtension));
  scm_c_export("%evomotion-builtin-extension", nullptr);
}

/// Registers the statically linked extension and the module (evomotion builtin) that tells
/// (evomotion config) to load it (so no dlopen of a libguile-evomotion happens).
void register_extension() {
  scm_c_register_extension(kBuiltinExtension, "evomotion_init_extension", init_registered, nullptr);
  scm_c_define_module("evomotion builtin", init_builtin_module, nullptr);
}

/// The directory holding this executable (from /proc/self/exe, symlinks resolved), or "".
std::string executable_dir() {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "";
  self[n] = '\0';
  const char* slash = std::strrchr(self, '/');
  return slash ? std::string(self, static_cast<size_t>(slash - self)) : std::string();
}

/// True if DIR holds the (evomotion) modules.
bool has_modules(const std::string& dir) {
  return access((dir + "/evomotion/main.scm").c_str(), R_OK) == 0;
}

/// Where this executable's modules are: next to it in a build tree (bin/../scheme) or an
/// install prefix (bin/../share/guile/site/3.0), wherever the tree or prefix was copied or
/// moved to; "" if neither holds them (then %load-path and the configured install directory
/// are searched).
std::string own_module_dir() {
  const std::string bin = executable_dir();
  if (bin.empty()) return "";
  for (const char* relative : {EVO_BIN_TO_BUILD_SCHEME, EVO_BIN_TO_INSTALLED_SCHEME}) {
    const std::string dir = bin + "/" + relative;
    if (has_modules(dir)) return dir;
  }
  return "";
}

/// True if every module source under `own` (evomotion.scm and evomotion/*.scm) has a compiled
/// form under `compiled` at least as new. Guile loads a stale .go's source instead, with a note
/// on stderr per module; a tree copied without its timestamps (cp -r) would get them all, so
/// then the modules are left to run interpreted, quietly.
bool compiled_fresh(const std::string& own, const std::string& compiled) {
  auto mtime = [](const std::string& path, struct timespec* t) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) return false;
    *t = st.st_mtim;
    return true;
  };
  auto older = [](const struct timespec& a, const struct timespec& b) {
    return a.tv_sec < b.tv_sec || (a.tv_sec == b.tv_sec && a.tv_nsec < b.tv_nsec);
  };
  std::vector<std::string> modules = {"evomotion"};
  if (DIR* d = opendir((own + "/evomotion").c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".scm") == 0 && name != "config.scm")
        modules.push_back("evomotion/" + name.substr(0, name.size() - 4));
    }
    closedir(d);
  }
  for (const std::string& m : modules) {
    struct timespec source {}, go {};
    if (!mtime(own + "/" + m + ".scm", &source)) continue;
    if (!mtime(compiled + "/" + m + ".go", &go) || older(go, source)) return false;
  }
  return true;
}

/// Puts the compiled modules that belong to the module directory `own` (build/scheme-ccache
/// beside build/scheme, or the prefix's lib/guile/3.0/site-ccache) first on
/// %load-compiled-path, if they were built (EVO_COMPILE_SCHEME). Guile then loads a module's
/// .go in place of its source when the .go is the newer (docs/scheme.md, "Compiled modules").
void add_compiled_dir(const std::string& own) {
  const std::string bin = executable_dir();
  const bool build_tree = own == bin + "/" + EVO_BIN_TO_BUILD_SCHEME;
  const std::string dir = bin + "/" + (build_tree ? EVO_BIN_TO_BUILD_CCACHE : EVO_BIN_TO_INSTALLED_CCACHE);
  if (access((dir + "/evomotion/main.go").c_str(), R_OK) != 0) return;
  if (!compiled_fresh(own, dir)) return;
  SCM compiled = scm_c_lookup("%load-compiled-path");
  scm_variable_set_x(compiled, scm_cons(scm_from_utf8_string(dir.c_str()), scm_variable_ref(compiled)));
}

/// Puts this executable's modules first on %load-path (or, when they are not beside it, the
/// configured install directory last). Returns the directories searched, for the message when
/// the modules are missing.
std::vector<std::string> set_load_path() {
  SCM load_path = scm_c_lookup("%load-path");
  SCM dirs = scm_variable_ref(load_path);
  std::vector<std::string> searched;
  const std::string bin = executable_dir();
  if (!bin.empty()) {
    searched.push_back(bin + "/" + EVO_BIN_TO_BUILD_SCHEME);
    searched.push_back(bin + "/" + EVO_BIN_TO_INSTALLED_SCHEME);
  }
  const std::string own = own_module_dir();
  if (!own.empty()) {
    dirs = scm_cons(scm_from_utf8_string(own.c_str()), dirs);
    add_compiled_dir(own);
  } else {
    dirs = scm_append(scm_list_2(dirs, scm_list_1(scm_from_utf8_string(EVO_INSTALLED_SCHEME_DIR))));
  }
  scm_variable_set_x(load_path, dirs);
  for (SCM d = dirs; scm_is_pair(d); d = scm_cdr(d))
    if (scm_is_string(scm_car(d))) {
      char* c = scm_to_utf8_string(scm_car(d));
      if (std::find(searched.begin(), searched.end(), c) == searched.end()) searched.emplace_back(c);
      std::free(c);
    }
  return searched;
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
  const std::vector<std::string> searched = set_load_path();
  if (scm_is_false(scm_sys_search_load_path(scm_from_utf8_string("evomotion/main.scm")))) {
    std::fprintf(stderr, "evomotion: cannot find the (evomotion) Scheme modules (evomotion/main.scm); searched:\n");
    for (const std::string& dir : searched) std::fprintf(stderr, "  %s\n", dir.c_str());
    std::fprintf(stderr, "Reinstall evomotion (cmake --install), or add the directory holding evomotion.scm to GUILE_LOAD_PATH.\n");
    std::exit(70);
  }
  scm_set_program_arguments(argc, argv, nullptr);
  SCM status = scm_c_catch(SCM_BOOL_T, run_main, nullptr, report_fatal, nullptr, nullptr, nullptr);
  // Every Scheme port's buffer is written before exit(), here on the Guile thread, rather than
  // left to Guile's own exit-time cleanup: the last lines and an error message must not be lost.
  scm_flush_all_ports();
  // The viewer's thread stops before exit(): after (view ...) it may still be drawing, and
  // exit() destroys Mesa's and LLVM's statics (docs/viewer.md, "At exit").
  evomotion_stop_viewer();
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
  // The collector's defaults, unless the user set them (bench/README.md, "Where the quartic's
  // CPU time went"): loading (evomotion) leaves 3-4 MB of live Scheme heap, which every
  // collection marks, and a run adds little (genomes live in the C++ heap). From Guile's
  // small initial heap the quartic benchmark collected about twice as often as from a 16 MiB
  // one (larger heaps cost more in first-touch page faults than they save). One marker: the
  // heap is too small for a second marker thread to shorten a collection by much, that
  // thread's CPU time is on top of the collection's, and the cores are for the episode
  // worker threads.
  setenv("GC_INITIAL_HEAP_SIZE", "16M", 0);
  setenv("GC_MARKERS", "1", 0);
  // The user's locale for text (so ports are UTF-8 where the terminal is), but C numbers:
  // genome text, checkpoints and tables must read back the same under any locale.
  std::setlocale(LC_ALL, "");
  std::setlocale(LC_NUMERIC, "C");
  scm_boot_guile(argc, argv, inner_main, nullptr);
  return 0;  // not reached
}
