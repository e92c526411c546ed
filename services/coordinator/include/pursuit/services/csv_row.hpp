#pragma once
// One row of the run directory's numeric CSV files (metrics.csv, episodes.csv): parsed, and
// joined with commas.

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace pursuit::services {

inline std::vector<double> ParseCsvRow(const std::string& line) {
  std::vector<double> row;
  std::stringstream cells(line);
  std::string cell;
  while (std::getline(cells, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
  return row;
}

template <typename T>
std::string JoinCsvRow(const std::vector<T>& cells, int precision = 10) {
  std::ostringstream os;
  os.precision(precision);
  for (size_t i = 0; i < cells.size(); ++i) os << (i ? "," : "") << cells[i];
  return os.str();
}

}  // namespace pursuit::services
