// The trajectory task: time-stamped references of the tool in {C} (pose, optional velocity and
// acceleration feed-forward, wrench, force-axis selection), e.g. planned elsewhere and read from
// a CSV file (sim's scenario reader). Between rows the pose is interpolated by piecewise
// polynomials in the coordinates y = [p; phi], phi the rotation vector of the orientation
// relative to the first row's (q = exp(phi) q_0, unwrapped along the rows):
//  - no feed-forward given: a C2 cubic spline through the rows with zero velocity at the first
//    and the last row;
//  - velocities given: the cubic Hermite interpolant of the rows' poses and velocities (C1);
//  - velocities and accelerations given: the quintic Hermite interpolant (C2).
// The reference twist and acceleration are the exact derivatives of the interpolant (angular:
// w = J(phi) phi', w' = J(phi) phi'' + J'(phi) phi', J the left Jacobian of SO(3)). The wrench
// reference is linear between rows; the selection of row k holds from t_k until the next row.
// Before the first row and after the last, that row is held (zero feed-forward).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "coop/control/task.hpp"

namespace coop::control {

/// One row of a trajectory task (all in {C}).
struct TrajectoryRow {
  double t = 0.0;                       ///< [s] after the task's start t0 (>= 0, increasing)
  Vec3 position = Vec3::Zero();         ///< ^C p_t^d [m]
  Quat orientation = Quat::Identity();  ///< ^C q_t^d
  Vec6 velocity = Vec6::Zero();         ///< ^C [v; w] [m/s, rad/s] (used with has_velocity)
  Vec6 acceleration = Vec6::Zero();  ///< ^C [a; w'] [m/s^2, rad/s^2] (used with has_acceleration)
  Vec6 wrench = Vec6::Zero();        ///< ^C h_t^d [N, N m]
  AxisSelection force_axes{};        ///< S from this row's time on
};

/// The `trajectory` task: the rows of its CSV file (times after the run's start, increasing) and
/// which feed-forward columns the file gave.
struct TrajectoryTaskParameters {
  std::vector<TrajectoryRow> rows;  ///< at least one
  bool has_velocity = false;        ///< the rows' velocities are the feed-forward at the rows
  bool has_acceleration = false;    ///< the rows' accelerations too (needs has_velocity)
};

/// The rotation path of the rows may not turn more than this from the first row's orientation
/// (the left Jacobian of SO(3) is singular at 360 degrees) [degrees].
constexpr double kTrajectoryMaxRotationDeg = 270.0;

/// A bad row: `row` (0-based), `reason` (without the row).
class TrajectoryRowError : public std::invalid_argument {
 public:
  /// The error of row `row` (0-based) for `reason`; what() is "row ROW: REASON".
  TrajectoryRowError(std::size_t row, const std::string& reason)
      : std::invalid_argument("row " + std::to_string(row) + ": " + reason),
        row_(row),
        reason_(reason) {}
  /// The bad row, 0-based.
  std::size_t row() const { return row_; }
  /// Why it is bad (without the row).
  const std::string& reason() const { return reason_; }

 private:
  std::size_t row_;
  std::string reason_;
};

/// Throws TrajectoryRowError for a row that is not finite, has a non-unit quaternion, is not
/// after the previous row (or before 0), or turns more than kTrajectoryMaxRotationDeg from the
/// first row; std::invalid_argument when there is no row or accelerations come without
/// velocities.
void validate(const TrajectoryTaskParameters& parameters);

/// The rows' rotation vectors phi_k with q_k = exp(phi_k) q_0 (phi_0 = 0), each the equivalent
/// rotation vector closest to the previous row's (unwrapped).
std::vector<Vec3> unwrappedRotationVectors(const std::vector<TrajectoryRow>& rows);

/// The left Jacobian of SO(3): d/dt exp(phi) = [J(phi) phi']x exp(phi).
Mat3 so3LeftJacobian(const Vec3& phi);
/// Its time derivative along phi(t) with rate phi'.
Mat3 so3LeftJacobianRate(const Vec3& phi, const Vec3& phi_rate);

/// The trajectory task's supervisor: between rows the position and the rotation vector phi
/// (q = exp(phi) q_0) are interpolated together (a C2 cubic spline with zero end velocities, or
/// cubic / quintic Hermite when the file gives velocities / accelerations), the wrench linearly;
/// each row's selection holds until the next row, and a change of it is a switch event. After the
/// last row its pose and wrench are held.
class TrajectoryTaskSupervisor final : public TaskSupervisor {
 public:
  /// Starts at t0 (the rows' times are after t0). Throws like validate().
  TrajectoryTaskSupervisor(const TrajectoryTaskParameters& parameters, double t0);

  /// Advances to t; true when the selection changed (a switch event). No heap allocation.
  bool update(double t, const Motion& tool_C) override;
  const ToolReference& reference() const override { return reference_; }
  const AxisSelection& forceAxes() const override { return force_axes_; }
  /// 0, then 1, 2, ... at each change of the selection.
  int legIndex() const override { return leg_; }
  std::string legName() const override { return "leg " + std::to_string(leg_); }
  int phaseCode() const override { return leg_; }

 private:
  void evaluate(double t);

  TrajectoryTaskParameters parameters_;
  double t0_;
  Quat q0_;  ///< the first row's orientation
  /// Interval k (rows k, k+1): y(tau) = sum_j c[k][j] tau^j, tau = (t - t_k) / h_k.
  std::vector<std::array<Vec6, 6>> coefficients_;
  ToolReference reference_;
  AxisSelection force_axes_;
  int leg_ = 0;
};

}  // namespace coop::control
