#include "coop/control/task.hpp"

#include <cmath>
#include <stdexcept>

namespace coop::control {

void validate(const RasterTaskParameters& p) {
  auto finite = [](double v, const char* key) {
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(key) + ": not finite");
  };
  finite(p.plunge_duration, "task.plunge_duration");
  finite(p.depth, "task.depth");
  finite(p.force, "task.force");
  finite(p.x_min, "task.x_min");
  finite(p.x_max, "task.x_max");
  finite(p.z_step, "task.z_step");
  if (p.plunge_duration < 0.0) throw std::invalid_argument("task.plunge_duration: must be >= 0");
  if (p.force <= 0.0) throw std::invalid_argument("task.force: must be positive");
  if (!(p.x_min < p.x_max)) throw std::invalid_argument("task.x_min: must be below task.x_max");
  if (p.z_step <= 0.0) throw std::invalid_argument("task.z_step: must be positive");
}

const char* phaseName(RasterPhase phase) {
  switch (phase) {
    case RasterPhase::Plunge:
      return "plunge";
    case RasterPhase::MinusX:
      return "-x";
    case RasterPhase::MinusZAfterMinusX:
      return "-z";
    case RasterPhase::PlusX:
      return "+x";
    case RasterPhase::MinusZAfterPlusX:
      return "-z";
  }
  return "?";
}

RasterTaskSupervisor::RasterTaskSupervisor(const RasterTaskParameters& parameters,
                                           const Pose& initial_tool_C)
    : parameters_(parameters) {
  reference_.pose.p = Vec3(initial_tool_C.p.x(), parameters.depth, initial_tool_C.p.z());
  reference_.pose.q = parameters.orientation;
  enter(RasterPhase::Plunge, initial_tool_C.p);
}

void RasterTaskSupervisor::enter(RasterPhase phase, const Vec3& p_Ct) {
  phase_ = phase;
  reference_.wrench.setZero();
  const double F = parameters_.force;
  switch (phase) {
    case RasterPhase::Plunge:
      break;
    case RasterPhase::MinusX:
      reference_.wrench.x() = -F;
      break;
    case RasterPhase::PlusX:
      reference_.wrench.x() = F;
      break;
    case RasterPhase::MinusZAfterMinusX:
    case RasterPhase::MinusZAfterPlusX:
      reference_.wrench.z() = -F;
      z_leg_start_ = p_Ct.z();
      break;
  }
}

bool RasterTaskSupervisor::update(double t, const Vec3& p_Ct) {
  RasterPhase next = phase_;
  switch (phase_) {
    case RasterPhase::Plunge:
      if (t >= parameters_.plunge_duration) next = RasterPhase::MinusX;
      break;
    case RasterPhase::MinusX:
      if (p_Ct.x() <= parameters_.x_min) next = RasterPhase::MinusZAfterMinusX;
      break;
    case RasterPhase::MinusZAfterMinusX:
      if (p_Ct.z() <= z_leg_start_ - parameters_.z_step) next = RasterPhase::PlusX;
      break;
    case RasterPhase::PlusX:
      if (p_Ct.x() >= parameters_.x_max) next = RasterPhase::MinusZAfterPlusX;
      break;
    case RasterPhase::MinusZAfterPlusX:
      if (p_Ct.z() <= z_leg_start_ - parameters_.z_step) next = RasterPhase::MinusX;
      break;
  }
  if (next == phase_) return false;
  enter(next, p_Ct);
  ++leg_index_;
  return true;
}

}  // namespace coop::control
