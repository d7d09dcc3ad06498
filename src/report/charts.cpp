// report charts (include/report/charts.h): SVG text, one document per chart.
//
// Layout of every chart: a title line, the plot area with a frame, ticks and
// grid lines, axis labels, and the legend to the right of the plot. Data map
// to pixels through Axis (linear or log10); points outside the range are
// clipped by a clipPath.
#include "report/charts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace report {

namespace {

constexpr int kLeft = 70, kTop = 34, kBottom = 48, kLegend = 200;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

struct Axis {
  double lo = 0, hi = 1;    // data range
  double from = 0, to = 1;  // pixels
  bool log = false;
  double operator()(double v) const {
    if (log) {
      const double l = std::log10(std::max(v, 1e-300));
      return from + (l - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) * (to - from);
    }
    return from + (v - lo) / (hi - lo) * (to - from);
  }
};

// Data range with a margin; a flat range gets some room.
void fitRange(double& lo, double& hi, bool pad) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (hi <= lo) {
    const double d = std::max(std::abs(lo) * 0.1, 0.5);
    lo -= d;
    hi += d;
  } else if (pad) {
    const double d = (hi - lo) * 0.05;
    lo -= d;
    hi += d;
  }
}

std::string header(int width, int height, const std::string& title) {
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" width=\"" + std::to_string(width) +
                  "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " +
                  std::to_string(height) +
                  "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
                  "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  s += "<text x=\"" + std::to_string(kLeft) + "\" y=\"20\" font-size=\"14\" font-weight=\"bold\" fill=\"#222\">" +
       escapeXml(title) + "</text>\n";
  return s;
}

// Grid, ticks and labels of both axes; the frame of the plot area.
std::string axes(const Axis& x, const Axis& y, const std::vector<double>& xTicks, const std::vector<double>& yTicks,
                 const std::string& xLabel, const std::string& yLabel, bool xNumbers) {
  std::string s;
  const double left = x.from, right = x.to, top = y.to, bottom = y.from;
  for (double t : yTicks) {
    const double py = y(t);
    s += "<line x1=\"" + num(left) + "\" y1=\"" + num(py) + "\" x2=\"" + num(right) + "\" y2=\"" + num(py) +
         "\" stroke=\"#e4e4e4\"/>\n";
    s += "<text x=\"" + num(left - 6) + "\" y=\"" + num(py + 4) + "\" text-anchor=\"end\" fill=\"#444\">" +
         tickText(t) + "</text>\n";
  }
  if (xNumbers)
    for (double t : xTicks) {
      const double px = x(t);
      s += "<line x1=\"" + num(px) + "\" y1=\"" + num(top) + "\" x2=\"" + num(px) + "\" y2=\"" + num(bottom) +
           "\" stroke=\"#efefef\"/>\n";
      s += "<text x=\"" + num(px) + "\" y=\"" + num(bottom + 16) + "\" text-anchor=\"middle\" fill=\"#444\">" +
           tickText(t) + "</text>\n";
    }
  s += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(right - left) + "\" height=\"" +
       num(bottom - top) + "\" fill=\"none\" stroke=\"#888\"/>\n";
  if (!xLabel.empty())
    s += "<text x=\"" + num((left + right) / 2) + "\" y=\"" + num(bottom + 36) +
         "\" text-anchor=\"middle\" fill=\"#222\">" + escapeXml(xLabel) + "</text>\n";
  if (!yLabel.empty())
    s += "<text transform=\"translate(16," + num((top + bottom) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\" fill=\"#222\">" + escapeXml(yLabel) + "</text>\n";
  return s;
}

std::string legendEntry(int index, double x0, const std::string& color, const std::string& name, bool box,
                        bool dashed) {
  const double y = kTop + 10 + 18.0 * index;
  std::string s;
  if (box)
    s += "<rect x=\"" + num(x0) + "\" y=\"" + num(y - 6) + "\" width=\"18\" height=\"10\" fill=\"" + color +
         "\" fill-opacity=\"0.25\" stroke=\"" + color + "\"/>";
  else
    s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y) + "\" x2=\"" + num(x0 + 18) + "\" y2=\"" + num(y) +
         "\" stroke=\"" + color + "\" stroke-width=\"2.5\"" + (dashed ? " stroke-dasharray=\"5,3\"" : "") + "/>";
  std::string label = name.size() > 26 ? name.substr(0, 25) + "…" : name;
  s += "<text x=\"" + num(x0 + 24) + "\" y=\"" + num(y + 4) + "\" fill=\"#222\">" + escapeXml(label) + "</text>\n";
  return s;
}

}  // namespace

