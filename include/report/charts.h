// report — charts as standalone SVG documents (one <svg> each, with width,
// height and viewBox), drawn here rather than in the browser so that the page,
// `annevo report --figures` and a paper show the same bytes.
//
//   LineChart  lines, steps or points over x, with shaded bands (min..max
//              over seeds) under them; linear axes with "nice" ticks
//   BoxChart   one group per benchmark row: our box (quartiles, whiskers at
//              min and max, the mean as a diamond, each run as a dot) and,
//              where given, the thesis's figures beside it (min..max, median,
//              mean); optional log10 value axis
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace report {

// Colours of successive series (Tableau 10).
const std::string& paletteColor(std::size_t i);

struct Series {
  enum class Style { Line, Step, Points };
  std::string name;  // in the legend; "" = not listed
  std::string color;
  Style style = Style::Line;
  double width = 1.6;  // px
  double opacity = 1.0;
  bool dashed = false;
  std::vector<double> x, y;
};

struct Band {
  std::string name, color;
  std::vector<double> x, lo, hi;  // same length
};

struct LineChart {
  std::string title, xLabel, yLabel;
  std::vector<Band> bands;
  std::vector<Series> series;
  std::optional<double> xMin, yMin, yMax;  // fixed ends (time from 0, fractions 0..1)
};

struct BoxGroup {
  std::string label;
  std::vector<double> values;                                // ours (e.g. evaluations of the solved runs)
  std::optional<double> refMin, refMax, refMean, refMedian;  // the thesis's
  std::string note;                                          // under the label, e.g. "28/30 solved"
};

struct BoxChart {
  std::string title, yLabel;
  bool logScale = false;
  std::vector<BoxGroup> groups;
};

std::string renderSvg(const LineChart& chart, int width = 760, int height = 360);
std::string renderSvg(const BoxChart& chart, int width = 760, int height = 380);

// Text escaped for XML/HTML content and attributes.
std::string escapeXml(const std::string& text);

// Rounded, readable axis values: ticks between lo and hi, about `count` of them.
std::vector<double> niceTicks(double lo, double hi, int count);
// Tick label: 12,000 / 0.25 / 1.5e-05.
std::string tickText(double v);

}  // namespace report
