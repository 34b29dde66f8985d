// scheme/viewer_glue.cpp: the viewer's primitives: %view, %view-close, %view-status,
// %snapshot, %record (evo_viewer), %plot-history, %plot-series and %sparkline (evo_plot).
//
// Boundary (boundary.hpp): every argument is type-checked with plain predicates before any
// C++ object exists; the C++ body runs under guarded(); all Scheme data is converted into C++
// values (controllers, task definitions, captions) before anything is handed to the GL
// thread, which therefore never sees an SCM and never calls Scheme. No SCM is kept anywhere.
//
// These primitives are defined by their own init function, evomotion_init_viewer, which
// (evomotion viewer) loads into (evomotion primitives). A static registrar below registers it
// with scm_c_register_extension for any library name, so the same load-extension call works
// in plain guile (the extension is already loaded) and in the evomotion executable (the glue
// is linked in), and never dlopens a second copy of the glue.
//
// Without evo_viewer (no GLFW/GL/stb at configure time), EVO_WITH_VIEWER is undefined and the
// viewer primitives raise a usage error saying so; the plot primitives need only evo_plot.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#ifdef EVO_WITH_PLOT
#include "viewer/plot.hpp"
#endif
#ifdef EVO_WITH_VIEWER
#include "viewer/viewer.hpp"
#endif