const std::string& paletteColor(std::size_t i) {
  static const std::vector<std::string> colors = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                  "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return colors[i % colors.size()];
}

std::string escapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> niceTicks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1) return {lo};
  const double raw = (hi - lo) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  // k * step, rounded to 12 digits so that ticks are the decimals they look like (-0.15, not -0.15000000000000002).
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", k * step);
    const double t = std::strtod(buf, nullptr);
    ticks.push_back(t == 0.0 ? 0.0 : t);
  }
  return ticks;
}

std::string tickText(double v) {
  char buf[32];
  const double a = std::abs(v);
  if (a != 0 && (a < 1e-3 || a >= 1e7)) {
    std::snprintf(buf, sizeof buf, "%.2g", v);
    return buf;
  }
  if (a >= 1000 && v == std::floor(v)) {
    // Thousands separated: 12,000.
    std::string digits = std::to_string(static_cast<long long>(a)), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
      if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
      out += digits[i];
    }
    return (v < 0 ? "-" : "") + out;
  }
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string renderSvg(const LineChart& chart, int width, int height) {
  // Data ranges over every series and band.
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  auto cover = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    for (double v : xs) xlo = std::min(xlo, v), xhi = std::max(xhi, v);
    for (double v : ys) ylo = std::min(ylo, v), yhi = std::max(yhi, v);
  };
  for (const Series& s : chart.series) cover(s.x, s.y);
  for (const Band& b : chart.bands) cover(b.x, b.lo), cover({}, b.hi);
  fitRange(xlo, xhi, false);
  fitRange(ylo, yhi, true);
  if (chart.xMin) xlo = *chart.xMin;
  if (chart.yMin) ylo = *chart.yMin;
  if (chart.yMax) yhi = *chart.yMax;
  const Axis x{xlo, xhi, double(kLeft), double(width - kLegend), false};
  const Axis y{ylo, yhi, double(height - kBottom), double(kTop), false};

  std::string s = header(width, height, chart.title);
  s += axes(x, y, niceTicks(xlo, xhi, 6), niceTicks(ylo, yhi, 5), chart.xLabel, chart.yLabel, true);
  std::uint32_t h = 2166136261u;  // FNV-1a of the title: a clip id unique per chart on one page
  for (unsigned char c : chart.title) h = (h ^ c) * 16777619u;
  const std::string clip = "clip" + std::to_string(h);
  s += "<clipPath id=\"" + clip + "\"><rect x=\"" + num(x.from) + "\" y=\"" + num(y.to) + "\" width=\"" +
       num(x.to - x.from) + "\" height=\"" + num(y.from - y.to) + "\"/></clipPath>\n<g clip-path=\"url(#" + clip +
       ")\">\n";
  for (const Band& b : chart.bands) {
    if (b.x.empty()) continue;
    std::string d;
    for (std::size_t i = 0; i < b.x.size(); ++i) d += (i ? "L" : "M") + num(x(b.x[i])) + "," + num(y(b.hi[i]));
    for (std::size_t i = b.x.size(); i-- > 0;) d += "L" + num(x(b.x[i])) + "," + num(y(b.lo[i]));
    s += "<path class=\"band\" d=\"" + d + "Z\" fill=\"" + b.color + "\" fill-opacity=\"0.12\" stroke=\"none\"/>\n";
  }
  for (const Series& sr : chart.series) {
    if (sr.x.empty()) continue;
    if (sr.style == Series::Style::Points) {
      s += "<g class=\"points\" fill=\"" + sr.color + "\" fill-opacity=\"" + num(sr.opacity) + "\">";
      for (std::size_t i = 0; i < sr.x.size(); ++i)
        s += "<circle cx=\"" + num(x(sr.x[i])) + "\" cy=\"" + num(y(sr.y[i])) + "\" r=\"" + num(sr.width) + "\"/>";
      s += "</g>\n";
      continue;
    }
    std::string d;
    for (std::size_t i = 0; i < sr.x.size(); ++i) {
      if (i == 0) {
        d += "M" + num(x(sr.x[i])) + "," + num(y(sr.y[i]));
      } else if (sr.style == Series::Style::Step) {
        d += "H" + num(x(sr.x[i])) + "V" + num(y(sr.y[i]));
      } else {
        d += "L" + num(x(sr.x[i])) + "," + num(y(sr.y[i]));
      }
    }
    s += "<path class=\"series\" d=\"" + d + "\" fill=\"none\" stroke=\"" + sr.color + "\" stroke-width=\"" +
         num(sr.width) + "\" stroke-opacity=\"" + num(sr.opacity) + "\" stroke-linejoin=\"round\"" +
         (sr.dashed ? " stroke-dasharray=\"6,4\"" : "") + "><title>" + escapeXml(sr.name) + "</title></path>\n";
  }
  s += "</g>\n";
  int entry = 0;
  const double lx = width - kLegend + 14;
  for (const Series& sr : chart.series)
    if (!sr.name.empty() && entry < 14) s += legendEntry(entry++, lx, sr.color, sr.name, false, sr.dashed);
  for (const Band& b : chart.bands)
    if (!b.name.empty() && entry < 14) s += legendEntry(entry++, lx, b.color, b.name, true, false);
  return s + "</svg>\n";
}

