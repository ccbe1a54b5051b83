// Small helpers shared by the check implementations (not installed, not public).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "coop/model/grasp.hpp"
#include "coop/model/spatial.hpp"

namespace coop::verification::detail {

/// The largest value seen and where it was seen (a non-finite value always wins).
struct Worst {
  double value = 0.0;
  std::string where;
  void update(double v, const std::string& at) {
    if (v > value || !std::isfinite(v)) {
      if (std::isfinite(value) || !std::isfinite(v)) {
        value = v;
        where = at;
      }
    }
  }
};

inline VecX stack(const std::vector<Vec6>& v) {
  VecX s(6 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) s.segment<6>(6 * i) = v[i];
  return s;
}

/// ||value - reference|| / ||reference||, with the reference norm floored at `floor`.
template <class A, class B>
double relativeError(const A& value, const B& reference, double floor = 1e-300) {
  return (value - reference).norm() / std::max(reference.norm(), floor);
}

inline std::string sci(double v) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

inline std::string caseName(int n, bool anisotropic) {
  return "N=" + std::to_string(n) + (anisotropic ? " anisotropic" : " isotropic");
}

/// Rotation angle between two orientations (sign-invariant) [rad].
inline double rotationAngle(const Quat& a, const Quat& b) {
  const Quat d = a * b.conjugate();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace coop::verification::detail
