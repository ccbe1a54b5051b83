#pragma once
// The reduced plant's step-size adjustment (an implementation detail of ReducedPlant, in a
// header so that verification/ can check it against odeint's own).
#include <algorithm>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>

namespace coop::sim {

/// Odeint's default step adjustment (the same formulas), capped at `*cap` (ReducedPlant sets it
/// just above the current advanceTo interval, which no step exceeds anyway, so the cap changes
/// no step). A growth whose result is certain to reach the cap returns the cap without
/// odeint's two pow() calls (4 % of the paper scenario's time):
///   0.9 max(err, 5^-p)^(-1/p) dt >= cap  <=>  max(err, 5^-p) <= (0.9 dt / cap)^p.
/// `cap` must outlive the adjuster; *cap == 0 means no cap (odeint's behaviour).
class CappedStepAdjuster : public boost::numeric::odeint::default_step_adjuster<double, double> {
 public:
  /// Odeint's adjuster, whose formulas are used.
  using Base = boost::numeric::odeint::default_step_adjuster<double, double>;
  /// No cap by default (odeint default-constructs its adjuster argument; clang instantiates it).
  explicit CappedStepAdjuster(const double* cap = &no_cap_) : cap_(cap) {}
  /// After a rejected step: odeint's smaller step for `error` (> 1), within the cap.
  double decrease_step(double dt, double error, int error_order) {
    m_max_dt = *cap_;
    return Base::decrease_step(dt, error, error_order);
  }
  /// After an accepted step: odeint's larger step for `error` (< 0.5), at most the cap.
  double increase_step(double dt, double error, int stepper_order) {
    m_max_dt = *cap_;
    if (error < 0.5 && m_max_dt > 0.0) {
      const double ratio = 0.9 * dt / m_max_dt;
      double threshold = 1.0, floor = 1.0;  // ratio^p, 5^-p
      for (int k = 0; k < stepper_order; ++k) {
        threshold *= ratio;
        floor *= 0.2;
      }
      if (std::max(error, floor) <= threshold) return m_max_dt;
    }
    return Base::increase_step(dt, error, stepper_order);
  }
  /// Whether `dt` is within the cap.
  bool check_step_size_limit(double dt) {
    m_max_dt = *cap_;
    return Base::check_step_size_limit(dt);
  }

 private:
  static constexpr double no_cap_ = 0.0;
  const double* cap_;
};

}  // namespace coop::sim