namespace evo::guile {

/// Defines the viewer and plot primitives into the current module and exports them.
void init_viewer_glue();

namespace {

/// True for a (NAME . REAL) pair.
bool is_term(SCM x) { return scm_is_pair(x) && is_name(SCM_CAR(x)) && is_real(SCM_CDR(x)); }

/// True for a caption list (TASK GENERATION FITNESS TERMS LABEL NOTE): TASK, LABEL and NOTE
/// strings, GENERATION an integer or #f, FITNESS a real or #f, TERMS a list of (NAME . REAL);
/// NOTE is shown after the fitness ("" hides it).
bool is_caption(SCM x) {
  if (scm_ilength(x) != 6) return false;
  SCM task = scm_list_ref(x, scm_from_int(0)), gen = scm_list_ref(x, scm_from_int(1));
  SCM fit = scm_list_ref(x, scm_from_int(2)), terms = scm_list_ref(x, scm_from_int(3));
  SCM label = scm_list_ref(x, scm_from_int(4)), note = scm_list_ref(x, scm_from_int(5));
  return scm_is_string(task) && (scm_is_false(gen) || is_int_in(gen, -1, 1 << 30)) &&
         (scm_is_false(fit) || is_real(fit)) && is_list_of(terms, is_term) && scm_is_string(label) &&
         scm_is_string(note);
}

/// True for a <controller>, as a plain function for is_list_of.
bool is_controller_fn(SCM x) { return is_controller(x); }

/// True for a non-empty list of controllers.
bool is_controller_list(SCM x) { return scm_ilength(x) > 0 && is_list_of(x, is_controller_fn); }

/// True for a list of captions.
bool is_caption_list(SCM x) { return is_list_of(x, is_caption); }

/// True for a list of reals.
bool is_real_list(SCM x) { return scm_ilength(x) >= 0 && is_list_of(x, is_real); }

/// True for a string.
bool is_string(SCM x) { return scm_is_string(x); }

/// True for a (LABEL . YS) pair: LABEL a string or symbol, YS a list or vector of reals.
bool is_series(SCM x) { return scm_is_pair(x) && is_name(SCM_CAR(x)) && is_real_sequence(SCM_CDR(x)); }

#ifdef EVO_WITH_VIEWER
/// The C++ caption of a checked caption list.
viewer::Caption caption_of(SCM x) {
  viewer::Caption c;
  c.task = to_string(scm_list_ref(x, scm_from_int(0)));
  SCM gen = scm_list_ref(x, scm_from_int(1)), fit = scm_list_ref(x, scm_from_int(2));
  if (scm_is_true(gen)) c.generation = to_int(gen);
  if (scm_is_true(fit)) c.has_fitness = true, c.fitness = to_double(fit);
  for (SCM t = scm_list_ref(x, scm_from_int(3)); scm_is_pair(t); t = SCM_CDR(t))
    c.terms.emplace_back(to_string(SCM_CAR(SCM_CAR(t))), to_double(SCM_CDR(SCM_CAR(t))));
  c.label = to_string(scm_list_ref(x, scm_from_int(4)));
  c.fitness_note = to_string(scm_list_ref(x, scm_from_int(5)));
  return c;
}
#else
/// The error every viewer primitive raises in a build without evo_viewer.
[[noreturn]] void no_viewer() {
  throw UsageError("this evomotion was built without the viewer (GLFW, OpenGL and stb were not found; "
                   "run tools/install-deps and reconfigure)");
}
#endif

/// (%view CONTROLLERS DEF CAPTIONS INDEX): show the controllers in the live window, starting
/// with entry INDEX; returns once the window shows it.
SCM prim_view(SCM controllers, SCM def, SCM captions, SCM index) {
  require(is_controller_list(controllers), controllers, 1, "view", "non-empty list of controllers");
  require(is_task_def(def), def, 2, "view", "task definition");
  require(is_caption_list(captions) && scm_ilength(captions) == scm_ilength(controllers), captions, 3, "view",
          "list of captions, one per controller");
  require(is_int_in(index, 0, 1 << 30), index, 4, "view", "entry index");
  return guarded("view", [&] {
#ifdef EVO_WITH_VIEWER
    viewer::Show show;
    show.task = task_def_of(def).def;
    for (SCM c = controllers, k = captions; scm_is_pair(c); c = SCM_CDR(c), k = SCM_CDR(k))
      show.entries.push_back({controller_of(SCM_CAR(c)).controller, caption_of(SCM_CAR(k))});
    show.index = to_int(index);
    viewer::view(std::move(show));
    return SCM_UNSPECIFIED;
#else
    no_viewer();
    return SCM_UNSPECIFIED;
#endif
  });
}

/// (%view-close): close the live window if it is open.
SCM prim_view_close() {
  return guarded("view-close", [&] {
#ifdef EVO_WITH_VIEWER
    viewer::GlThread::shared().close_window();
#endif
    return SCM_UNSPECIFIED;
  });
}

/// (%view-status): ((open . BOOL) (entry . N) (entries . N) (frame . N) (paused . BOOL) (speed . X)).
SCM prim_view_status() {
  return guarded("view-status", [&] {
#ifdef EVO_WITH_VIEWER
    const viewer::WindowStatus s = viewer::GlThread::shared().status();
    auto entry = [](const char* key, SCM v) { return scm_cons(scm_from_utf8_symbol(key), v); };
    return scm_list_n(entry("open", scm_from_bool(s.open)), entry("entry", scm_from_int(s.entry)),
                      entry("entries", scm_from_int(s.entries)), entry("frame", scm_from_int(s.frame)),
                      entry("paused", scm_from_bool(s.paused)), entry("speed", scm_from_double(s.speed)),
                      SCM_UNDEFINED);
#else
    return scm_list_1(scm_cons(scm_from_utf8_symbol("open"), SCM_BOOL_F));
#endif
  });
}

/// (%snapshot C DEF FILE WIDTH HEIGHT STEP CAPTION): write frame STEP as a PNG; returns the run.
SCM prim_snapshot(SCM c, SCM def, SCM file, SCM width, SCM height, SCM step, SCM caption) {
  require(is_controller(c), c, 1, "snapshot", "controller");
  require(is_task_def(def), def, 2, "snapshot", "task definition");
  require(scm_is_string(file), file, 3, "snapshot", "file name");
  require(is_int_in(width, 1, 8192), width, 4, "snapshot", "width in 1..8192");
  require(is_int_in(height, 1, 8192), height, 5, "snapshot", "height in 1..8192");
  require(is_int_in(step, 0, 1 << 30), step, 6, "snapshot", "step");
  require(is_caption(caption), caption, 7, "snapshot", "caption");
  return guarded("snapshot", [&] {
#ifdef EVO_WITH_VIEWER
    const sim::TaskDef& task = task_def_of(def).def;
    sim::RunRecord r = viewer::snapshot(task, controller_of(c).controller, to_string(file), to_int(width),
                                        to_int(height), to_int(step), caption_of(caption));
    return wrap_run(run_box(task, std::move(r)));
#else
    no_viewer();
    return SCM_UNSPECIFIED;
#endif
  });
}

/// (%require-display): raises the viewer's no-display error (naming record) unless the
/// environment names a display, so record can refuse before it says it is encoding.
SCM prim_require_display() {
  return guarded("record", [&]() -> SCM {
#ifdef EVO_WITH_VIEWER
    viewer::require_display();
#else
    no_viewer();
#endif
    return SCM_UNSPECIFIED;
  });
}

/// (%record C DEF FILE WIDTH HEIGHT FPS CAPTION PROGRESS): write a clip through ffmpeg; returns
/// the run. PROGRESS is #f or a procedure (DONE TOTAL) of frames, called on this thread.
SCM prim_record(SCM c, SCM def, SCM file, SCM width, SCM height, SCM fps, SCM caption, SCM progress) {
  require(is_controller(c), c, 1, "record", "controller");
  require(is_task_def(def), def, 2, "record", "task definition");
  require(scm_is_string(file), file, 3, "record", "file name");
  require(is_int_in(width, 1, 8192), width, 4, "record", "width in 1..8192");
  require(is_int_in(height, 1, 8192), height, 5, "record", "height in 1..8192");
  require(is_real(fps) && scm_to_double(fps) > 0 && scm_to_double(fps) <= 1000, fps, 6, "record",
          "frames per second in (0, 1000]");
  require(is_caption(caption), caption, 7, "record", "caption");
  require(scm_is_false(progress) || is_procedure(progress), progress, 8, "record", "procedure or #f");
  return guarded("record", [&](Frame& frame) -> SCM {
#ifdef EVO_WITH_VIEWER
    const sim::TaskDef& task = task_def_of(def).def;
    viewer::RecordProgress report;
    if (scm_is_true(progress))
      report = [&](int done, int total) { frame.call(progress, scm_list_2(scm_from_int(done), scm_from_int(total))); };
    sim::RunRecord r = viewer::record(task, controller_of(c).controller, to_string(file), to_int(width),
                                      to_int(height), to_double(fps), caption_of(caption), report);
    return wrap_run(run_box(task, std::move(r)));
#else
    (void)frame;
    no_viewer();
    return SCM_UNSPECIFIED;
#endif
  });
}

/// (%plot-history FILE GENERATIONS BEST MEAN MEDIAN SIZES WIDTH HEIGHT TITLE): the SVG plot.
SCM prim_plot_history(SCM file, SCM gens, SCM best, SCM mean, SCM median, SCM sizes, SCM width, SCM height,
                      SCM title) {
  require(scm_is_string(file), file, 1, "plot-history", "file name");
  require(is_real_list(gens), gens, 2, "plot-history", "list of generations");
  const long n = scm_ilength(gens);
  require(is_real_list(best) && scm_ilength(best) == n, best, 3, "plot-history", "list of reals, one per generation");
  require(is_real_list(mean) && scm_ilength(mean) == n, mean, 4, "plot-history", "list of reals, one per generation");
  require(is_real_list(median) && scm_ilength(median) == n, median, 5, "plot-history",
          "list of reals, one per generation");
  require(is_real_list(sizes) && scm_ilength(sizes) == n, sizes, 6, "plot-history",
          "list of reals, one per generation");
  require(is_int_in(width, 1, 100000), width, 7, "plot-history", "width");
  require(is_int_in(height, 1, 100000), height, 8, "plot-history", "height");
  require(is_string(title), title, 9, "plot-history", "title string");
  return guarded("plot-history", [&] {
#ifdef EVO_WITH_PLOT
    const std::vector<double> g = to_doubles(gens), b = to_doubles(best), m = to_doubles(mean),
                              md = to_doubles(median), s = to_doubles(sizes);
    std::vector<viewer::HistoryPoint> h;
    for (size_t i = 0; i < g.size(); ++i) h.push_back({static_cast<int>(g[i]), b[i], m[i], md[i], s[i]});
    viewer::plot_history(h, to_string(file), to_int(width), to_int(height), to_string(title));
    return SCM_UNSPECIFIED;
#else
    throw UsageError("this evomotion was built without evo_plot");
    return SCM_UNSPECIFIED;
#endif
  });
}

#ifdef EVO_WITH_PLOT
/// The lines and options of a series plot (%plot-series, %series-svg), from arguments
/// already checked.
struct SeriesPlot {
  std::vector<viewer::Series> lines;
  viewer::SeriesPlotOptions options;
};

SeriesPlot series_plot(SCM series, SCM title, SCM x_label, SCM y_label, SCM width, SCM height) {
  SeriesPlot p;
  for (SCM s = series; scm_is_pair(s); s = SCM_CDR(s))
    p.lines.push_back({to_string(SCM_CAAR(s)), to_doubles(SCM_CDAR(s))});
  p.options.width = to_int(width);
  p.options.height = to_int(height);
  p.options.title = to_string(title);
  p.options.x_label = to_string(x_label);
  p.options.y_label = to_string(y_label);
  return p;
}
#endif

/// True for a (LABEL . REALS) pair with a string LABEL (%series-svg's series).
bool is_string_series(SCM x) { return scm_is_pair(x) && scm_is_string(SCM_CAR(x)) && is_real_sequence(SCM_CDR(x)); }

/// (%series-svg XS SERIES TITLE X-LABEL Y-LABEL WIDTH HEIGHT): the SVG text of plot-series's
/// plot (viewer::series_svg), for inlining.
SCM prim_series_svg(SCM xs, SCM series, SCM title, SCM x_label, SCM y_label, SCM width, SCM height) {
  require(is_real_sequence(xs), xs, 1, "series-svg", "list or vector of reals");
  require(is_list_of(series, is_string_series), series, 2, "series-svg", "list of (label . reals)");
  require(scm_is_string(title), title, 3, "series-svg", "title string");
  require(scm_is_string(x_label), x_label, 4, "series-svg", "x label string");
  require(scm_is_string(y_label), y_label, 5, "series-svg", "y label string");
  require(is_int_in(width, 1, 100000), width, 6, "series-svg", "width");
  require(is_int_in(height, 1, 100000), height, 7, "series-svg", "height");
  return guarded("series-svg", [&] {
#ifdef EVO_WITH_PLOT
    const SeriesPlot p = series_plot(series, title, x_label, y_label, width, height);
    return make_string(viewer::series_svg(to_doubles(xs), p.lines, p.options));
#else
    throw UsageError("this evomotion was built without evo_plot");
    return SCM_UNSPECIFIED;
#endif
  });
}

/// (%plot-series FILE XS SERIES TITLE X-LABEL Y-LABEL WIDTH HEIGHT): the SVG line plot of
/// SERIES, a list of (LABEL . YS). Only the types are checked here: the counts, the lengths,
/// the size and finite x values are checked by viewer::series_svg (usage errors).
SCM prim_plot_series(SCM file, SCM xs, SCM series, SCM title, SCM x_label, SCM y_label, SCM width, SCM height) {
  require(scm_is_string(file), file, 1, "plot-series", "file name");
  require(is_real_sequence(xs), xs, 2, "plot-series", "list or vector of reals");
  require(is_list_of(series, is_series), series, 3, "plot-series", "list of (label . reals)");
  require(is_string(title), title, 4, "plot-series", "title string");
  require(is_string(x_label), x_label, 5, "plot-series", "x label string");
  require(is_string(y_label), y_label, 6, "plot-series", "y label string");
  require(is_int_in(width, 1, 100000), width, 7, "plot-series", "width");
  require(is_int_in(height, 1, 100000), height, 8, "plot-series", "height");
  return guarded("plot-series", [&] {
#ifdef EVO_WITH_PLOT
    const SeriesPlot p = series_plot(series, title, x_label, y_label, width, height);
    viewer::plot_series(to_string(file), to_doubles(xs), p.lines, p.options);
    return SCM_UNSPECIFIED;
#else
    throw UsageError("this evomotion was built without evo_plot");
    return SCM_UNSPECIFIED;
#endif
  });
}

/// (%sparkline VALUES WIDTH): a string of block characters, one per value (the last WIDTH).
SCM prim_sparkline(SCM values, SCM width) {
  require(is_real_sequence(values), values, 1, "sparkline", "list or vector of reals");
  require(is_int_in(width, 0, 1 << 30), width, 2, "sparkline", "non-negative width");
  return guarded("sparkline", [&] {
#ifdef EVO_WITH_PLOT
    const std::vector<double> v = to_doubles(values);
    return make_string(viewer::sparkline(v, static_cast<size_t>(to_int(width))));
#else
    throw UsageError("this evomotion was built without evo_plot");
    return SCM_UNSPECIFIED;
#endif
  });
}

/// The viewer primitives' init function in the form scm_c_register_extension wants.
void init_registered(void*) { init_viewer_glue(); }

/// Registers evomotion_init_viewer for every library name at load time (see the top comment).
const bool g_registered = [] {
  scm_c_register_extension(nullptr, "evomotion_init_viewer", init_registered, nullptr);
  return true;
}();

}  // namespace

void init_plot_glue() { define_primitive("%series-svg", prim_series_svg); }

void init_viewer_glue() {
  (void)g_registered;
  define_primitive("%view", prim_view);
  define_primitive("%view-close", prim_view_close);
  define_primitive("%view-status", prim_view_status);
  define_primitive("%snapshot", prim_snapshot);
  define_primitive("%record", prim_record);
  define_primitive("%require-display", prim_require_display);
  define_primitive("%plot-history", prim_plot_history);
  define_primitive("%plot-series", prim_plot_series);
  define_primitive("%sparkline", prim_sparkline);
}

}  // namespace evo::guile

/// The symbol (evomotion viewer) asks load-extension for.
extern "C" void evomotion_init_viewer(void) { evo::guile::init_viewer_glue(); }

extern "C" void evomotion_stop_viewer(void) {
#ifdef EVO_WITH_VIEWER
  evo::viewer::stop_gl_thread();
#endif
}
