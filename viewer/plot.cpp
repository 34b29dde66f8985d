// viewer/plot.cpp: the fitness-history SVG writer and the text sparkline.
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

/// Text with &, < and > escaped for XML.
std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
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

/// The finite range of several series, widened when flat and padded by 5 percent.
void finite_range(const std::vector<std::vector<double>>& series, double* lo, double* hi) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const auto& s : series)
    for (double v : s)
      if (std::isfinite(v)) *lo = std::min(*lo, v), *hi = std::max(*hi, v);
  if (!std::isfinite(*lo)) *lo = 0.0, *hi = 1.0;
  if (*hi - *lo < 1e-12) *lo -= 0.5, *hi += 0.5;
  const double pad = 0.05 * (*hi - *lo);
  *lo -= pad;
  *hi += pad;
}

/// Axes, grid lines and tick labels of a panel.
void axes(std::ostringstream& out, const Panel& p, const std::string& ylabel, bool xlabels) {
  out << "<rect x=\"" << num(p.left) << "\" y=\"" << num(p.top) << "\" width=\"" << num(p.width)
      << "\" height=\"" << num(p.height) << "\" fill=\"#fbfbfb\" stroke=\"#888\"/>\n";
  const double ys = tick_step(p.y1 - p.y0, 5);
  for (double y = std::ceil(p.y0 / ys) * ys; y <= p.y1 + 1e-9; y += ys) {
    out << "<line x1=\"" << num(p.left) << "\" x2=\"" << num(p.left + p.width) << "\" y1=\"" << num(p.py(y))
        << "\" y2=\"" << num(p.py(y)) << "\" stroke=\"#e2e2e2\"/>\n";
    out << "<text x=\"" << num(p.left - 6) << "\" y=\"" << num(p.py(y) + 4)
        << "\" text-anchor=\"end\">" << num(y) << "</text>\n";
  }
  const double xs = std::max(1.0, tick_step(p.x1 - p.x0, 8));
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

/// A series as polylines (a non-finite value breaks the line) with a dot per point.
void series(std::ostringstream& out, const Panel& p, std::span<const HistoryPoint> h, const std::vector<double>& v,
            const char* colour, const char* dash) {
  std::string points;
  auto flush = [&] {
    if (!points.empty())
      out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\"" << dash << " points=\""
          << points << "\"/>\n";
    points.clear();
  };
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      flush();
      continue;
    }
    points += num(p.px(h[i].generation)) + "," + num(p.py(v[i])) + " ";
    if (v.size() <= 60)
      out << "<circle cx=\"" << num(p.px(h[i].generation)) << "\" cy=\"" << num(p.py(v[i]))
          << "\" r=\"2.5\" fill=\"" << colour << "\"/>\n";
  }
  flush();
}

}  // namespace

std::string history_svg(std::span<const HistoryPoint> history, int width, int height, const std::string& title) {
  if (history.empty()) throw UsageError("plot-history: the history is empty");
  if (width < 200 || height < 150) throw UsageError("plot-history: the size must be at least 200 x 150");
  std::vector<double> best, mean, median, size;
  for (const HistoryPoint& p : history) {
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
  axes(out, fit, "fitness", false);
  axes(out, sz, "mean size", true);
  out << "<text x=\"" << num(left + fit.width / 2) << "\" y=\"" << num(height - 6.0)
      << "\" text-anchor=\"middle\">generation</text>\n";
  series(out, fit, history, median, "#2ca02c", " stroke-dasharray=\"2 3\"");
  series(out, fit, history, mean, "#ff7f0e", " stroke-dasharray=\"6 3\"");
  series(out, fit, history, best, "#1f77b4", "");
  series(out, sz, history, size, "#7f4fbf", "");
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
