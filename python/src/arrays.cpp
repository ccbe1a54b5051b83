#include "arrays.hpp"

#include <cmath>
#include <sstream>

namespace coop::python {

py::array_t<double, py::array::c_style> toDoubleArray(py::handle value, const std::string& name,
                                                      bool finite) {
  if (value.is_none()) throw py::type_error(name + ": expected an array of numbers, got None");
  py::array array = py::array::ensure(value);
  if (!array)
    throw py::type_error(name + ": expected an array of numbers, got " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(name + ": expected real numbers, got dtype " +
                         std::string(py::str(array.dtype())));
  auto doubles = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!doubles) throw py::type_error(name + ": cannot be converted to float64");
  if (finite) {
    const double* data = doubles.data();
    for (py::ssize_t i = 0; i < doubles.size(); ++i)
      if (!std::isfinite(data[i])) {
        std::ostringstream message;
        message << name << ": not finite (entry " << i << " of the flattened array is " << data[i]
                << ")";
        throw py::value_error(message.str());
      }
  }
  return doubles;
}

std::string shapeText(const std::vector<py::ssize_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) text += ", ";
    text += shape[i] < 0 ? std::string("n") : std::to_string(shape[i]);
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

void requireShape(const py::array& array, const std::vector<py::ssize_t>& shape,
                  const std::string& name) {
  bool ok = array.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t i = 0; ok && i < shape.size(); ++i)
    ok = shape[i] < 0 || array.shape(static_cast<py::ssize_t>(i)) == shape[i];
  if (!ok) {
    std::vector<py::ssize_t> actual(array.shape(), array.shape() + array.ndim());
    throw py::value_error(name + ": expected shape " + shapeText(shape) + ", got " +
                          shapeText(actual));
  }
}

Eigen::VectorXd toVector(py::handle value, const std::string& name, Eigen::Index size) {
  const auto array = toDoubleArray(value, name);
  requireShape(array, {static_cast<py::ssize_t>(size)}, name);
  return Eigen::Map<const Eigen::VectorXd>(array.data(), size);
}

RowMatrix toMatrix(py::handle value, const std::string& name, Eigen::Index rows,
                   Eigen::Index cols) {
  const auto array = toDoubleArray(value, name);
  requireShape(array, {static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)}, name);
  return Eigen::Map<const RowMatrix>(array.data(), array.shape(0), array.shape(1));
}

std::vector<Vec6> toVec6List(py::handle value, const std::string& name, int count) {
  const RowMatrix m = toMatrix(value, name, count, 6);
  std::vector<Vec6> list(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) list[i] = m.row(i).transpose();
  return list;
}

std::vector<Vec3> toVec3List(py::handle value, const std::string& name, int count) {
  const RowMatrix m = toMatrix(value, name, count, 3);
  if (m.rows() == 0) throw py::value_error(name + ": at least one point is needed");
  std::vector<Vec3> list(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) list[i] = m.row(i).transpose();
  return list;
}

Mat3 toMatrix3(py::handle value, const std::string& name) {
  const auto array = toDoubleArray(value, name);
  if (array.ndim() == 0) return array.data()[0] * Mat3::Identity();
  if (array.ndim() == 1) {
    requireShape(array, {3}, name);
    return Vec3(array.data()[0], array.data()[1], array.data()[2]).asDiagonal();
  }
  requireShape(array, {3, 3}, name);
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(array.data());
}

Quat toQuaternion(const Vec4& wxyz, const std::string& name) {
  const double norm = wxyz.norm();
  if (!(std::abs(norm - 1.0) <= 1e-6)) {
    std::ostringstream message;
    message << name << ": not a unit quaternion [w, x, y, z] (norm " << norm << ")";
    throw py::value_error(message.str());
  }
  return quatFromWxyz(wxyz / norm);
}

Pose poseFromArray(const Eigen::Matrix<double, 7, 1>& x, const std::string& name) {
  Pose pose;
  pose.p = x.head<3>();
  pose.q = toQuaternion(x.tail<4>(), name + " (orientation, entries 3-6)");
  return pose;
}

Pose toPose(py::handle value, const std::string& name) {
  return poseFromArray(toFixedVector<7>(value, name), name);
}

py::array_t<double> poseToNumpy(const Pose& pose) {
  Eigen::Matrix<double, 7, 1> x;
  x << pose.p, quatToWxyz(pose.q);
  return toNumpy(x);
}

py::dict motionToDict(const Motion& motion) {
  py::dict d;
  d["pose"] = poseToNumpy(motion.pose);
  d["twist"] = toNumpy(motion.twist);
  d["acceleration"] = toNumpy(motion.acceleration);
  return d;
}

}  // namespace coop::python
