// The Simbody reference (reference/) as a plant.
#include "coop/io/input_error.hpp"
#include "coop/reference/reference_simulator.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/simulation.hpp"

namespace coop::sim {

namespace {

class ReferencePlant final : public Plant {
 public:
  ReferencePlant(const CooperativeModel& model, const ReferencePlantOptions& options)
      : simulator_(model, makeOptions(options)) {}

  PlantKind kind() const override { return PlantKind::Reference; }
  void setInputFunction(InputFunction inputs) override {
    simulator_.setInputFunction(std::move(inputs));
  }
  void initialize(double t0, const ObjectState& state) override {
    simulator_.initialize(t0, state);
  }
  void advanceTo(double t) override { simulator_.advanceTo(t); }
  double time() const override { return simulator_.getTime(); }
  ObjectState objectState() const override { return simulator_.getObjectState(); }
  double constraintError() const override { return simulator_.getConstraintError(); }
  void graspWrenches(std::vector<Vec6>& h) override { h = simulator_.evaluate().grasp_wrenches; }

 private:
  static ReferenceIntegratorOptions makeOptions(const ReferencePlantOptions& o) {
    ReferenceIntegratorOptions r;
    r.accuracy = o.accuracy;
    r.constraint_tolerance = o.constraint_tolerance;
    r.integrator = o.integrator;
    r.project_every_step = o.project_every_step;
    r.grasp_joints = o.grasp_joints;
    return r;
  }
  ReferenceSimulator simulator_;
};

}  // namespace

std::unique_ptr<Plant> makePlant(PlantKind kind, const CooperativeModel& model,
                                 const ReducedPlantOptions& reduced,
                                 const ReferencePlantOptions& reference) {
  if (kind == PlantKind::Reduced) return std::make_unique<ReducedPlant>(model, reduced);
  return std::make_unique<ReferencePlant>(model, reference);
}

std::unique_ptr<Plant> makeScenarioPlant(PlantKind kind, const ClosedLoopScenario& scenario,
                                         const std::string& file) {
  try {
    std::unique_ptr<Plant> plant =
        makePlant(kind, scenario.model, scenario.simulation.reduced, scenario.simulation.reference);
    plant->setInputFunction([](double, const ObjectState&, CooperativeInput&) {});
    plant->initialize(scenario.simulation.start_time, scenario.simulation.initial_state);
    return plant;
  } catch (const ReferenceSetupError& e) {
    throw io::InputError(file, e.key(), e.reason());
  }
}

}  // namespace coop::sim
