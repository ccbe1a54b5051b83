// The closed loop of Fig. 4 on either plant: controller at a fixed rate with zero-order hold,
// task supervisor (control::TaskSupervisor), a contact model acting inside the integration
// (control::ContactModel), sensor and object noise, and the metrics the paper's Figures 7-14
// show (design §5-7). ClosedLoop is the loop itself (one step() per control period, observers
// for recording and metrics); runClosedLoop runs it to the end.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coop/control/controller.hpp"
#include "coop/control/environment.hpp"
#include "coop/control/task.hpp"
#include "coop/sim/plant.hpp"

namespace coop::sim {

/// Band-limited white noise of design §6.
struct NoiseParameters {
  bool enabled = true;
  std::uint64_t seed = 1;
  double sample_time = 0.1;                      ///< Ts [s]
  Vec6 sensor_power = Vec6::Constant(0.2);       ///< on each channel of the F/T sensor (h_e)
  Vec6 disturbance_power = Vec6::Constant(1.0);  ///< on each component of h~_o
};

struct SimulationParameters {
  double start_time = 0.0;     ///< t0 [s]
  double duration = 200.0;     ///< [s]
  double output_rate = 100.0;  ///< trajectory.csv rows per second [Hz]
  ObjectState initial_state;   ///< object COM pose and twist at t0
  ReducedPlantOptions reduced;
  ReferencePlantOptions reference;
  double constraint_tolerance = 1e-6;  ///< a larger weld error stops the run (diverged)
};

/// The claims of design §7 the summary checks (noise off).
struct AcceptanceParameters {
  double settling_band = 0.02;    ///< fraction of the depth step
  double settling_time = 1.5;     ///< [s]
  double overshoot = 0.005;       ///< fraction of the depth step
  double force_window = 1.0;      ///< [s] after a switch before the force error is judged
  double force_tolerance = 0.02;  ///< fraction of |F|
  double path_tolerance = 0.01;   ///< [m] on the raster's extents and steps, a waypoint path
};

/// `task.type`.
enum class TaskType { Raster, Waypoints };
/// `environment.type`.
enum class ContactType { Peeling, SpringDamper };

struct ClosedLoopScenario {
  CooperativeModel model;  ///< the plant (and the controller's model unless controller_model)
  /// What the controller believes (object, tool, grasps, arms); absent: `model`.
  std::optional<CooperativeModel> controller_model;
  control::ControllerParameters controller;
  ContactType environment_type = ContactType::Peeling;
  /// The surface {C} (every contact type) and the peeling coefficients (ContactType::Peeling).
  control::PeelingEnvironmentParameters environment;
  control::SpringDamperParameters spring_damper;  ///< ContactType::SpringDamper
  TaskType task_type = TaskType::Raster;
  control::RasterTaskParameters task;         ///< TaskType::Raster
  control::WaypointTaskParameters waypoints;  ///< TaskType::Waypoints
  NoiseParameters noise;
  SimulationParameters simulation;
  AcceptanceParameters acceptance;

