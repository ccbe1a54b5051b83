#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>

#include "coop/sim/plant.hpp"
#include "coop/sim/step_adjuster.hpp"

namespace coop::sim {

namespace odeint = boost::numeric::odeint;

const char* plantName(PlantKind kind) {
  return kind == PlantKind::Reduced ? "reduced" : "reference";
}

const char* stepperName(ReducedStepper stepper) {
  switch (stepper) {
    case ReducedStepper::Dopri5:
      return "dopri5";
    case ReducedStepper::CashKarp54:
      return "cash_karp54";
    case ReducedStepper::BogackiShampine32:
      return "bogacki_shampine32";
    case ReducedStepper::ShuOsher32:
      return "shu_osher32";
  }
  return "?";
}

namespace {

using StateVector = ReducedPlant::StateVector;

/// Stops a run that would hang: a step below this floor [s], or more derivative evaluations
/// than this in one control period (the paper's scenario needs about 4).
constexpr double kMinStep = 1e-12;  // the message below states it
constexpr long kMaxEvaluationsPerPeriod = 20000;

/// Bogacki-Shampine 3(2) (Bogacki & Shampine 1989): c = [0, 1/2, 3/4, 1], a = [1/2; 0, 3/4;
/// 2/9, 1/3, 4/9], b = [2/9, 1/3, 4/9, 0], embedded 2nd order b* = [7/24, 1/4, 1/3, 1/8]; odeint
/// takes the error weights b - b*.
class BogackiShampine32 : public odeint::explicit_error_generic_rk<4, 3, 3, 2, StateVector, double,
                                                                   StateVector, double> {
 public:
  using Base =
      odeint::explicit_error_generic_rk<4, 3, 3, 2, StateVector, double, StateVector, double>;
  BogackiShampine32()
      : Base(boost::fusion::make_vector(boost::array<double, 1>{{1.0 / 2.0}},
                                        boost::array<double, 2>{{0.0, 3.0 / 4.0}},
                                        boost::array<double, 3>{{2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0}}),
             boost::array<double, 4>{{2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0}},
             boost::array<double, 4>{{2.0 / 9.0 - 7.0 / 24.0, 1.0 / 3.0 - 1.0 / 4.0,
                                      4.0 / 9.0 - 1.0 / 3.0, -1.0 / 8.0}},
             boost::array<double, 4>{{0.0, 1.0 / 2.0, 3.0 / 4.0, 1.0}}) {}
};

/// Shu-Osher's three-stage third-order Runge-Kutta (SSPRK3), c = [0, 1, 1/2],
/// a = [1; 1/4, 1/4], b = [1/6, 1/6, 2/3], with the second-order solution y + h k3 embedded
/// (b* = [0, 0, 1]: sum b* = 1, sum b* c = 1/2). Its local error coefficients, (-1/24, 1/12)
/// on the two third-order elementary differentials, are half those of the trapezoidal rule
/// b* = [1/2, 1/2, 0] (1/12, -1/6): on the paper's scenario at 1e-10, 3.31 instead of 3.44
/// derivative evaluations per control period. Odeint takes b - b*.
class ShuOsher32 : public odeint::explicit_error_generic_rk<3, 3, 3, 2, StateVector, double,
                                                            StateVector, double> {
 public:
  using Base =
      odeint::explicit_error_generic_rk<3, 3, 3, 2, StateVector, double, StateVector, double>;
  ShuOsher32()
      : Base(boost::fusion::make_vector(boost::array<double, 1>{{1.0}},
                                        boost::array<double, 2>{{0.25, 0.25}}),
             boost::array<double, 3>{{1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0}},
             boost::array<double, 3>{{1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0 - 1.0}},
             boost::array<double, 3>{{0.0, 1.0, 0.5}}) {}
};

template <class ErrorStepper>
using Controlled = odeint::controlled_runge_kutta<
    ErrorStepper,
    odeint::default_error_checker<double, odeint::array_algebra, odeint::default_operations>,
    CappedStepAdjuster>;

template <class ErrorStepper>
Controlled<ErrorStepper> makeControlled(const ReducedPlantOptions& o, const double* cap) {
  using C = Controlled<ErrorStepper>;
  return C(typename C::error_checker_type(o.absolute_tolerance, o.relative_tolerance),
           CappedStepAdjuster(cap), ErrorStepper());
}

}  // namespace

// Odeint's controlled steppers copy their stepper, whose stage buffers are not yet
// initialized (they are written before they are read): GCC 12 warns falsely there.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
struct ReducedPlant::Stepper {
  using Dopri5 = Controlled<odeint::runge_kutta_dopri5<StateVector>>;
  using CashKarp54 = Controlled<odeint::runge_kutta_cash_karp54<StateVector>>;
  using BogackiShampine = Controlled<BogackiShampine32>;
  using ShuOsher = Controlled<ShuOsher32>;
  using Variant = std::variant<Dopri5, CashKarp54, BogackiShampine, ShuOsher>;
  static Variant make(const ReducedPlantOptions& o, const double* cap) {
    switch (o.stepper) {
      case ReducedStepper::ShuOsher32:
        return makeControlled<ShuOsher32>(o, cap);
      case ReducedStepper::CashKarp54:
        return makeControlled<odeint::runge_kutta_cash_karp54<StateVector>>(o, cap);
      case ReducedStepper::BogackiShampine32:
        return makeControlled<BogackiShampine32>(o, cap);
      case ReducedStepper::Dopri5:
        break;
    }
    return makeControlled<odeint::runge_kutta_dopri5<StateVector>>(o, cap);
  }
  explicit Stepper(const ReducedPlantOptions& o) : controlled(make(o, &step_cap)) {}
  Stepper(const Stepper&) = delete;  // the adjusters point at this object's step_cap
  Stepper& operator=(const Stepper&) = delete;
  /// CappedStepAdjuster's cap: 1e-6 above the current advanceTo interval. Interval lengths
  /// differ by rounding (4e-14 s at t ~ 200 s), so a cap equal to one interval would split the
  /// next, slightly longer one.
  double step_cap = 0.0;
  Variant controlled;
};
#pragma GCC diagnostic pop

ReducedPlant::ReducedPlant(const CooperativeModel& model, const ReducedPlantOptions& options)
    : model_(model),
      options_(options),
      data_(model_),
      input_(model_.numArms()),
      stepper_(std::make_unique<Stepper>(options)) {
  if (!(options.absolute_tolerance > 0.0) || !(options.relative_tolerance > 0.0))
    throw std::invalid_argument("simulation.tolerance: must be positive");
  if (!(options.initial_step > 0.0))
    throw std::invalid_argument("reduced plant initial step: must be positive");
}

ReducedPlant::~ReducedPlant() = default;

void ReducedPlant::setInputFunction(InputFunction inputs) {
  inputs_ = std::move(inputs);
}

namespace {

/// The object state of the integrator's state x (13), its quaternion normalized. Into `s`, a
/// preallocated state at every derivative evaluation: no default-initialized copy overwritten.
inline void unpack(const ReducedPlant::StateVector& x, ObjectState& s) {
  s.pose.p = Vec3(x[0], x[1], x[2]);
  s.pose.q = normalizedQuaternion(Quat(x[3], x[4], x[5], x[6]));
  for (int j = 0; j < 6; ++j) s.twist[j] = x[7 + j];
}

}  // namespace

void ReducedPlant::initialize(double t0, const ObjectState& state) {
  if (!inputs_) throw std::logic_error("ReducedPlant::initialize: no input function");
  if (!state.pose.p.allFinite() || !state.twist.allFinite() || !state.pose.q.coeffs().allFinite())
    throw std::invalid_argument("initial state: not finite");
  const Quat q = state.pose.q.normalized();
  x_ = {state.pose.p.x(),
        state.pose.p.y(),
        state.pose.p.z(),
        q.w(),
        q.x(),
        q.y(),
        q.z(),
        state.twist[0],
        state.twist[1],
        state.twist[2],
        state.twist[3],
        state.twist[4],
        state.twist[5]};
  t_ = t0;
  dt_ = options_.initial_step;
  evaluations_ = 0;
}

// State derivative: [v; qdot; a; alpha] with qdot = 1/2 [0; w] (x) q and [a; alpha] of Eq. 13.
void ReducedPlant::derivative(const StateVector& x, StateVector& dxdt, double t) {
  ++evaluations_;
  ObjectState& s = stage_state_;
  unpack(x, s);
  inputs_(t, s, input_);
  const Vec6& acc = forwardAccelerationMatrixFree(model_, data_, s, input_);
  const double qw = x[3], qx = x[4], qy = x[5], qz = x[6];
  const double wx = x[10], wy = x[11], wz = x[12];
  dxdt[0] = x[7];
  dxdt[1] = x[8];
  dxdt[2] = x[9];
  dxdt[3] = 0.5 * (-wx * qx - wy * qy - wz * qz);
  dxdt[4] = 0.5 * (wx * qw + wy * qz - wz * qy);
  dxdt[5] = 0.5 * (-wx * qz + wy * qw + wz * qx);
  dxdt[6] = 0.5 * (wx * qy - wy * qx + wz * qw);
  for (int j = 0; j < 6; ++j) dxdt[7 + j] = acc[j];
}

void ReducedPlant::advanceTo(double t_end) {
  if (t_end < t_) throw std::logic_error("ReducedPlant::advanceTo: time goes backwards");
  if (t_end == t_) return;
  auto system = [this](const StateVector& x, StateVector& dxdt, double t) {
    derivative(x, dxdt, t);
  };
  double t = t_;
  double dt = dt_;
  stepper_->step_cap = (t_end - t_) * (1.0 + 1e-6);
  std::visit(
      [&](auto& controlled) {
        // The inputs may have jumped at t_: an FSAL derivative is re-evaluated.
        if constexpr (std::is_same_v<std::decay_t<decltype(controlled)>, Stepper::Dopri5>)
          controlled.reset();
        int rejected_in_a_row = 0;
        const auto evaluations_at_start = evaluations_;
        while (t < t_end) {
          if (evaluations_ - evaluations_at_start > kMaxEvaluationsPerPeriod)
            throw std::runtime_error(
                "reduced plant: more than " + std::to_string(kMaxEvaluationsPerPeriod) +
                " derivative evaluations in one control period at t = " + std::to_string(t) +
                " s (too stiff for the control rate and tolerances)");
          const double remaining = t_end - t;
          const bool last = dt >= remaining * (1.0 - 1e-12);
          double trial = last ? remaining : dt;
          const odeint::controlled_step_result result = controlled.try_step(system, x_, t, trial);
          if (result == odeint::success) {
            rejected_in_a_row = 0;
            for (double v : x_)
              if (!std::isfinite(v))
                throw std::runtime_error(
                    "reduced plant: non-finite state at t = " + std::to_string(t) + " s");
            if (last) {
              t = t_end;
              dt = std::max(dt, trial);  // a clipped last step must not shrink the next period's
            } else {
              dt = trial;
            }
          } else {
            dt = trial;
            if (++rejected_in_a_row > 200 || !(dt > kMinStep) || t + dt == t)
              throw std::runtime_error(
                  "reduced plant: step size below the floor of 1e-12 s (or 200 rejected steps in "
                  "a row) at t = " +
                  std::to_string(t) + " s");
          }
        }
      },
      stepper_->controlled);
  // Keep the quaternion unit.
  const Quat q = normalizedQuaternion(Quat(x_[3], x_[4], x_[5], x_[6]));
  x_[3] = q.w();
  x_[4] = q.x();
  x_[5] = q.y();
  x_[6] = q.z();
  for (double v : x_)
    if (!std::isfinite(v))
      throw std::runtime_error("reduced plant: non-finite state at t = " + std::to_string(t_end) +
                               " s");
  t_ = t_end;
  dt_ = dt;
}

ObjectState ReducedPlant::objectState() const {
  ObjectState s;
  unpack(x_, s);
  return s;
}

void ReducedPlant::graspWrenches(std::vector<Vec6>& h) {
  ObjectState s;
  unpack(x_, s);
  inputs_(t_, s, input_);
  // forwardDynamics without H, C, D, K: Eq. 13's acceleration, then Eq. 7-10 and Eq. 38
  const Vec6& acceleration = forwardAccelerationMatrixFree(model_, data_, s, input_);
  computeArmMotions(model_, data_, s, input_);
  computeGraspWrenches(model_, data_, s, acceleration);
  h.resize(model_.arms.size());
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = data_.arms[i].grasp_wrench;
}

}  // namespace coop::sim
