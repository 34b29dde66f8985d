// evomotion viewer/plot: fitness-history plots, multi-series line plots and text sparklines
// (target evo_plot).
//
// No GL, no Guile, no GLFW: the scheme layer links this for (plot-history ...),
// (plot-series ...) and the progress line's sparkline, and it works on any machine. The SVG writer is the project's
// own (a few hundred bytes of markup per series). See docs/viewer.md.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace evo::viewer {

/// One generation of an evolve run's history.
struct HistoryPoint {
  int generation = 0;      ///< generation number
  double best = 0.0;       ///< best fitness (non-finite: no valid individual; not drawn)
  double mean = 0.0;       ///< mean fitness of the valid individuals
  double median = 0.0;     ///< median fitness of the valid individuals
  double mean_size = 0.0;  ///< mean genome size (nodes per controller)
};

/// The largest magnitude a plot draws (1e100). A finite value beyond it is left out like a
/// non-finite one (a gap in its line) and the plot says how many were, in a text of class
/// "beyond-limit" ("3 values beyond ±1e+100 not drawn"); the range of +-1e308 would overflow.
inline constexpr double kPlotLimit = 1e100;

/// An SVG document (width x height pixels) with two panels over the generations: best, mean
/// and median fitness on top, mean genome size below, with axes, ticks and a legend.
/// Non-finite values leave gaps. Throws evo::UsageError for an empty history or a size
/// below 200 x 150.
std::string history_svg(std::span<const HistoryPoint> history, int width = 800, int height = 500,
                        const std::string& title = "fitness history");

/// Writes history_svg() to `path` atomically (evo::write_file_atomic).
void plot_history(std::span<const HistoryPoint> history, const std::string& path, int width = 800,
                  int height = 500, const std::string& title = "fitness history");

/// One line of a series plot: its legend label and one y value per x.
struct Series {
  std::string label;      ///< legend text
  std::vector<double> y;  ///< one value per x (non-finite: not drawn; leaves a gap)
};

/// The layout and texts of series_svg() and plot_series().
struct SeriesPlotOptions {
  int width = 800;                     ///< pixels, at least 200
  int height = 450;                    ///< pixels, at least 150
  std::string title;                   ///< above the panel (empty: none)
  std::string x_label = "generation";  ///< below the x axis
  std::string y_label;                 ///< beside the y axis (empty: none)
};

/// The most series one plot draws (one colour and dash pattern each).
inline constexpr size_t max_series = 8;

/// An SVG document with one panel: each series as a line over `x` (each with its own colour
/// and dash pattern), axes, ticks and a legend naming every label. Non-finite y values leave
/// gaps. Throws evo::UsageError ("plot-series: ...") for no series, more than max_series,
/// an empty `x` or one with a value not finite or beyond +-kPlotLimit, a series whose length differs from `x`, or a size below
/// 200 x 150.
std::string series_svg(std::span<const double> x, std::span<const Series> series,
                       const SeriesPlotOptions& o = {});

/// Writes series_svg() to `path` atomically (evo::write_file_atomic).
void plot_series(const std::string& path, std::span<const double> x, std::span<const Series> series,
                 const SeriesPlotOptions& o = {});

/// A UTF-8 sparkline of `values`, one block character (U+2581..U+2588, "▁" to "█") per value
/// scaled between the finite minimum and maximum (all equal: the middle block). A non-finite
/// value is a space. With `width` > 0 only the last `width` values are drawn.
std::string sparkline(std::span<const double> values, size_t width = 0);

}  // namespace evo::viewer
