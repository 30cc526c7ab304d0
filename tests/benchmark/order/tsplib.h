// A tiny TSPLIB reader for the tour benchmarks: the header keywords
// (NAME, TYPE, DIMENSION, EDGE_WEIGHT_TYPE), then NODE_COORD_SECTION with
// "id x y" lines, EUC_2D only. Costs are unrounded Euclidean lengths, as
// ../shared/tsp/reference.csv measures them.
#ifndef RELAYPLAN_TESTS_BENCHMARK_ORDER_TSPLIB_H_
#define RELAYPLAN_TESTS_BENCHMARK_ORDER_TSPLIB_H_

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "core/common/geometry.h"

namespace relayplan::testing {

struct TsplibInstance {
  std::string name;
  std::vector<Point2> points;
};

inline std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

inline absl::StatusOr<TsplibInstance> ReadTsplib(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open ", path));
  TsplibInstance instance;
  int dimension = -1;
  std::string line;
  bool coords = false;
  while (std::getline(in, line)) {
    line = Trim(line);
    if (line.empty()) continue;
    if (!coords) {
      if (line == "NODE_COORD_SECTION") {
        coords = true;
        continue;
      }
      const size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = Trim(line.substr(0, colon));
      const std::string value = Trim(line.substr(colon + 1));
      if (key == "NAME") instance.name = value;
      if (key == "DIMENSION") dimension = std::stoi(value);
      if (key == "EDGE_WEIGHT_TYPE" && value != "EUC_2D") {
        return absl::InvalidArgumentError(absl::StrCat(path, ": EDGE_WEIGHT_TYPE ", value, " is not EUC_2D"));
      }
      continue;
    }
    if (line == "EOF") break;
    std::istringstream fields(line);
    int id = 0;
    Point2 p;
    if (!(fields >> id >> p.x >> p.y)) return absl::InvalidArgumentError(absl::StrCat(path, ": bad line '", line, "'"));
    instance.points.push_back(p);
  }
  if (dimension >= 0 && dimension != static_cast<int>(instance.points.size())) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": DIMENSION ", dimension, " but ",
                                                   instance.points.size(), " coordinates"));
  }
  if (instance.points.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no NODE_COORD_SECTION"));
  return instance;
}

inline Eigen::MatrixXd EuclideanCosts(const std::vector<Point2>& points) {
  const int n = static_cast<int>(points.size());
  Eigen::MatrixXd costs(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) costs(i, j) = Distance(points[i], points[j]);
  return costs;
}

// instance file name -> reference length, from "instance,n,length,..." rows.
inline std::map<std::string, double> ReadReferenceLengths(const std::string& path) {
  std::map<std::string, double> lengths;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string name, n, length;
    if (std::getline(row, name, ',') && std::getline(row, n, ',') && std::getline(row, length, ',')) {
      lengths[name] = std::stod(length);
    }
  }
  return lengths;
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_BENCHMARK_ORDER_TSPLIB_H_
