// The plants the controller closes its loop around: the reduced model (Eq. 13 integrated with
// Boost.Odeint) and the Simbody closed-chain reference. Both take their inputs from one
// coop::InputFunction, evaluated at every derivative evaluation, and treat each advanceTo
// boundary as a possible jump of the inputs (zero-order-held controller output).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "coop/model/cooperative.hpp"
#include "coop/reference/reference_simulator.hpp"

namespace coop::sim {

/// Which plant the closed loop integrates.
enum class PlantKind {
  Reduced,   ///< the reduced model, Eq. 13 (ReducedPlant)
  Reference  ///< the Simbody closed-chain reference (coop::ReferenceSimulator)
};

/// "reduced" / "reference".
const char* plantName(PlantKind kind);

/// A plant: the object and the arms' impedance-controlled end effectors, integrated in time
/// under inputs (CooperativeInput) from an InputFunction evaluated at every derivative
/// evaluation.
class Plant {
 public:
  virtual ~Plant() = default;
  /// Which plant this is.
  virtual PlantKind kind() const = 0;
  /// The inputs as a function of (t, object state); may be replaced between advanceTo calls.
  virtual void setInputFunction(InputFunction inputs) = 0;
  /// Starts at t0 with the object at `state` (needs the input function).
  virtual void initialize(double t0, const ObjectState& state) = 0;
  /// Integrates to t >= the current time. Throws std::runtime_error when it cannot.
  virtual void advanceTo(double t) = 0;
  /// The current time [s].
  virtual double time() const = 0;
  /// The object's current pose and twist (world, at the COM).
  virtual ObjectState objectState() const = 0;
  /// Weld constraint error (m / rad, and their rates); 0 for the reduced model, whose grasp is
  /// exact by construction.
  virtual double constraintError() const = 0;
  /// The grasp wrenches h_i (world, about the grasp points) at the current state and inputs.
  virtual void graspWrenches(std::vector<Vec6>& h) = 0;
};

/// Error-controlled Runge-Kutta pairs of the reduced plant (all Boost.Odeint controlled
/// steppers; order of the solution (order of the error estimate), derivative evaluations per
/// step when every advanceTo interval starts afresh):
///  - Dopri5: Dormand-Prince 5(4), FSAL, 7 (1 + 6) per step;
///  - CashKarp54: Cash-Karp 5(4), 6 per step;
///  - BogackiShampine32: Bogacki-Shampine 3(2) (odeint's generic error stepper with its
///    tableau), 4 per step;
///  - ShuOsher32: Shu-Osher's SSPRK3 with the second-order y + h k3 embedded, 3(2), 3 per
///    step.
enum class ReducedStepper { Dopri5, CashKarp54, BogackiShampine32, ShuOsher32 };

/// "dopri5" / "cash_karp54" / "bogacki_shampine32" / "shu_osher32".
const char* stepperName(ReducedStepper stepper);

/// Integrator settings of the reduced plant.
struct ReducedPlantOptions {
  double absolute_tolerance = 1e-10;  ///< odeint's absolute error tolerance per state entry (> 0)
  double relative_tolerance = 1e-10;  ///< odeint's relative error tolerance per state entry (> 0)
  double initial_step = 1e-4;         ///< first trial step [s]; later periods reuse the last one
  ReducedStepper stepper = ReducedStepper::Dopri5;  ///< the Runge-Kutta pair
};

/// Eq. 13 (coop::forwardAccelerationMatrixFree) integrated with an error-controlled Boost.Odeint
/// Runge-Kutta pair (ReducedStepper) over each advanceTo interval; state [p, q(w,x,y,z), v, w]
/// (13), qdot = 1/2 [0; w] (x) q, the quaternion renormalized at the end of each interval.
/// No heap allocation while integrating.
class ReducedPlant final : public Plant {
 public:
  /// Copies the model. Throws std::invalid_argument when a tolerance or the initial step is
  /// not positive.
  /// @pre `model` was validated by makeCooperativeModel.
  ReducedPlant(const CooperativeModel& model, const ReducedPlantOptions& options);
  ~ReducedPlant() override;

  PlantKind kind() const override { return PlantKind::Reduced; }
  void setInputFunction(InputFunction inputs) override;
  void initialize(double t0, const ObjectState& state) override;
  void advanceTo(double t) override;
  double time() const override { return t_; }
  ObjectState objectState() const override;
  double constraintError() const override { return 0.0; }
  void graspWrenches(std::vector<Vec6>& h) override;

  /// Derivative evaluations since initialize (a cost measure).
  long evaluations() const { return evaluations_; }

  /// The integrator's state [p_o (3, world), q_o (w, x, y, z), v_o, w_o (3 each, world)].
  using StateVector = std::array<double, 13>;
  /// d/dt of the state at (t, x): calls the input function and forwardAccelerationMatrixFree.
  void derivative(const StateVector& x, StateVector& dxdt, double t);

 private:
  CooperativeModel model_;
  ReducedPlantOptions options_;
  CooperativeData data_;
  CooperativeInput input_;
  InputFunction inputs_;
  StateVector x_{};
  ObjectState stage_state_;  ///< derivative()'s object state (preallocated)
  double t_ = 0.0;
  double dt_ = 0.0;
  long evaluations_ = 0;
  struct Stepper;
  std::unique_ptr<Stepper> stepper_;
};

/// Integrator settings of the reference plant (passed to coop::ReferenceSimulator).
struct ReferencePlantOptions {
  double accuracy = 1e-10;              ///< Simbody setAccuracy: relative local error per step
  double constraint_tolerance = 1e-12;  ///< Simbody setConstraintTolerance (projection target)
  ReferenceIntegrator integrator = ReferenceIntegrator::RungeKuttaMerson;  ///< Simbody integrator
  bool project_every_step = true;  ///< false: project only when the weld error needs it
  /// mobilizers: arms 2..N on Weld mobilizers, arm 1 welded by a constraint (ReferenceGraspJoints)
  ReferenceGraspJoints grasp_joints = ReferenceGraspJoints::Constraints;
};

/// A plant of the given kind.
std::unique_ptr<Plant> makePlant(PlantKind kind, const CooperativeModel& model,
                                 const ReducedPlantOptions& reduced,
                                 const ReferencePlantOptions& reference);

}  // namespace coop::sim