namespace {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

std::string renderSvg(const BoxChart& chart, int width, int height) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool anyReference = false;
  for (const BoxGroup& g : chart.groups) {
    for (double v : g.values) lo = std::min(lo, v), hi = std::max(hi, v);
    for (const auto& r : {g.refMin, g.refMax, g.refMean, g.refMedian})
      if (r) lo = std::min(lo, *r), hi = std::max(hi, *r), anyReference = true;
  }
  const bool log = chart.logScale && std::isfinite(lo) && lo > 0;
  Axis y{0, 1, double(height - kBottom - 14), double(kTop), log};
  std::vector<double> ticks;
  if (log) {
    y.lo = std::pow(10.0, std::floor(std::log10(lo)));
    y.hi = std::pow(10.0, std::ceil(std::log10(hi)));
    if (y.hi <= y.lo) y.hi = y.lo * 10;
    for (double t = y.lo; t <= y.hi * 1.0001; t *= 10) ticks.push_back(t);
  } else {
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    lo = std::min(lo, 0.0);
    fitRange(lo, hi, true);
    y.lo = lo, y.hi = hi;
    ticks = niceTicks(lo, hi, 5);
  }
  const Axis x{0, 1, double(kLeft), double(width - kLegend), false};
  std::string s = header(width, height, chart.title);
  s += axes(x, y, {}, ticks, "", chart.yLabel, false);
  const std::size_t n = std::max<std::size_t>(chart.groups.size(), 1);
  const double slot = (x.to - x.from) / static_cast<double>(n);
  const double boxWidth = std::min(46.0, slot * (anyReference ? 0.32 : 0.5));
  for (std::size_t gi = 0; gi < chart.groups.size(); ++gi) {
    const BoxGroup& g = chart.groups[gi];
    const double centre = x.from + slot * (static_cast<double>(gi) + 0.5);
    const double ours = anyReference ? centre - boxWidth * 0.6 : centre;
    const std::string color = paletteColor(0);
    s += "<g class=\"box\"><title>" + escapeXml(g.label) + "</title>\n";
    if (!g.values.empty()) {
      std::vector<double> v = g.values;
      std::sort(v.begin(), v.end());
      const double q1 = quantile(v, 0.25), med = quantile(v, 0.5), q3 = quantile(v, 0.75);
      double mean = 0;
      for (double d : v) mean += d;
      mean /= static_cast<double>(v.size());
      const double l = ours - boxWidth / 2, r = ours + boxWidth / 2;
      s += "<line x1=\"" + num(ours) + "\" y1=\"" + num(y(v.front())) + "\" x2=\"" + num(ours) + "\" y2=\"" +
           num(y(v.back())) + "\" stroke=\"" + color + "\"/>";
      for (double w : {v.front(), v.back()})
        s += "<line x1=\"" + num(ours - boxWidth / 4) + "\" y1=\"" + num(y(w)) + "\" x2=\"" + num(ours + boxWidth / 4) +
             "\" y2=\"" + num(y(w)) + "\" stroke=\"" + color + "\"/>";
      s += "<rect x=\"" + num(l) + "\" y=\"" + num(y(q3)) + "\" width=\"" + num(r - l) + "\" height=\"" +
           num(std::max(1.0, y(q1) - y(q3))) + "\" fill=\"" + color + "\" fill-opacity=\"0.25\" stroke=\"" + color +
           "\"/>";
      s += "<line x1=\"" + num(l) + "\" y1=\"" + num(y(med)) + "\" x2=\"" + num(r) + "\" y2=\"" + num(y(med)) +
           "\" stroke=\"" + color + "\" stroke-width=\"2.5\"/>";
      const double my = y(mean);
      s += "<path d=\"M" + num(ours) + "," + num(my - 5) + "L" + num(ours + 5) + "," + num(my) + "L" + num(ours) + "," +
           num(my + 5) + "L" + num(ours - 5) + "," + num(my) + "Z\" fill=\"#fff\" stroke=\"" + color + "\"/>";
      // Every run as a dot, spread sideways by its rank so equal values stay visible.
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double dx = (static_cast<double>(k % 7) - 3) * boxWidth / 16;
        s += "<circle cx=\"" + num(ours + dx) + "\" cy=\"" + num(y(v[k])) +
             "\" r=\"1.8\" fill=\"#333\" fill-opacity=\"0.55\"/>";
      }
      s += "\n";
    }
    if (g.refMin || g.refMax || g.refMean || g.refMedian) {
      const std::string rc = paletteColor(1);
      const double tx = centre + boxWidth * 0.6;
      if (g.refMin && g.refMax)
        s += "<line x1=\"" + num(tx) + "\" y1=\"" + num(y(*g.refMin)) + "\" x2=\"" + num(tx) + "\" y2=\"" +
             num(y(*g.refMax)) + "\" stroke=\"" + rc + "\" stroke-width=\"2\" stroke-dasharray=\"4,2\"/>";
      for (const auto& w : {g.refMin, g.refMax})
        if (w)
          s += "<line x1=\"" + num(tx - boxWidth / 4) + "\" y1=\"" + num(y(*w)) + "\" x2=\"" + num(tx + boxWidth / 4) +
               "\" y2=\"" + num(y(*w)) + "\" stroke=\"" + rc + "\" stroke-width=\"2\"/>";
      if (g.refMedian)
        s += "<line x1=\"" + num(tx - boxWidth / 2) + "\" y1=\"" + num(y(*g.refMedian)) + "\" x2=\"" +
             num(tx + boxWidth / 2) + "\" y2=\"" + num(y(*g.refMedian)) + "\" stroke=\"" + rc +
             "\" stroke-width=\"2.5\"/>";
      if (g.refMean) {
        const double my = y(*g.refMean);
        s += "<path d=\"M" + num(tx) + "," + num(my - 5) + "L" + num(tx + 5) + "," + num(my) + "L" + num(tx) + "," +
             num(my + 5) + "L" + num(tx - 5) + "," + num(my) + "Z\" fill=\"" + rc + "\"/>";
      }
      s += "\n";
    }
    s += "</g>\n";
    std::string label = g.label.size() > 26 ? g.label.substr(0, 25) + "…" : g.label;
    s += "<text x=\"" + num(centre) + "\" y=\"" + num(y.from + 16) + "\" text-anchor=\"middle\" fill=\"#222\"" +
         (n > 6 ? " font-size=\"9\"" : "") + ">" + escapeXml(label) + "</text>\n";
    if (!g.note.empty())
      s += "<text x=\"" + num(centre) + "\" y=\"" + num(y.from + 30) + "\" text-anchor=\"middle\" fill=\"#666\"" +
           (n > 6 ? " font-size=\"9\"" : " font-size=\"11\"") + ">" + escapeXml(g.note) + "</text>\n";
  }
  const double lx = width - kLegend + 14;
  s += legendEntry(0, lx, paletteColor(0), "ours (box, runs)", true, false);
  if (anyReference) s += legendEntry(1, lx, paletteColor(1), "thesis (min-max)", false, true);
  s += "<text x=\"" + num(lx) + "\" y=\"" + num(kTop + 52) +
       "\" fill=\"#555\" font-size=\"11\">◇ mean, bar median</text>\n";
  return s + "</svg>\n";
}

}  // namespace report