  /// The controller's model: controller_model, or the plant's.
  const CooperativeModel& controllerModel() const {
    return controller_model ? *controller_model : model;
  }
};

/// The plant of `kind` for `scenario` (read from `file`), started once at the scenario's
/// initial state (simulation.start_time, simulation.initial_state) with zero inputs: what the
/// plant cannot represent or start (coop::ReferenceSetupError: a non-physical inertia, a
/// setting or an initial state Simbody refuses) is an io::InputError naming `file`, the key and
/// the reason, thrown before anything runs or is written. runClosedLoop starts it again.
std::unique_ptr<Plant> makeScenarioPlant(PlantKind kind, const ClosedLoopScenario& scenario,
                                         const std::string& file);

const char* taskTypeName(TaskType type);
const char* contactTypeName(ContactType type);

/// The scenario's contact model (surface {C} of `environment.surface`).
std::unique_ptr<control::ContactModel> makeContactModel(const ClosedLoopScenario& scenario);

/// The scenario's task supervisor, started at t0 with the tool's initial pose in {C}.
std::unique_ptr<control::TaskSupervisor> makeTaskSupervisor(const ClosedLoopScenario& scenario,
                                                            double t0, const Pose& tool0_C);

/// One row of the trajectory (world components unless named _C).
struct TrajectorySample {
  double t = 0.0;
  Vec3 tool_position = Vec3::Zero();             ///< p_t [m]
  Vec3 tool_orientation_error_C = Vec3::Zero();  ///< e(q_t, q_t^d) in {C} [rad]
  Vec6 tool_wrench = Vec6::Zero();               ///< true h_e [N, N m]
  Vec6 measured_wrench = Vec6::Zero();           ///< sensor reading of h_e (with noise)
  Vec6 reference_wrench = Vec6::Zero();          ///< h_t^d [N, N m]
  Vec3 reference_position = Vec3::Zero();        ///< p_t^d (only y is regulated) [m]
  Pose object;                                   ///< object COM pose
  double internal_commanded = 0.0;               ///< |(I - G^+ G) h^d| [N, N m]
  double internal_measured = 0.0;                ///< |(I - G^+ G) h| of the plant's grasp wrenches
  double constraint_error = 0.0;                 ///< plant weld error
  int phase = 0;                                 ///< TaskSupervisor::phaseCode
  int leg = 0;                                   ///< 0 plunge / first segment, then 1, 2, ...
  // The same in {C}:
  Vec3 tool_position_C = Vec3::Zero();       ///< ^C p_t [m]
  Vec6 tool_twist_C = Vec6::Zero();          ///< ^C [v_t; w_t] [m/s, rad/s]
  Vec6 tool_wrench_C = Vec6::Zero();         ///< true ^C h_e
  Vec6 measured_wrench_C = Vec6::Zero();     ///< sensor reading in {C}
  Vec6 reference_wrench_C = Vec6::Zero();    ///< ^C h_t^d
  Vec3 reference_position_C = Vec3::Zero();  ///< ^C p_t^d [m]
  Vec3 reference_velocity_C = Vec3::Zero();  ///< ^C v_t^d [m/s]
  int force_axes = 0;  ///< the selection S as bits (x = 1, y = 2, ... rz = 32)
};

/// Force tracking over one leg (between two reference switches).
struct LegMetrics {
  int index = 0;
  std::string phase;
  double start = 0.0, end = 0.0;                ///< [s]
  double reference_x = 0.0, reference_z = 0.0;  ///< h_t^d in {C} [N]
  int samples = 0;                              ///< control steps in the judged window
  double max_error_x = 0.0, max_error_z = 0.0;  ///< max |h_e - h_t^d| in the window [N]
  double rms_error_x = 0.0, rms_error_z = 0.0;
  double z_mean = 0.0;  ///< mean ^C z of the tool over the leg [m]
  // Task-independent, in {C}:
  Vec6 reference = Vec6::Zero();        ///< ^C h_t^d at the leg's start
  control::AxisSelection force_axes{};  ///< the selection over the leg
  double max_force_error = 0.0;         ///< max |h_e - h_t^d| over the force axes, window [N|N m]
  double max_position_error = 0.0;      ///< max |p - p^d| over translational position axes [m]
  double position_settling_time = 0.0;  ///< [s] after the leg's start until the position error
                                        ///< stays within acceptance.path_tolerance
};

struct RunMetrics {
  double depth_step = 0.0;                  ///< |y^d - y_0| in {C} [m]
  double y_settling_time = -1.0;            ///< [s] after t0 (2 % band), -1 if not settled
  double y_overshoot = 0.0;                 ///< fraction of the depth step, during the plunge
  double y_max_error_after_settling = 0.0;  ///< [m], the whole run after settling
  std::vector<LegMetrics> legs;
  double x_min = 0.0, x_max = 0.0, z_min = 0.0, z_max = 0.0;  ///< ^C path after the plunge
  double rms_y_error = 0.0;                                   ///< after the plunge [m]
  double rms_force_error_x = 0.0, rms_force_error_z = 0.0;    ///< over the judged windows [N]
  double rms_orientation_error = 0.0;                         ///< |e| over the run [rad]
  double max_internal_commanded = 0.0, max_internal_measured = 0.0;  ///< over output rows
  double max_constraint_error = 0.0;
  double max_path_error = 0.0;  ///< max over the legs' max_position_error [m]
  long control_steps = 0;
};

struct RunOptions {
  double duration = -1.0;  ///< < 0: the scenario's
  bool noise = true;       ///< false removes sensor and object noise
  std::uint64_t seed = 1;
  /// Called at most ~10 times a second of wall time with the simulated time (progress line).
  std::function<void(double t, double duration)> progress;
  /// Called at every control step with the step's sample (before the plant advances). The
  /// internal wrenches are only filled on output rows.
  std::function<void(const TrajectorySample&)> on_step;
};

struct RunResult {
  bool complete = false;
  std::string failure;  ///< why the run stopped early (empty when complete)
  double end_time = 0.0;
  std::vector<TrajectorySample> samples;  ///< at the output rate
  RunMetrics metrics;
  PlantKind plant = PlantKind::Reduced;
  std::uint64_t seed = 0;
  bool noise = false;
  double duration = 0.0;
  double wall_seconds = 0.0;
};

/// Checks the scenario's own parameters; throws std::invalid_argument naming the key.
void validate(const ClosedLoopScenario& scenario);

/// What one control period computed, once, for the observers (world unless named _C).
struct StepView {
  long k = 0;  ///< control step index
  double t = 0.0;
  const ObjectState* state = nullptr;             ///< the plant's object state at t
  Vec3 p_Wt = Vec3::Zero(), v_Wt = Vec3::Zero();  ///< the tool point (plant model)
  Motion tool_C;  ///< the tool's pose and twist in {C} (plant model)
  Vec6 h_e = Vec6::Zero(), h_e_measured = Vec6::Zero(), h_e_C = Vec6::Zero();
  const control::TaskSupervisor* task = nullptr;
  bool event = false;  ///< a switch at this step (and at k = 0)
  const control::ControllerOutput* out = nullptr;
  double constraint_error = 0.0;
};

/// Sees every control step of a ClosedLoop (recording, metrics).
class ClosedLoopObserver {
 public:
  virtual ~ClosedLoopObserver() = default;
  virtual void onStep(const StepView& step) = 0;
};

/// The closed loop: the controller (on the scenario's controllerModel()), the task supervisor
/// and the contact model around `plant`. The constructor binds the plant's inputs (held
/// controller output, held object disturbance, the contact model evaluated inside the
/// integration) and initializes the plant at t0 with the scenario's initial state. Each step()
/// is one control period: sense (tool kinematics once), supervise, control, hand the StepView
/// to the observers, advance the plant to the next period.
class ClosedLoop {
 public:
  ClosedLoop(const ClosedLoopScenario& scenario, Plant& plant, const RunOptions& options);
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  void addObserver(ClosedLoopObserver& observer) { observers_.push_back(&observer); }
  /// One control period. False once the run is over (complete, or stopped with failure()).
  bool step();
  bool complete() const { return complete_; }
  const std::string& failure() const { return failure_; }
  double time() const { return t_; }  ///< of the last completed control step
  long steps() const { return steps_; }
  double period() const { return dt_; }
  const control::TaskSupervisor& task() const { return *task_; }
  const control::CentralizedController& controller() const { return controller_; }

