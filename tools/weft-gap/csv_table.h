#pragma once
// A numeric CSV of weft's outputs (glstat.csv, matsum.csv, nodout.csv: one header line, then
// rows of numbers), shared by the extractors. Rows whose field count differs from the header's
// are skipped (a run killed mid-line leaves a short last row).
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace weft::gap {

struct CsvTable {
  std::string path;
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  // Index of a column, -1 when there is none.
  int col(const std::string& n) const {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == n) return static_cast<int>(i);
    return -1;
  }
  // Index of a column that must be there; the error names the file and the column.
  int need(const std::string& n) const {
    const int i = col(n);
    if (i < 0) throw std::runtime_error(path + " has no column '" + n + "'");
    return i;
  }
};

// Throws "cannot open PATH" / "PATH is empty".
inline CsvTable read_csv_table(const std::string& path) {
  CsvTable t;
  t.path = path;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + " is empty");
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) t.cols.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) r.push_back(std::strtod(c.c_str(), nullptr));
    if (r.size() == t.cols.size()) t.rows.push_back(std::move(r));
  }
  return t;
}

}  // namespace weft::gap
