#include "coop/control/trajectory_task.hpp"

#include <algorithm>
#include <cmath>

namespace coop::control {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The coefficients a(theta) = (1 - cos)/theta^2, b = (theta - sin)/theta^3 of the left
/// Jacobian and a'/theta, b'/theta (their series below theta = 0.05, where the closed forms
/// cancel; the truncated terms are below 1e-13).
struct JacobianCoefficients {
  double a, b, da_over_theta, db_over_theta;
};
JacobianCoefficients jacobianCoefficients(double theta) {
  const double t2 = theta * theta;
  if (theta < 0.05) {
    const double t4 = t2 * t2;
    return {0.5 - t2 / 24.0 + t4 / 720.0, 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0,
            -1.0 / 12.0 + t2 / 180.0 - t4 / 6720.0, -1.0 / 60.0 + t2 / 1260.0 - t4 / 60480.0};
  }
  const double c = std::cos(theta), s = std::sin(theta), t3 = t2 * theta;
  return {(1.0 - c) / t2, (theta - s) / t3, (theta * s - 2.0 * (1.0 - c)) / (t3 * theta),
          (theta * (1.0 - c) - 3.0 * (theta - s)) / (t3 * t2)};
}

Quat expRotation(const Vec3& phi) {
  const double theta = phi.norm();
  if (theta == 0.0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(theta, phi / theta));
}

}  // namespace

// J(phi) = I + a [phi]x + b [phi]x^2.
Mat3 so3LeftJacobian(const Vec3& phi) {
  const JacobianCoefficients k = jacobianCoefficients(phi.norm());
  const Mat3 K = skew(phi);
  return Mat3::Identity() + k.a * K + k.b * K * K;
}

// J' = a [phi']x + b ([phi']x [phi]x + [phi]x [phi']x) + (a'/theta [phi]x + b'/theta [phi]x^2)
// (phi . phi'), with theta' = phi . phi' / theta.
Mat3 so3LeftJacobianRate(const Vec3& phi, const Vec3& phi_rate) {
  const JacobianCoefficients k = jacobianCoefficients(phi.norm());
  const Mat3 K = skew(phi), Kd = skew(phi_rate);
  const double r = phi.dot(phi_rate);
  return k.a * Kd + k.b * (Kd * K + K * Kd) + r * (k.da_over_theta * K + k.db_over_theta * K * K);
}

std::vector<Vec3> unwrappedRotationVectors(const std::vector<TrajectoryRow>& rows) {
  std::vector<Vec3> phi(rows.size(), Vec3::Zero());
  if (rows.empty()) return phi;
  const Quat q0 = rows[0].orientation;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    Quat dq = rows[k].orientation * q0.conjugate();
    if (dq.w() < 0.0) dq.coeffs() = -dq.coeffs();
    const Eigen::AngleAxisd r(dq);
    const Vec3& previous = phi[k - 1];
    Vec3 axis = r.axis();
    if (r.angle() < 1e-12) {  // no principal axis: the previous direction (a full turn)
      if (previous.norm() == 0.0) continue;
      axis = previous.normalized();
    }
    double best = -1.0;
    for (int n = -1; n <= 1; ++n) {  // the equivalent rotation vectors (angle + 2 pi n) u
      const Vec3 candidate = (r.angle() + 2.0 * kPi * n) * axis;
      const double d = (candidate - previous).norm();
      if (best < 0.0 || d < best) {
        best = d;
        phi[k] = candidate;
      }
    }
  }
  return phi;
}

void validate(const TrajectoryTaskParameters& p) {
  if (p.rows.empty()) throw std::invalid_argument("no row (at least one)");
  if (p.has_acceleration && !p.has_velocity)
    throw std::invalid_argument("accelerations need the velocities too");
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    const TrajectoryRow& r = p.rows[k];
    if (!std::isfinite(r.t) || !r.position.allFinite() || !r.orientation.coeffs().allFinite() ||
        !r.velocity.allFinite() || !r.acceleration.allFinite() || !r.wrench.allFinite())
      throw TrajectoryRowError(k, "not finite");
    if (std::abs(r.orientation.norm() - 1.0) > 1e-9)
      throw TrajectoryRowError(k, "the orientation is not a unit quaternion");
    if (k == 0 && r.t < 0.0) throw TrajectoryRowError(k, "time before 0");
    if (k > 0 && !(r.t > p.rows[k - 1].t))
      throw TrajectoryRowError(k, "time not after the previous row's (rows sorted by time)");
  }
  const std::vector<Vec3> phi = unwrappedRotationVectors(p.rows);
  for (std::size_t k = 0; k < phi.size(); ++k)
    if (phi[k].norm() > kTrajectoryMaxRotationDeg * kPi / 180.0)
      throw TrajectoryRowError(k, "the orientation turned more than " +
                                      std::to_string(static_cast<int>(kTrajectoryMaxRotationDeg)) +
                                      " degrees from the first row's along the rows");
}

