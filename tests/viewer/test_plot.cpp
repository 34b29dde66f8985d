// The fitness-history SVG and the text sparkline (evo_plot, no GL).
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
