// The fitness-history and series SVGs and the text sparkline (evo_plot, no GL).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "viewer/plot.hpp"
#include "viewer_test_support.hpp"

using namespace evo::viewer;

namespace {

/// Occurrences of `needle` in `text`.
size_t count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// A rising history of `n` generations.
std::vector<HistoryPoint> history(int n) {
  std::vector<HistoryPoint> h;
  for (int g = 0; g < n; ++g) h.push_back({g, 1.0 + g, 0.5 + g / 2.0, 0.4 + g / 2.0, 20.0 + 3 * g});
  return h;
}

}  // namespace

TEST_CASE("the history SVG draws best, mean, median and mean size as four lines", "[plot]") {
  const auto h = history(12);
  const std::string svg = history_svg(h, 800, 500, "walk <run>");
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(count(svg, "<svg ") == 1);
  CHECK(count(svg, "</svg>") == 1);
  CHECK(count(svg, "<polyline") == 4);
  CHECK(count(svg, "<circle") == 48);
  CHECK(svg.find("walk &lt;run&gt;") != std::string::npos);
  CHECK(svg.find(">median<") != std::string::npos);
  CHECK(svg.find(">mean size<") != std::string::npos);
}

TEST_CASE("a non-finite best fitness leaves a gap in its line", "[plot]") {
  auto h = history(6);
  h[3].best = -std::numeric_limits<double>::infinity();
  const std::string svg = history_svg(h);
  CHECK(count(svg, "<polyline") == 5);  // best in two pieces
  CHECK(svg.find("inf") == std::string::npos);
  CHECK(svg.find("nan") == std::string::npos);
}

TEST_CASE("plot_history writes the SVG file and rejects an empty history", "[plot]") {
  const std::string dir = viewer_test::scratch_dir("plot");
  const auto h = history(3);
  plot_history(h, dir + "/fitness.svg");
  std::ifstream f(dir + "/fitness.svg");
  std::stringstream text;
  text << f.rdbuf();
  CHECK(text.str() == history_svg(h));
  CHECK_THROWS_AS(history_svg({}), evo::UsageError);
  CHECK_THROWS_AS(history_svg(h, 100, 100), evo::UsageError);
}

TEST_CASE("sparklines scale values to eight block characters", "[plot]") {
  const std::vector<double> rising = {0, 1, 2, 3, 4, 5, 6, 7};
  CHECK(sparkline(rising) == "\u2581\u2582\u2583\u2584\u2585\u2586\u2587\u2588");
  CHECK(sparkline(rising, 3) == "\u2581\u2585\u2588");  // scaled over the values shown
  const std::vector<double> flat = {2, 2};
  CHECK(sparkline(flat) == "\u2584\u2584");
  const std::vector<double> gap = {0, std::nan(""), 10};
  CHECK(sparkline(gap) == "\u2581 \u2588");
  CHECK(sparkline(std::vector<double>{}).empty());
}

namespace {

/// The x values 0..n-1.
std::vector<double> xs(int n) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(i);
  return x;
}