TrajectoryTaskSupervisor::TrajectoryTaskSupervisor(const TrajectoryTaskParameters& parameters,
                                                   double t0)
    : parameters_(parameters), t0_(t0) {
  validate(parameters_);
  const std::vector<TrajectoryRow>& rows = parameters_.rows;
  const std::size_t n = rows.size();
  q0_ = rows[0].orientation;
  const std::vector<Vec3> phi = unwrappedRotationVectors(rows);
  std::vector<Vec6> y(n), yd(n, Vec6::Zero()), ydd(n, Vec6::Zero());
  for (std::size_t k = 0; k < n; ++k) y[k] << rows[k].position, phi[k];
  if (parameters_.has_velocity) {
    for (std::size_t k = 0; k < n; ++k) {
      const Mat3 J_inv = so3LeftJacobian(phi[k]).inverse();
      yd[k] << rows[k].velocity.head<3>(), J_inv * rows[k].velocity.tail<3>();
      if (parameters_.has_acceleration) {
        const Vec3 phi_rate = yd[k].tail<3>();
        ydd[k] << rows[k].acceleration.head<3>(),
            J_inv *
                (rows[k].acceleration.tail<3>() - so3LeftJacobianRate(phi[k], phi_rate) * phi_rate);
      }
    }
  } else if (n > 2) {
    // The clamped C2 cubic spline: for the interior rows (Thomas algorithm)
    // h_i v_{i-1} + 2 (h_{i-1} + h_i) v_i + h_{i-1} v_{i+1}
    //   = 3 (h_i (y_i - y_{i-1}) / h_{i-1} + h_{i-1} (y_{i+1} - y_i) / h_i), v_0 = v_{n-1} = 0.
    std::vector<double> c_prime(n, 0.0);
    std::vector<Vec6> d_prime(n, Vec6::Zero());
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = rows[i].t - rows[i - 1].t, h1 = rows[i + 1].t - rows[i].t;
      const double a = h1, b = 2.0 * (h0 + h1), c = h0;
      const Vec6 d = 3.0 * (h1 * (y[i] - y[i - 1]) / h0 + h0 * (y[i + 1] - y[i]) / h1);
      const double m = b - (i > 1 ? a * c_prime[i - 1] : 0.0);
      c_prime[i] = c / m;
      d_prime[i] = (d - (i > 1 ? Vec6(a * d_prime[i - 1]) : Vec6::Zero())) / m;
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      yd[i] = d_prime[i] - c_prime[i] * yd[i + 1];
      if (i == 1) break;
    }
  }
  coefficients_.resize(n > 0 ? n - 1 : 0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = rows[k + 1].t - rows[k].t;
    const Vec6 dy = y[k + 1] - y[k], v0 = h * yd[k], v1 = h * yd[k + 1];
    const Vec6 a0 = h * h * ydd[k], a1 = h * h * ydd[k + 1];
    std::array<Vec6, 6>& c = coefficients_[k];
    c[0] = y[k];
    c[1] = v0;
    if (parameters_.has_acceleration) {  // quintic Hermite
      c[2] = 0.5 * a0;
      c[3] = 10.0 * dy - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
      c[4] = -15.0 * dy + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
      c[5] = 6.0 * dy - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
    } else {  // cubic Hermite
      c[2] = 3.0 * dy - 2.0 * v0 - v1;
      c[3] = -2.0 * dy + v0 + v1;
      c[4] = c[5] = Vec6::Zero();
    }
  }
  evaluate(t0);
}

void TrajectoryTaskSupervisor::evaluate(double t) {
  const std::vector<TrajectoryRow>& rows = parameters_.rows;
  const double s = t - t0_;
  auto hold = [this](const TrajectoryRow& r) {
    reference_.pose.p = r.position;
    reference_.pose.q = r.orientation;
    reference_.twist.setZero();
    reference_.acceleration.setZero();
    reference_.wrench = r.wrench;
    force_axes_ = r.force_axes;
  };
  if (s <= rows.front().t) return hold(rows.front());
  if (s >= rows.back().t) return hold(rows.back());
  const auto next = std::upper_bound(rows.begin(), rows.end(), s,
                                     [](double v, const TrajectoryRow& r) { return v < r.t; });
  const std::size_t k = static_cast<std::size_t>(next - rows.begin()) - 1;
  const double h = rows[k + 1].t - rows[k].t, tau = (s - rows[k].t) / h;
  const std::array<Vec6, 6>& c = coefficients_[k];
  // Horner for y, y_tau, y_tautau.
  Vec6 y = c[5], dy = 5.0 * c[5], ddy = 20.0 * c[5];
  for (int j = 4; j >= 0; --j) y = y * tau + c[static_cast<std::size_t>(j)];
  for (int j = 4; j >= 1; --j)
    dy = dy * tau + static_cast<double>(j) * c[static_cast<std::size_t>(j)];
  for (int j = 4; j >= 2; --j)
    ddy = ddy * tau + static_cast<double>(j * (j - 1)) * c[static_cast<std::size_t>(j)];
  const Vec6 yd = dy / h, ydd = ddy / (h * h);
  const Vec3 phi = y.tail<3>(), phi_rate = yd.tail<3>();
  const Mat3 J = so3LeftJacobian(phi);
  reference_.pose.p = y.head<3>();
  reference_.pose.q = (expRotation(phi) * q0_).normalized();
  reference_.twist << yd.head<3>(), J * phi_rate;
  reference_.acceleration << ydd.head<3>(),
      J * ydd.tail<3>() + so3LeftJacobianRate(phi, phi_rate) * phi_rate;
  reference_.wrench = (1.0 - tau) * rows[k].wrench + tau * rows[k + 1].wrench;
  force_axes_ = rows[k].force_axes;
}

bool TrajectoryTaskSupervisor::update(double t, const Motion& /*tool_C*/) {
  const AxisSelection before = force_axes_;
  evaluate(t);
  if (force_axes_ == before) return false;
  ++leg_;
  return true;
}

}  // namespace coop::control
