#include "svg_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hexflow::bench {

namespace {
constexpr int kW = 720, kH = 440, kLeft = 70, kRight = 170, kTop = 40, kBottom = 60;
const char* const kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                               "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8"};

std::string header(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n",
      kW, kH);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"15\">{}</text>\n", kLeft, title);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (kLeft + kW - kRight) / 2, kH - 15, xlabel);
  s += fmt::format("<text transform=\"translate(18,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                   (kTop + kH - kBottom) / 2, ylabel);
  return s;
}

std::string legend(const std::vector<Series>& series) {
  std::string s;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const int y = kTop + 18 * static_cast<int>(k);
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{}\"/>\n", kW - kRight + 15, y,
                     kColors[k % 12]);
    s += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", kW - kRight + 32, y + 10, series[k].name);
  }
  return s;
}
}  // namespace

std::string line_chart(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                       const std::vector<Series>& series, bool diagonal) {
  double xmax = 1, ymax = 1;
  for (const auto& s : series) {
    for (double x : s.x) xmax = std::max(xmax, x);
    for (double y : s.y) ymax = std::max(ymax, y);
  }
  if (diagonal) ymax = std::max(ymax, xmax);
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto X = [&](double x) { return kLeft + pw * x / xmax; };
  auto Y = [&](double y) { return kTop + ph * (1 - y / ymax); };
  std::string s = header(title, xlabel, ylabel);
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", kLeft, kTop,
                   pw, ph);
  for (int t = 0; t <= 4; ++t) {
    const double yv = ymax * t / 4, xv = xmax * t / 4;
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.3g}</text>\n", kLeft - 6, Y(yv) + 4, yv);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{:.3g}</text>\n", X(xv), kTop + ph + 16, xv);
  }
  if (diagonal)
    s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#bbbbbb\" stroke-dasharray=\"4\"/>\n", X(0),
                     Y(0), X(xmax), Y(xmax));
  for (std::size_t k = 0; k < series.size(); ++k) {
    std::string pts;
    for (std::size_t i = 0; i < series[k].x.size(); ++i) pts += fmt::format("{:.1f},{:.1f} ", X(series[k].x[i]), Y(series[k].y[i]));
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", pts, kColors[k % 12]);
  }
  return s + legend(series) + "</svg>\n";
}

std::string bar_chart_log(const std::string& title, const std::string& ylabel, const std::vector<std::string>& categories,
                          const std::vector<Series>& series) {
  double lo = 1e300, hi = 0;
  for (const auto& s : series)
    for (double y : s.y)
      if (y > 0) lo = std::min(lo, y), hi = std::max(hi, y);
  if (hi <= 0) lo = 0.1, hi = 1;
  const double l0 = std::floor(std::log10(lo)), l1 = std::ceil(std::log10(hi)) + (lo == hi ? 1 : 0);
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto Y = [&](double y) { return kTop + ph * (1 - (std::log10(std::max(y, lo)) - l0) / (l1 - l0)); };
  std::string s = header(title, "", ylabel);
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", kLeft, kTop,
                   pw, ph);
  for (double e = l0; e <= l1; e += 1)
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{:.0f}</text>\n", kLeft - 6, Y(std::pow(10, e)) + 4, e);
  const double group = pw / static_cast<double>(std::max<std::size_t>(1, categories.size()));
  const double bar = group * 0.8 / static_cast<double>(std::max<std::size_t>(1, series.size()));
  for (std::size_t c = 0; c < categories.size(); ++c) {
    const double x0 = kLeft + group * static_cast<double>(c) + group * 0.1;
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", x0 + group * 0.4, kTop + ph + 16,
                     categories[c]);
    for (std::size_t k = 0; k < series.size(); ++k) {
      if (c >= series[k].y.size() || !(series[k].y[c] > 0)) continue;
      const double y = Y(series[k].y[c]);
      s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n",
                       x0 + bar * static_cast<double>(k), y, bar, kTop + ph - y, kColors[k % 12]);
    }
  }
  return s + legend(series) + "</svg>\n";
}

}  // namespace hexflow::bench