 private:
  const ClosedLoopScenario& s_;
  Plant& plant_;
  bool noise_;
  control::CentralizedController controller_;
  std::unique_ptr<control::ContactModel> contact_;
  std::unique_ptr<control::TaskSupervisor> task_;
  struct Noise;
  std::unique_ptr<Noise> noise_sources_;
  Vec6 held_disturbance_ = Vec6::Zero();
  Mat3 R_WC_;
  double t0_, dt_, t_ = 0.0;
  long k_ = 0, steps_ = 0;
  ObjectState state_;
  double constraint_error_ = 0.0;
  bool complete_ = false, stopped_ = false;
  std::string failure_;
  std::vector<ClosedLoopObserver*> observers_;
};

/// Runs the closed loop on `plant` (which is initialized here) to the end: a ClosedLoop with
/// the recorder and the metrics as observers. Divergence (plant failure, non-finite state,
/// constraint error above tolerance) ends the run with complete = false and what was recorded
/// so far.
RunResult runClosedLoop(const ClosedLoopScenario& scenario, Plant& plant,
                        const RunOptions& options);

/// Traps a scenario may fall into, one line each (the run goes on): the tool starting outside
/// the material side of {C} (^C y < 0), a task orientation more than 30 degrees from the
/// tool's initial orientation, a force axis whose reference is zero throughout the task.
std::vector<std::string> sanityWarnings(const ClosedLoopScenario& scenario);

/// One acceptance check of design §7.
struct AcceptanceCheck {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  bool pass = false;
  std::string description;
};

/// The checks of design §7 (meaningful with noise off).
std::vector<AcceptanceCheck> acceptanceChecks(const ClosedLoopScenario& scenario,
                                              const RunResult& result);

}  // namespace coop::sim
