// Time integration of the closed-chain reference (see reference_model.hpp for the system):
// one of Simbody's error-controlled explicit Runge-Kutta integrators (Merson by default) with
// projection onto the weld constraints, driven by a coop::InputFunction that is evaluated at
// every force evaluation.
#pragma once

#include <memory>

#include "coop/model/cooperative.hpp"
#include "coop/reference/reference_model.hpp"

namespace coop {

/// Simbody's error-controlled explicit Runge-Kutta integrators (order, forward-dynamics
/// evaluations per step; none reuses the last stage, so an advanceTo boundary costs no extra
/// evaluation):
///  - RungeKuttaMerson: 4th order, 5 per step; long steps where the inputs are smooth;
///  - RungeKutta3: 3rd order (Butcher) with a 2nd-order error estimate, 3 per step; cheapest
///    when an advanceTo interval (a control period) bounds the step anyway;
///  - RungeKuttaFeldberg: 5th order, 6 per step.
enum class ReferenceIntegrator { RungeKuttaMerson, RungeKutta3, RungeKuttaFeldberg };

/// "runge_kutta_merson" / "runge_kutta_3" / "runge_kutta_feldberg".
const char* integratorName(ReferenceIntegrator integrator);

/// Integrator settings, set from outside.
struct ReferenceIntegratorOptions {
  ReferenceIntegrator integrator = ReferenceIntegrator::RungeKuttaMerson;  ///< Simbody integrator
  double accuracy = 1e-9;               ///< Simbody setAccuracy: relative local error per step
  double constraint_tolerance = 1e-10;  ///< Simbody setConstraintTolerance (projection target)
  double maximum_step = 0.0;            ///< largest internal step [s]; 0 leaves it unlimited
  /// setProjectEveryStep. When false, Simbody projects a step's end state only when its weld
  /// error exceeds constraint_tolerance (the error stays within it either way).
  bool project_every_step = true;
  bool use_infinity_norm = true;  ///< max-abs norms for the error and constraint tests
  /// The system's topology rather than an integrator setting, carried here with the other
  /// simulation.reference keys: how the EE bodies are joined to the object.
  ReferenceGraspJoints grasp_joints = ReferenceGraspJoints::Constraints;
};

/// Integrator counters since initialize().
struct ReferenceIntegratorStatistics {
  long steps_taken = 0;          ///< integrator steps accepted
  long steps_attempted = 0;      ///< integrator steps tried (accepted and rejected)
  long projections = 0;          ///< projections onto the weld constraint manifold
  long realizations = 0;         ///< Simbody realizations (derivative evaluations)
  long error_test_failures = 0;  ///< steps rejected by the local error test
};

/// Integrates the reference plant. Inputs come from the InputFunction, evaluated at every
/// derivative evaluation with the current time and object state. Each advanceTo call ends
/// exactly at its target time (no interpolation) and the next call restarts the step from the
/// state reached, with the derivatives re-evaluated: inputs may therefore jump between calls
/// (a zero-order-held controller output) without spoiling the error control.
class ReferenceSimulator {
 public:
  /// Builds the Simbody closed chain for `model` (object, N EE bodies, N welds as
  /// options.grasp_joints says, the impedance forces of Eq. 7) and its integrator. Throws
  /// ReferenceSetupError for a non-physical inertia or an invalid option.
  /// @pre `model` was validated by makeCooperativeModel.
  ReferenceSimulator(const CooperativeModel& model,
                     const ReferenceIntegratorOptions& options = ReferenceIntegratorOptions());
  ~ReferenceSimulator();
  /// Moves the Simbody system (the source is left empty).
  ReferenceSimulator(ReferenceSimulator&&) noexcept;
  /// Moves the Simbody system (the source is left empty).
  ReferenceSimulator& operator=(ReferenceSimulator&&) noexcept;
  ReferenceSimulator(const ReferenceSimulator&) = delete;
  ReferenceSimulator& operator=(const ReferenceSimulator&) = delete;

  /// The model the system was built from (a copy).
  const CooperativeModel& model() const;
  /// The integrator options it was built with.
  const ReferenceIntegratorOptions& options() const;

  /// The inputs as a function of (t, object state). May be replaced between advanceTo calls.
  void setInputFunction(InputFunction inputs);
  /// Starts at time t0 with the object at `state` and every EE body on its weld (Eq. 8-9).
  /// Needs an input function. Throws std::invalid_argument for a bad state, ReferenceSetupError
  /// when Simbody cannot start from it (projection onto the welds or the integrator's start).
  void initialize(double t0, const ObjectState& state);
  /// Integrates to time t (t >= getTime()). Throws std::runtime_error when the integrator
  /// fails or the state becomes non-finite, std::logic_error before initialize().
  void advanceTo(double t);

  /// The current time t [s].
  double getTime() const;
  /// Object pose (quaternion as integrated by Simbody, normalized) and COM twist.
  ObjectState getObjectState() const;
  /// Forward dynamics at the current state, with the inputs the input function returns now
  /// (called again: it may have changed since the integrator last realized the state).
  ReferenceEvaluation evaluate() const;
  /// max(position, velocity) weld constraint error at the current state.
  double getConstraintError() const;
  /// The weld constraint errors at the current state, position and velocity apart.
  ReferenceConstraintErrors getConstraintErrors() const;
  /// Total power of the weld constraint forces at the current state (inputs as evaluate()).
  double getWeldPower() const;
  /// Kinetic energy of all bodies + gravity potential of the object (-m_o g . p_o) + the arm
  /// springs' potentials 1/2 dp^T k_i dp + 4 kappa_i (1 - |eta_e|) about the current desired
  /// poses. Throws std::logic_error when a rot_stiffness is not isotropic (no potential).
  double getTotalEnergy() const;
  /// Integrator counters since initialize().
  ReferenceIntegratorStatistics getStatistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coop
