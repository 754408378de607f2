#include "paper_tables.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "hexflow/engine/errors.h"

namespace hexflow::bench {

double PaperRow::value(const std::string& column) const {
  const auto it = values.find(column);
  return it == values.end() ? std::nan("") : it->second;
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}
}  // namespace

std::vector<PaperRow> read_paper_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), {}, "cannot open the paper's table");
  std::string line;
  std::vector<std::string> header;
  std::vector<PaperRow> rows;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (cells.size() > header.size()) throw InputError(path.string(), FileLocation::line(number), "more cells than columns");
    PaperRow row;
    row.model = cells.at(0);
    for (std::size_t k = 1; k < cells.size(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cells[k].c_str(), &end);
      if (!cells[k].empty() && end == cells[k].c_str() + cells[k].size()) row.values[header[k]] = v;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace hexflow::bench