/// A usage error's message, or "" when `f` does not throw one.
template <class F>
std::string usage_message(F f) {
  try {
    f();
  } catch (const evo::UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the series SVG draws one line per series and names every label in the legend", "[plot]") {
  const auto x = xs(10);
  std::vector<Series> s;
  for (int k = 0; k < 8; ++k) {
    Series one{"run <" + std::to_string(k) + ">", {}};
    for (double v : x) one.y.push_back(k + v * v);
    s.push_back(one);
  }
  SeriesPlotOptions o;
  o.title = "eight runs";
  o.y_label = "best fitness";
  const std::string svg = series_svg(x, s, o);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(count(svg, "</svg>") == 1);
  CHECK(count(svg, "<polyline") == 8);
  CHECK(count(svg, "<circle") == 80);
  for (int k = 0; k < 8; ++k) CHECK(svg.find(">run &lt;" + std::to_string(k) + "&gt;<") != std::string::npos);
  CHECK(svg.find(">eight runs<") != std::string::npos);
  CHECK(svg.find(">best fitness<") != std::string::npos);
  CHECK(svg.find(">generation<") != std::string::npos);
  CHECK(count(svg, "stroke-dasharray") == 14);  // seven dashed series, each line and legend
}

TEST_CASE("the series legend goes to the corner the curves cross least", "[plot]") {
  // The x attribute of the legend's box, the last <rect x=" in the SVG.
  auto legend_x = [](const std::string& svg) {
    const size_t at = svg.rfind("<rect x=\"");
    REQUIRE(at != std::string::npos);
    return std::stod(svg.substr(at + 9));
  };
  const auto x = xs(20);
  std::vector<Series> rising = {{"rising", {}}}, falling = {{"falling", {}}};
  for (double v : x) rising[0].y.push_back(v), falling[0].y.push_back(-v);
  SeriesPlotOptions o;  // 800 wide: the panel spans x 70 to 780
  // A rising line leaves the top left free: the legend stays there, at the panel's left + 8.
  CHECK(legend_x(series_svg(x, rising, o)) == Approx(78));
  // A falling one starts in the top left: the legend moves right, clear of it.
  CHECK(legend_x(series_svg(x, falling, o)) > 400);
}

TEST_CASE("a NaN splits a series line in two", "[plot]") {
  const auto x = xs(6);
  std::vector<Series> s = {{"a", {1, 2, std::nan(""), 4, 5, 6}}, {"b", {6, 5, 4, 3, 2, 1}}};
  const std::string svg = series_svg(x, s);
  CHECK(count(svg, "<polyline") == 3);
  CHECK(count(svg, "<circle") == 11);
  CHECK(svg.find("nan") == std::string::npos);
  s[1].y.assign(6, std::numeric_limits<double>::infinity());  // nothing finite: no line at all
  CHECK(count(series_svg(x, s), "<polyline") == 2);
}

TEST_CASE("plot_series writes the SVG file atomically", "[plot]") {
  const std::string dir = viewer_test::scratch_dir("plot-series");
  const std::vector<double> x = {0.0, 0.25, 0.5};
  const std::vector<Series> s = {{"only", {3, 1, 2}}};
  plot_series(dir + "/series.svg", x, s);
  std::ifstream f(dir + "/series.svg");
  std::stringstream text;
  text << f.rdbuf();
  CHECK(text.str() == series_svg(x, s));
}

TEST_CASE("series_svg rejects bad input with plot-series usage errors", "[plot]") {
  const auto x = xs(4);
  const std::vector<Series> one = {{"a", {1, 2, 3, 4}}};
  CHECK(usage_message([&] { series_svg(x, {}); }).rfind("plot-series: ", 0) == 0);
  const std::vector<Series> short_one = {{"a", {1, 2, 3, 4}}, {"b", {1, 2, 3}}};
  CHECK(usage_message([&] { series_svg(x, short_one); }).rfind("plot-series: ", 0) == 0);
  const std::vector<Series> nine(9, one[0]);
  CHECK(usage_message([&] { series_svg(x, nine); }).rfind("plot-series: ", 0) == 0);
  CHECK(usage_message([&] { series_svg(x, std::vector<Series>(8, one[0])); }).empty());
  SeriesPlotOptions narrow;
  narrow.width = 199;
  CHECK(usage_message([&] { series_svg(x, one, narrow); }).rfind("plot-series: ", 0) == 0);
  SeriesPlotOptions low;
  low.height = 149;
  CHECK(usage_message([&] { series_svg(x, one, low); }).rfind("plot-series: ", 0) == 0);
  std::vector<double> bad_x = x;
  bad_x[2] = std::nan("");
  CHECK(usage_message([&] { series_svg(bad_x, one); }).rfind("plot-series: ", 0) == 0);
  const std::vector<Series> empty_one = {{"a", {}}};
  CHECK(usage_message([&] { series_svg({}, empty_one); }).rfind("plot-series: ", 0) == 0);
}
