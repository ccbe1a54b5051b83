// numpy <-> Eigen for the Python module, with the checks of bad input that a Python user gets
// as exceptions naming the argument: a non-numeric dtype is a TypeError; a wrong shape, a NaN
// or infinity, a quaternion that is not of unit norm is a ValueError. Every conversion copies.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "coop/model/spatial.hpp"

namespace coop::python {

namespace py = pybind11;

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// `value` as a C-contiguous float64 array (a copy when it is not one already). TypeError
/// naming `name` for anything that is not an array of real numbers (strings, objects, complex,
/// booleans); ValueError when `finite` and an entry is NaN or infinite.
py::array_t<double, py::array::c_style> toDoubleArray(py::handle value, const std::string& name,
                                                      bool finite = true);

/// "(3, 6)": a shape as numpy prints it.
std::string shapeText(const std::vector<py::ssize_t>& shape);

/// ValueError naming `name` unless `array` has exactly `shape` (-1: any extent).
void requireShape(const py::array& array, const std::vector<py::ssize_t>& shape,
                  const std::string& name);

/// A vector of `size` finite numbers (shape (size,)).
Eigen::VectorXd toVector(py::handle value, const std::string& name, Eigen::Index size);

/// A (rows, cols) array of finite numbers (rows or cols -1: any).
RowMatrix toMatrix(py::handle value, const std::string& name, Eigen::Index rows, Eigen::Index cols);

template <int Size>
Eigen::Matrix<double, Size, 1> toFixedVector(py::handle value, const std::string& name) {
  return toVector(value, name, Size);
}

/// A list of N vectors given as an (N, 6) array (N = count, or any when count < 0).
std::vector<Vec6> toVec6List(py::handle value, const std::string& name, int count);
/// A list of N points given as an (N, 3) array.
std::vector<Vec3> toVec3List(py::handle value, const std::string& name, int count = -1);

/// A 3 x 3 matrix from a number s (s I), 3 numbers (diagonal) or 3 x 3, as scenario files
/// give them.
Mat3 toMatrix3(py::handle value, const std::string& name);

/// A unit quaternion from [w, x, y, z]: normalized when its norm is within 1e-6 of 1 (the
/// scenario files' rule), refused beyond.
Quat toQuaternion(const Vec4& wxyz, const std::string& name);
/// A pose [p (3), q (4, w first)] (7).
Pose toPose(py::handle value, const std::string& name);
/// The same from 7 numbers already read.
Pose poseFromArray(const Eigen::Matrix<double, 7, 1>& x, const std::string& name);

/// A float64 copy of an Eigen vector (1-D) or matrix (2-D).
template <class Derived>
py::array_t<double> toNumpy(const Eigen::MatrixBase<Derived>& m) {
  if (Derived::ColsAtCompileTime == 1) {
    py::array_t<double> out(static_cast<py::ssize_t>(m.size()));
    auto o = out.mutable_unchecked<1>();
    for (Eigen::Index i = 0; i < m.size(); ++i) o(i) = m(i);
    return out;
  }
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto o = out.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) o(r, c) = m(r, c);
  return out;
}

/// A list of equal-size vectors as an (N, size) array.
template <class Vector>
py::array_t<double> toNumpy(const std::vector<Vector>& list, py::ssize_t size) {
  py::array_t<double> out({static_cast<py::ssize_t>(list.size()), size});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < list.size(); ++i)
    for (py::ssize_t j = 0; j < size; ++j) o(static_cast<py::ssize_t>(i), j) = list[i](j);
  return out;
}

/// A pose as [p (3), q (4, w first)].
py::array_t<double> poseToNumpy(const Pose& pose);
/// A motion as {"pose": (7), "twist": (6), "acceleration": (6)}.
py::dict motionToDict(const Motion& motion);

}  // namespace coop::python
