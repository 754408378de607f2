/// Minimal SVG line and bar charts for the runners' plots (no plotting library on the machine).
#pragma once
#include <string>
#include <vector>

namespace hexflow::bench {

struct Series {
  std::string name;
  std::vector<double> x, y;
};

/// Lines through (x, y) per series, linear axes from 0, a legend; `diagonal` draws y = x.
std::string line_chart(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                       const std::vector<Series>& series, bool diagonal);

/// Grouped bars: one group per category, one bar per series (y[k] for category k), log scale.
std::string bar_chart_log(const std::string& title, const std::string& ylabel, const std::vector<std::string>& categories,
                          const std::vector<Series>& series);

}  // namespace hexflow::bench
