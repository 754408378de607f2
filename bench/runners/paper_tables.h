/// The paper's published tables (bench/paper/*.csv, copied from ../shared/paper): rows by model.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace hexflow::bench {

struct PaperRow {
  std::string model;
  std::map<std::string, double> values;  ///< by column name; absent or "n/a" cells are missing
  /// The value of a column, NaN when missing.
  double value(const std::string& column) const;
};

/// Reads a CSV with '#' comment lines, a header line, then one row per model.
std::vector<PaperRow> read_paper_table(const std::filesystem::path& path);

}  // namespace hexflow::bench
