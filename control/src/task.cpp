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

const char* legEndName(LegEnd end) {
  switch (end) {
    case LegEnd::Running:
      return "running";
    case LegEnd::Duration:
      return "duration";
    case LegEnd::Condition:
      return "condition";
  }
  return "?";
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
                                           const Pose& initial_tool_C,
                                           const AxisSelection& force_axes)
    : parameters_(parameters), force_axes_(force_axes) {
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

void validate(const WaypointTaskParameters& p) {
  if (p.segments.empty()) throw std::invalid_argument("task.segments: no segment (at least one)");
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    const WaypointSegment& s = p.segments[k];
    const std::string key = "task.segments[" + std::to_string(k) + "]";
    if (!std::isfinite(s.duration) || s.duration <= 0.0)
      throw std::invalid_argument(key + ".duration: must be positive");
    if (!s.position.allFinite()) throw std::invalid_argument(key + ".position: not finite");
    if (!s.wrench.allFinite()) throw std::invalid_argument(key + ".wrench: not finite");
    if (!s.orientation.coeffs().allFinite() || std::abs(s.orientation.norm() - 1.0) > 1e-9)
      throw std::invalid_argument(key + ".orientation: not a unit quaternion");
    const SegmentEndCondition& c = s.until;
    if (!std::isfinite(c.value)) throw std::invalid_argument(key + ".until: not finite");
    if (c.kind != SegmentEndCondition::Kind::None && (c.axis < 0 || c.axis > 2))
      throw std::invalid_argument(key + ".until.axis: must be x, y or z");
    if (c.kind == SegmentEndCondition::Kind::Within && !(c.value > 0.0))
      throw std::invalid_argument(key + ".until.distance: must be positive");
  }
}

std::array<double, 3> quinticTimeLaw(double tau) {
  if (tau <= 0.0) return {0.0, 0.0, 0.0};
  if (tau >= 1.0) return {1.0, 0.0, 0.0};
  const double t2 = tau * tau, t3 = t2 * tau;
  return {t3 * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - 2.0 * tau + t2),
          60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2)};
}

bool holds(const SegmentEndCondition& c, const Vec3& p_Ct, const Vec3& target_C) {
  switch (c.kind) {
    case SegmentEndCondition::Kind::None:
      return false;
    case SegmentEndCondition::Kind::Above:
      return p_Ct[c.axis] > c.value;
    case SegmentEndCondition::Kind::Below:
      return p_Ct[c.axis] < c.value;
    case SegmentEndCondition::Kind::Within:
      return (p_Ct - target_C).norm() <= c.value;
  }
  return false;
}

WaypointTaskSupervisor::WaypointTaskSupervisor(const WaypointTaskParameters& parameters, double t0,
                                               const Pose& initial_tool_C,
                                               const AxisSelection& initial_force_axes)
    : parameters_(parameters),
      force_axes_(initial_force_axes),
      ended_by_condition_(parameters.segments.size(), 0) {
  validate(parameters_);
  time_ = t0;
  enter(0, t0, initial_tool_C);
  interpolate(t0);
}

void WaypointTaskSupervisor::enter(int segment, double t, const Pose& start) {
  segment_ = segment;
  const WaypointSegment& s = parameters_.segments[static_cast<std::size_t>(segment)];
  start_time_ = t;
  start_pose_ = start;
  target_.p = s.sets_position ? s.position : start.p;
  target_.q = s.sets_orientation ? s.orientation : start.q;
  if (s.sets_force_axes) force_axes_ = s.force_axes;
  reference_.wrench = s.wrench;
}

// Position p0 + s (p1 - p0) and orientation exp(s theta u) q0 with the quintic time law; the
// feed-forward their derivatives (theta u fixed over the segment, so w = theta u ds/dt).
void WaypointTaskSupervisor::interpolate(double t) {
  const WaypointSegment& s = parameters_.segments[static_cast<std::size_t>(segment_)];
  const double T = s.duration;
  const std::array<double, 3> law = quinticTimeLaw((t - start_time_) / T);
  const Vec3 dp = target_.p - start_pose_.p;
  Quat dq = target_.q * start_pose_.q.conjugate();
  if (dq.w() < 0.0) dq.coeffs() = -dq.coeffs();  // the short way round
  const Eigen::AngleAxisd rotation(dq);
  const Vec3 theta_u = rotation.angle() * rotation.axis();
  reference_.pose.p = start_pose_.p + law[0] * dp;
  reference_.pose.q =
      (Quat(Eigen::AngleAxisd(law[0] * rotation.angle(), rotation.axis())) * start_pose_.q)
          .normalized();
  reference_.twist << (law[1] / T) * dp, (law[1] / T) * theta_u;
  reference_.acceleration << (law[2] / (T * T)) * dp, (law[2] / (T * T)) * theta_u;
}

LegEnd WaypointTaskSupervisor::legEnd(int k) const {
  if (endedByCondition(k)) return LegEnd::Condition;
  if (k < segment_) return LegEnd::Duration;
  const double end = start_time_ + parameters_.segments[static_cast<std::size_t>(k)].duration;
  return k == segment_ && time_ >= end - 1e-12 ? LegEnd::Duration : LegEnd::Running;
}

bool WaypointTaskSupervisor::update(double t, const Motion& tool_C) {
  time_ = t;
  bool event = false;
  const std::size_t n = parameters_.segments.size();
  // Ends by duration (several segments may end within one period).
  while (static_cast<std::size_t>(segment_) + 1 < n &&
         t >= start_time_ + parameters_.segments[static_cast<std::size_t>(segment_)].duration -
                  1e-12) {
    const double end =
        start_time_ + parameters_.segments[static_cast<std::size_t>(segment_)].duration;
    enter(segment_ + 1, end, target_);
    event = true;
  }
  // The current segment's end condition, once per period: ended, the next segment starts now
  // from the reference pose of this moment (the last one holds it).
  const WaypointSegment& s = parameters_.segments[static_cast<std::size_t>(segment_)];
  if (!held_ && t < start_time_ + s.duration - 1e-12 && holds(s.until, tool_C.pose.p, target_.p)) {
    interpolate(t);
    const Pose here = reference_.pose;
    ended_by_condition_[static_cast<std::size_t>(segment_)] = 1;
    if (static_cast<std::size_t>(segment_) + 1 < n) {
      enter(segment_ + 1, t, here);
      event = true;
    } else {
      held_ = true;
      start_pose_ = target_ = here;
    }
  }
  interpolate(t);
  return event;
}

}  // namespace coop::control
