#include "evaluation/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace metamorph {
namespace {

constexpr double kWidth = 640, kHeight = 400;
constexpr double kLeft = 78, kRight = 20, kTop = 36, kBottom = 52;
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", std::abs(value) < 1e-12 ? 0.0 : value);
  return text;
}

/// About five round tick values (1, 2 or 5 times a power of ten apart) covering [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double raw = (hi - lo) / 5.0, power = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / power < 1.5 ? power : raw / power < 3.5 ? 2 * power : 5 * power;
  std::vector<double> out;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push_back(v);
  return out;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  /// A range with room: never empty, a little margin around the data.
  void pad(bool from_zero) {
    if (!(lo <= hi)) lo = 0.0, hi = 1.0;
    if (from_zero) lo = std::min(lo, 0.0);
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
      const double d = std::max(std::abs(hi) * 0.05, 1e-6);
      lo -= from_zero && lo == 0.0 ? 0.0 : d, hi += d;
    } else {
      const double margin = 0.05 * (hi - lo);
      hi += margin;
      if (!(from_zero && lo == 0.0)) lo -= margin;
    }
  }
};

void axes(std::ostringstream& svg, const Plot& plot, const Range& x, const Range& y) {
  const double w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  auto px = [&](double v) { return kLeft + (v - x.lo) / (x.hi - x.lo) * w; };
  auto py = [&](double v) { return kTop + h - (v - y.lo) / (y.hi - y.lo) * h; };
  svg << "<rect x='" << kLeft << "' y='" << kTop << "' width='" << w << "' height='" << h
      << "' fill='none' stroke='#444'/>\n";
  for (double v : ticks(x.lo, x.hi))
    svg << "<line x1='" << px(v) << "' y1='" << kTop + h << "' x2='" << px(v) << "' y2='"
        << kTop + h + 5 << "' stroke='#444'/><text x='" << px(v) << "' y='" << kTop + h + 18
        << "' text-anchor='middle'>" << number(v) << "</text>\n";
  for (double v : ticks(y.lo, y.hi))
    svg << "<line x1='" << kLeft << "' y1='" << py(v) << "' x2='" << kLeft + w << "' y2='" << py(v)
        << "' stroke='#ddd'/><text x='" << kLeft - 6 << "' y='" << py(v) + 4
        << "' text-anchor='end'>" << number(v) << "</text>\n";
  svg << "<text x='" << kLeft + w / 2 << "' y='" << kHeight - 12 << "' text-anchor='middle'>"
      << escape(plot.x_label) << "</text>\n"
      << "<text transform='translate(16," << kTop + h / 2 << ") rotate(-90)' text-anchor='middle'>"
      << escape(plot.y_label) << "</text>\n"
      << "<text x='" << kWidth / 2 << "' y='22' text-anchor='middle' font-weight='bold'>"
      << escape(plot.title) << "</text>\n";
}

}  // namespace

std::string render_svg_plot(const Plot& plot) {
  Range x, y;
  for (const PlotSeries& s : plot.series)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.y[i])) x.add(s.x[i]), y.add(s.y[i]);
  x.pad(false);
  if (x.lo < 0.0 && x.hi <= 1.05 && plot.x_label == "t") x.lo = 0.0, x.hi = 1.0;
  y.pad(plot.y_from_zero);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << kHeight
      << "' viewBox='0 0 " << kWidth << ' ' << kHeight
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n";
  axes(svg, plot, x, y);
  const double w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    const char* colour = kColours[k % std::size(kColours)];
    std::string points;
    auto flush = [&] {
      if (!points.empty())
        svg << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.8' points='"
            << points << "'/>\n";
      points.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      points += number(kLeft + (s.x[i] - x.lo) / (x.hi - x.lo) * w) + "," +
                number(kTop + h - (s.y[i] - y.lo) / (y.hi - y.lo) * h) + " ";
    }
    flush();
    const double ly = kTop + 14 + 16 * static_cast<double>(k);
    svg << "<line x1='" << kLeft + 10 << "' y1='" << ly - 4 << "' x2='" << kLeft + 34 << "' y2='"
        << ly - 4 << "' stroke='" << colour << "' stroke-width='2'/><text x='" << kLeft + 40
        << "' y='" << ly << "'>" << escape(s.name) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace metamorph
