// Eigen to JSON: vectors as lists, matrices as lists of rows. Doubles are printed by
// nlohmann::json's dump() in the shortest form that reads back to the same double.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

namespace coop::cli {

/// A vector (or any matrix, flattened column-major) as a JSON list of numbers.
template <class Derived>
nlohmann::json vectorToJson(const Eigen::DenseBase<Derived>& v) {
  nlohmann::json list = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) list.push_back(v(i));
  return list;
}

/// A matrix as a JSON list of rows.
template <class Derived>
nlohmann::json matrixToJson(const Eigen::DenseBase<Derived>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

/// A list of vectors (e.g. one wrench per arm) as a JSON list of lists.
template <class Vector>
nlohmann::json vectorListToJson(const std::vector<Vector>& vectors) {
  nlohmann::json list = nlohmann::json::array();
  for (const Vector& v : vectors) list.push_back(vectorToJson(v));
  return list;
}

}  // namespace coop::cli
