// viewer/plot.cpp: the fitness-history and series SVG writers and the text sparkline.
#include "viewer/plot.hpp"

#include "interp/interp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace evo::viewer {
namespace {

/// A number as short SVG text (two decimals at most).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

/// Text safe in XML element content and quoted attributes: &, <, >, " and ' as character
/// references; the bytes XML 1.0 cannot hold (C0 controls other than tab, newline and carriage
/// return) and U+FFFE/U+FFFF as U+FFFD. The same rule as (evomotion markup)'s markup.
std::string escape(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else if (c == '\'') out += "&#39;";
    else if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') out += "\xEF\xBF\xBD";
    else if (c == 0xEF && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0xBF &&
             (static_cast<unsigned char>(text[i + 2]) == 0xBE || static_cast<unsigned char>(text[i + 2]) == 0xBF)) {
      out += "\xEF\xBF\xBD";
      i += 2;
    } else out += static_cast<char>(c);
  }
  return out;
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` ticks over `span`.
double tick_step(double span, int count) {
  const double raw = span / std::max(count, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

/// One plot panel: a rectangle in pixels and the data range it maps.
struct Panel {
  double left, top, width, height;  ///< pixel rectangle
  double x0, x1, y0, y1;            ///< data range
  /// Pixel x of data x.
  double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  /// Pixel y of data y.
  double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

/// True for a value a plot draws: finite and within +-kPlotLimit (beyond it the span of a
/// range overflows to infinity and every coordinate becomes nan).
bool plottable(double v) { return std::isfinite(v) && std::fabs(v) <= kPlotLimit; }

/// The number of finite values beyond +-kPlotLimit in `v`: drawn as gaps and stated.
size_t beyond_limit(std::span<const double> v) {
  return static_cast<size_t>(std::count_if(v.begin(), v.end(), [](double y) { return std::isfinite(y) && !plottable(y); }));
}

/// The note a plot carries when it left out finite values beyond +-kPlotLimit, at (x, y).
std::string beyond_note(size_t dropped, double x, double y) {
  if (dropped == 0) return "";
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", kPlotLimit);
  return "<text class=\"beyond-limit\" x=\"" + num(x) + "\" y=\"" + num(y) + "\" text-anchor=\"end\" fill=\"#d62728\">" +
         std::to_string(dropped) + (dropped == 1 ? " value" : " values") + " beyond \u00b1" + limit +
         " not drawn</text>\n";
}

/// The plottable range of several series, widened when flat and padded by 5 percent.
void finite_range(const std::vector<std::vector<double>>& series, double* lo, double* hi) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const auto& s : series)
    for (double v : s)
      if (plottable(v)) *lo = std::min(*lo, v), *hi = std::max(*hi, v);
  if (!std::isfinite(*lo)) *lo = 0.0, *hi = 1.0;
  if (*hi - *lo < 1e-12) *lo -= 0.5, *hi += 0.5;
  const double pad = 0.05 * (*hi - *lo);
  *lo -= pad;
  *hi += pad;
}

/// Axes, grid lines and tick labels of a panel; with `whole_x` the x ticks are whole numbers.
void axes(std::ostringstream& out, const Panel& p, const std::string& ylabel, bool xlabels, bool whole_x) {
  out << "<rect x=\"" << num(p.left) << "\" y=\"" << num(p.top) << "\" width=\"" << num(p.width)
      << "\" height=\"" << num(p.height) << "\" fill=\"#fbfbfb\" stroke=\"#888\"/>\n";
  const double ys = tick_step(p.y1 - p.y0, 5);
  for (double y = std::ceil(p.y0 / ys) * ys; y <= p.y1 + 1e-9; y += ys) {
    out << "<line x1=\"" << num(p.left) << "\" x2=\"" << num(p.left + p.width) << "\" y1=\"" << num(p.py(y))
        << "\" y2=\"" << num(p.py(y)) << "\" stroke=\"#e2e2e2\"/>\n";
    out << "<text x=\"" << num(p.left - 6) << "\" y=\"" << num(p.py(y) + 4)
        << "\" text-anchor=\"end\">" << num(y) << "</text>\n";
  }
  const double xs = whole_x ? std::max(1.0, tick_step(p.x1 - p.x0, 8)) : tick_step(p.x1 - p.x0, 8);
  for (double x = std::ceil(p.x0 / xs) * xs; x <= p.x1 + 1e-9; x += xs) {
    out << "<line x1=\"" << num(p.px(x)) << "\" x2=\"" << num(p.px(x)) << "\" y1=\"" << num(p.top + p.height)
        << "\" y2=\"" << num(p.top + p.height + 4) << "\" stroke=\"#888\"/>\n";
    if (xlabels)
      out << "<text x=\"" << num(p.px(x)) << "\" y=\"" << num(p.top + p.height + 17)
          << "\" text-anchor=\"middle\">" << num(x) << "</text>\n";
  }
  out << "<text x=\"" << num(p.left - 44) << "\" y=\"" << num(p.top + p.height / 2) << "\" transform=\"rotate(-90 "
      << num(p.left - 44) << " " << num(p.top + p.height / 2) << ")\" text-anchor=\"middle\">" << escape(ylabel)
      << "</text>\n";
}

/// The values `v` over `x` (one x per value) as polylines (a value not plottable breaks the line), with
/// a dot per point when there are 60 or fewer. `dash` is empty or a stroke-dasharray attribute.
void series(std::ostringstream& out, const Panel& p, std::span<const double> x, std::span<const double> v,
            const char* colour, const char* dash) {
  std::string points;
  auto flush = [&] {
    if (!points.empty())
      out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\"" << dash << " points=\""
          << points << "\"/>\n";
    points.clear();
  };
  for (size_t i = 0; i < v.size(); ++i) {
    if (!plottable(v[i])) {
      flush();
      continue;
    }
    points += num(p.px(x[i])) + "," + num(p.py(v[i])) + " ";
    if (v.size() <= 60)
      out << "<circle cx=\"" << num(p.px(x[i])) << "\" cy=\"" << num(p.py(v[i]))
          << "\" r=\"2.5\" fill=\"" << colour << "\"/>\n";
  }
  flush();
}

}  // namespace

std::string history_svg(std::span<const HistoryPoint> history, int width, int height, const std::string& title) {
  if (history.empty()) throw UsageError("plot-history: the history is empty");
  if (width < 200 || height < 150) throw UsageError("plot-history: the size must be at least 200 x 150");
  std::vector<double> gens, best, mean, median, size;
  for (const HistoryPoint& p : history) {
    gens.push_back(p.generation);
    best.push_back(p.best);
    mean.push_back(p.mean);
    median.push_back(p.median);
    size.push_back(p.mean_size);
  }
  double x0 = history.front().generation, x1 = history.front().generation;
  for (const HistoryPoint& p : history) x0 = std::min<double>(x0, p.generation), x1 = std::max<double>(x1, p.generation);
  if (x1 - x0 < 1) x0 -= 0.5, x1 += 0.5;

  const double left = 70, right = 20, top = 40, gap = 36, bottom = 40;
  const double inner = height - top - gap - bottom;
  Panel fit{left, top, width - left - right, inner * 0.65, x0, x1, 0, 1};
  Panel sz{left, top + fit.height + gap, width - left - right, inner * 0.35, x0, x1, 0, 1};
  finite_range({best, mean, median}, &fit.y0, &fit.y1);
  finite_range({size}, &sz.y0, &sz.y1);

  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << num(width / 2.0) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << escape(title)
      << "</text>\n";
  axes(out, fit, "fitness", false, true);
  axes(out, sz, "mean size", true, true);
  out << "<text x=\"" << num(left + fit.width / 2) << "\" y=\"" << num(height - 6.0)
      << "\" text-anchor=\"middle\">generation</text>\n";
  series(out, fit, gens, median, "#2ca02c", " stroke-dasharray=\"2 3\"");
  series(out, fit, gens, mean, "#ff7f0e", " stroke-dasharray=\"6 3\"");
  series(out, fit, gens, best, "#1f77b4", "");
  series(out, sz, gens, size, "#7f4fbf", "");
  out << beyond_note(beyond_limit(best) + beyond_limit(mean) + beyond_limit(median), left + fit.width - 6, top + 14)
      << beyond_note(beyond_limit(size), left + sz.width - 6, sz.top + 14);
  const char* names[] = {"best", "mean", "median"};
  const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c"};
  for (int i = 0; i < 3; ++i) {
    const double x = left + 10 + i * 80, y = top + 14;
    out << "<line x1=\"" << num(x) << "\" x2=\"" << num(x + 18) << "\" y1=\"" << num(y - 4) << "\" y2=\""
        << num(y - 4) << "\" stroke=\"" << colours[i] << "\" stroke-width=\"2\"/>"
        << "<text x=\"" << num(x + 22) << "\" y=\"" << num(y) << "\">" << names[i] << "</text>\n";
  }
  out << "</svg>\n";
  return out.str();
}

void plot_history(std::span<const HistoryPoint> history, const std::string& path, int width, int height,
                  const std::string& title) {
  write_file_atomic(path, history_svg(history, width, height, title));
}

std::string series_svg(std::span<const double> x, std::span<const Series> series_list, const SeriesPlotOptions& o) {
  if (series_list.empty()) throw UsageError("plot-series: there are no series");
  if (series_list.size() > max_series)
    throw UsageError("plot-series: at most " + std::to_string(max_series) + " series, not " +
                     std::to_string(series_list.size()));
  if (x.empty()) throw UsageError("plot-series: there are no x values");
  for (const Series& s : series_list)
    if (s.y.size() != x.size())
      throw UsageError("plot-series: series \"" + s.label + "\" has " + std::to_string(s.y.size()) +
                       " values for " + std::to_string(x.size()) + " x values");
  if (o.width < 200 || o.height < 150) throw UsageError("plot-series: the size must be at least 200 x 150");
  bool whole = true;
  for (double v : x) {
    if (!plottable(v)) throw UsageError("plot-series: the x values must be finite and within +-1e100");
    whole = whole && v == std::floor(v);
  }

  auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  double x0 = *lo, x1 = *hi;
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  std::vector<std::vector<double>> ys;
  for (const Series& s : series_list) ys.push_back(s.y);
  const double left = 70, right = 20, top = 40, bottom = 40;
  Panel p{left, top, o.width - left - right, o.height - top - bottom, x0, x1, 0, 1};
  finite_range(ys, &p.y0, &p.y1);

  static const char* const colours[max_series] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                  "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  static const char* const dashes[max_series] = {
      "", " stroke-dasharray=\"6 3\"", " stroke-dasharray=\"2 3\"", " stroke-dasharray=\"8 3 2 3\"",
      " stroke-dasharray=\"4 4\"", " stroke-dasharray=\"10 4\"", " stroke-dasharray=\"1 2\"",
      " stroke-dasharray=\"6 2 2 2 2 2\""};

  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << o.width << "\" height=\"" << o.height
      << "\" viewBox=\"0 0 " << o.width << " " << o.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!o.title.empty())
    out << "<text x=\"" << num(o.width / 2.0) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
        << escape(o.title) << "</text>\n";
  axes(out, p, o.y_label, true, whole);
  out << "<text x=\"" << num(left + p.width / 2) << "\" y=\"" << num(o.height - 6.0) << "\" text-anchor=\"middle\">"
      << escape(o.x_label) << "</text>\n";
  for (size_t i = series_list.size(); i-- > 0;)  // the first series drawn last, on top
    series(out, p, x, series_list[i].y, colours[i], dashes[i]);
  size_t dropped = 0;
  for (const Series& s : series_list) dropped += beyond_limit(s.y);
  out << beyond_note(dropped, left + p.width - 6, top + 14);

  // The legend: one row per series on a translucent box about as wide as the longest label,
  // in the corner of the panel that the curves cross least (top left, top right, bottom left,
  // bottom right, the first of the least crossed; top right only when no note of values not
  // drawn is there): each segment between drawn points is sampled 16 times and the samples
  // within 4 pixels of a corner's box counted.
  size_t longest = 0;
  for (const Series& s : series_list) longest = std::max(longest, s.label.size());
  const double row = 16;
  const double box_w = 34 + 7.0 * static_cast<double>(std::min<size_t>(longest, 60));
  const double box_h = row * static_cast<double>(series_list.size()) + 6;
  const double corners[4][2] = {{left + 8, top + 8},
                                {left + p.width - 8 - box_w, top + 8},
                                {left + 8, top + p.height - 8 - box_h},
                                {left + p.width - 8 - box_w, top + p.height - 8 - box_h}};
  size_t crossed[4] = {0, 0, 0, 0};
  for (const Series& s : series_list)
    for (size_t k = 0; k + 1 < x.size(); ++k) {
      if (!plottable(s.y[k]) || !plottable(s.y[k + 1])) continue;
      const double ax = p.px(x[k]), ay = p.py(s.y[k]), bx = p.px(x[k + 1]), by = p.py(s.y[k + 1]);
      for (int t = 0; t <= 16; ++t) {
        const double qx = ax + (bx - ax) * t / 16.0, qy = ay + (by - ay) * t / 16.0;
        for (int c = 0; c < 4; ++c)
          crossed[c] += qx >= corners[c][0] - 4 && qx <= corners[c][0] + box_w + 4 && qy >= corners[c][1] - 4 &&
                        qy <= corners[c][1] + box_h + 4;
      }
    }
  if (dropped > 0) crossed[1] = std::numeric_limits<size_t>::max();  // the note's corner
  int best = 0;
  for (int c = 1; c < 4; ++c)
    if (crossed[c] < crossed[best]) best = c;
  const double lx = corners[best][0], ly = corners[best][1];
  out << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" width=\"" << num(box_w) << "\" height=\""
      << num(box_h) << "\" fill=\"white\" fill-opacity=\"0.8\" stroke=\"#ccc\"/>\n";
  for (size_t i = 0; i < series_list.size(); ++i) {
    const double rx = lx + 6, ry = ly + row * static_cast<double>(i + 1);
    out << "<line x1=\"" << num(rx) << "\" x2=\"" << num(rx + 18) << "\" y1=\"" << num(ry - 4) << "\" y2=\""
        << num(ry - 4) << "\" stroke=\"" << colours[i] << "\" stroke-width=\"2\"" << dashes[i] << "/>"
        << "<text x=\"" << num(rx + 22) << "\" y=\"" << num(ry) << "\">" << escape(series_list[i].label)
        << "</text>\n";
  }
  out << "</svg>\n";
  return out.str();
}

void plot_series(const std::string& path, std::span<const double> x, std::span<const Series> series_list,
                 const SeriesPlotOptions& o) {
  write_file_atomic(path, series_svg(x, series_list, o));
}

std::string sparkline(std::span<const double> values, size_t width) {
  static const char* const blocks[] = {"\u2581", "\u2582", "\u2583", "\u2584",
                                       "\u2585", "\u2586", "\u2587", "\u2588"};
  if (width > 0 && values.size() > width) values = values.subspan(values.size() - width);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  std::string out;
  for (double v : values) {
    if (!std::isfinite(v)) {
      out += ' ';
      continue;
    }
    int level = hi - lo < 1e-12 ? 3 : static_cast<int>(std::lround((v - lo) / (hi - lo) * 7.0));
    out += blocks[std::clamp(level, 0, 7)];
  }
  return out;
}

}  // namespace evo::viewer
