#pragma once
// A DaISy benchmark file of ../shared/data/daisy (ASCII, one sample per row, inputs then outputs) as a matrix,
// for the identification tests; empty when the file is missing (the tests then skip, saying so).
#include <Eigen/Dense>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ambstudio::testing {

inline Eigen::MatrixXd read_daisy(const std::string& name) {
  std::ifstream in(std::string(AMBSTUDIO_SHARED_DATA) + "/daisy/" + name);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::vector<double> row;
    double v = 0;
    while (ss >> v) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  Eigen::MatrixXd M(static_cast<Eigen::Index>(rows.size()), rows.empty() ? 0 : static_cast<Eigen::Index>(rows[0].size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return M;
}

}  // namespace ambstudio::testing
