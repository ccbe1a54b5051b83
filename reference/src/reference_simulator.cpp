#include "coop/reference/reference_simulator.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "closed_chain_system.hpp"

namespace coop {

using reference_detail::ClosedChainSystem;

namespace {

/// Stops an advanceTo that would hang (an ill-conditioned or too stiff system, e.g. an object
/// inertia of 1e-300): more integrator step attempts than this in one call. The paper case
/// takes 1-2 per 1 ms control period.
constexpr int kMaxStepAttemptsPerCall = 2000;

void checkOptions(const ReferenceIntegratorOptions& o) {
  if (!(std::isfinite(o.accuracy) && o.accuracy > 0.0 && o.accuracy < 1.0))
    throw ReferenceSetupError("simulation.reference.accuracy", "must be in (0, 1)");
  if (!(std::isfinite(o.constraint_tolerance) && o.constraint_tolerance > 0.0))
    throw ReferenceSetupError("simulation.reference.constraint_tolerance", "must be positive");
  if (!(std::isfinite(o.maximum_step) && o.maximum_step >= 0.0))
    throw ReferenceSetupError("simulation.reference.maximum_step",
                              "must be >= 0 (0 leaves it unlimited)");
}

/// A library's message (Simbody's span several lines) on one line, runs of blanks as one.
std::string oneLine(const std::string& text) {
  std::string line;
  for (char c : text) {
    const bool blank = c == ' ' || c == '\n' || c == '\r' || c == '\t';
    if (!blank)
      line += c;
    else if (!line.empty() && line.back() != ' ')
      line += ' ';
  }
  if (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

std::unique_ptr<SimTK::Integrator> makeIntegrator(ReferenceIntegrator kind,
                                                  const SimTK::MultibodySystem& system) {
  switch (kind) {
    case ReferenceIntegrator::RungeKutta3:
      return std::make_unique<SimTK::RungeKutta3Integrator>(system);
    case ReferenceIntegrator::RungeKuttaFeldberg:
      return std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
    case ReferenceIntegrator::RungeKuttaMerson:
      break;
  }
  return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
}

}  // namespace

const char* integratorName(ReferenceIntegrator integrator) {
  switch (integrator) {
    case ReferenceIntegrator::RungeKutta3:
      return "runge_kutta_3";
    case ReferenceIntegrator::RungeKuttaFeldberg:
      return "runge_kutta_feldberg";
    case ReferenceIntegrator::RungeKuttaMerson:
      break;
  }
  return "runge_kutta_merson";
}

struct ReferenceSimulator::Impl {
  Impl(const CooperativeModel& model, const ReferenceIntegratorOptions& o)
      : plant(model, o.grasp_joints),
        integrator_owner(makeIntegrator(o.integrator, plant.system())),
        integrator(*integrator_owner),
        options(o) {
    integrator.setAccuracy(o.accuracy);
    integrator.setConstraintTolerance(o.constraint_tolerance);
    integrator.setProjectEveryStep(o.project_every_step);
    integrator.setUseInfinityNorm(o.use_infinity_norm);
    // Exact states at every advanceTo target: each call ends on a step boundary.
    integrator.setAllowInterpolation(false);
    integrator.setReturnEveryInternalStep(true);  // advanceTo counts the steps
    if (o.maximum_step > 0.0) integrator.setMaximumStepSize(o.maximum_step);
  }

  const SimTK::State& state() const {
    if (!initialized)
      throw std::logic_error("ReferenceSimulator: call initialize() before using the state");
    return integrator.getState();
  }

  ClosedChainSystem plant;
  std::unique_ptr<SimTK::Integrator> integrator_owner;
  SimTK::Integrator& integrator;
  ReferenceIntegratorOptions options;
  bool initialized = false;
};

ReferenceSimulator::ReferenceSimulator(const CooperativeModel& model,
                                       const ReferenceIntegratorOptions& options) {
  checkOptions(options);
  impl_ = std::make_unique<Impl>(model, options);
}
ReferenceSimulator::~ReferenceSimulator() = default;
ReferenceSimulator::ReferenceSimulator(ReferenceSimulator&&) noexcept = default;
ReferenceSimulator& ReferenceSimulator::operator=(ReferenceSimulator&&) noexcept = default;

const CooperativeModel& ReferenceSimulator::model() const {
  return impl_->plant.model();
}
const ReferenceIntegratorOptions& ReferenceSimulator::options() const {
  return impl_->options;
}

void ReferenceSimulator::setInputFunction(InputFunction inputs) {
  if (!inputs) throw std::invalid_argument("ReferenceSimulator: empty input function");
  impl_->plant.setInputFunction(std::move(inputs));
  // The forces computed so far belong to the old inputs.
  if (impl_->initialized)
    impl_->integrator.updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

void ReferenceSimulator::initialize(double t0, const ObjectState& state) {
  if (!std::isfinite(t0)) throw std::invalid_argument("ReferenceSimulator: t0 not finite");
  if (!impl_->plant.hasInputs())
    throw std::logic_error("ReferenceSimulator: call setInputFunction() before initialize()");
  SimTK::State s = impl_->plant.defaultState();
  s.setTime(t0);
  impl_->plant.placeBodies(s, state);
  try {
    impl_->plant.system().realize(s, SimTK::Stage::Position);
    impl_->plant.system().project(s, impl_->options.constraint_tolerance);
    impl_->integrator.initialize(s);
  } catch (const SimTK::Exception::Base& e) {
    throw ReferenceSetupError("simulation.reference",
                              "Simbody cannot start the reference plant at the initial state "
                              "with these settings: " +
                                  oneLine(e.what()));
  }
  impl_->initialized = true;
}

void ReferenceSimulator::advanceTo(double t) {
  if (!impl_->initialized)
    throw std::logic_error("ReferenceSimulator: call initialize() before advanceTo()");
  SimTK::Integrator& integ = impl_->integrator;
  const double t_now = integ.getTime();
  if (!(t >= t_now)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "ReferenceSimulator: advanceTo(" << t << ") is before the current time " << t_now;
    throw std::invalid_argument(msg.str());
  }
  if (t == t_now) return;
  // Each call boundary is a possible input discontinuity (zero-order hold): drop the forces
  // cached at the current state so the first step starts from derivatives of the new inputs.
  integ.updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  const int attempts_at_start = integ.getNumStepsAttempted();
  try {
    while (integ.getTime() < t) {
      const SimTK::Integrator::SuccessfulStepStatus status = integ.stepTo(t);
      if (status == SimTK::Integrator::EndOfSimulation)
        throw std::runtime_error("integrator reported the end of the simulation");
      if (integ.getNumStepsAttempted() - attempts_at_start > kMaxStepAttemptsPerCall) {
        std::ostringstream msg;
        msg.precision(17);
        msg << "more than " << kMaxStepAttemptsPerCall << " step attempts between t = " << t_now
            << " and " << t << " (last step " << integ.getPreviousStepSizeTaken()
            << " s): the system is too stiff or ill-conditioned for the reference plant";
        throw std::runtime_error(msg.str());
      }
    }
  } catch (const std::exception& e) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "ReferenceSimulator: integration failed at t = " << integ.getTime() << ": " << e.what();
    throw std::runtime_error(msg.str());
  }
  const SimTK::Vector& y = integ.getState().getY();
  for (int k = 0; k < y.size(); ++k)
    if (!std::isfinite(y[k])) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "ReferenceSimulator: state became non-finite at t = " << integ.getTime();
      throw std::runtime_error(msg.str());
    }
}

double ReferenceSimulator::getTime() const {
  return impl_->state().getTime();
}

ObjectState ReferenceSimulator::getObjectState() const {
  return impl_->plant.objectState(impl_->state());
}

ReferenceEvaluation ReferenceSimulator::evaluate() const {
  const SimTK::State& s = impl_->state();
  // The input function may return something else than when the state was last realized (a
  // zero-order hold written after advanceTo stopped): realize the forces again.
  s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  impl_->plant.system().realize(s, SimTK::Stage::Acceleration);
  ReferenceEvaluation out;
  impl_->plant.readEvaluation(s, out);
  return out;
}

ReferenceConstraintErrors ReferenceSimulator::getConstraintErrors() const {
  const SimTK::State& s = impl_->state();
  impl_->plant.system().realize(s, SimTK::Stage::Velocity);
  return impl_->plant.constraintErrors(s);
}

double ReferenceSimulator::getConstraintError() const {
  const ReferenceConstraintErrors e = getConstraintErrors();
  return std::max(e.position, e.velocity);
}

double ReferenceSimulator::getWeldPower() const {
  const SimTK::State& s = impl_->state();
  s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);  // as in evaluate()
  impl_->plant.system().realize(s, SimTK::Stage::Acceleration);
  return impl_->plant.weldPower(s);
}

double ReferenceSimulator::getTotalEnergy() const {
  return impl_->plant.totalEnergy(impl_->state());
}

ReferenceIntegratorStatistics ReferenceSimulator::getStatistics() const {
  const SimTK::Integrator& integ = impl_->integrator;
  ReferenceIntegratorStatistics st;
  st.steps_taken = integ.getNumStepsTaken();
  st.steps_attempted = integ.getNumStepsAttempted();
  st.projections = integ.getNumProjections();
  st.realizations = integ.getNumRealizations();
  st.error_test_failures = integ.getNumErrorTestFailures();
  return st;
}

}  // namespace coop
