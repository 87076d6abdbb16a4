// A CSV of numbers with one header line, for tests that compare with bundled reference
// histories (lines starting with '#' skipped; no quoting: the bundled files have none).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cablefit::testing {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  // The values of the column named `name` (a test failure and empty if absent).
  std::vector<double> Column(const std::string& name) const {
    std::vector<double> values;
    for (size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) {
        for (const std::vector<double>& row : rows) values.push_back(row.at(c));
        return values;
      }
    ADD_FAILURE() << "no column " << name;
    return values;
  }
};

inline Table ReadTable(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  Table t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream cells(line);
    std::string cell;
    if (t.header.empty()) {
      while (std::getline(cells, cell, ',')) t.header.push_back(cell);
      continue;
    }
    std::vector<double> row;
    while (std::getline(cells, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    t.rows.push_back(row);
  }
  return t;
}

}  // namespace cablefit::testing
