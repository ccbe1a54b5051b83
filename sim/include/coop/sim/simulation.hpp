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
#include "coop/control/trajectory_task.hpp"
#include "coop/sim/plant.hpp"

namespace coop::sim {

/// Band-limited white noise of design §6.
struct NoiseParameters {
  bool enabled = true;       ///< false: no sensor or object noise whatever RunOptions::noise says
  std::uint64_t seed = 1;    ///< the scenario's seed (callers pass it as RunOptions::seed)
  double sample_time = 0.1;  ///< Ts [s]
  Vec6 sensor_power = Vec6::Constant(0.2);       ///< on each channel of the F/T sensor (h_e)
  Vec6 disturbance_power = Vec6::Constant(1.0);  ///< on each component of h~_o
};

/// The scenario's `simulation` section: time span, output rate, initial state, integrators.
struct SimulationParameters {
  double start_time = 0.0;             ///< t0 [s]
  double duration = 200.0;             ///< [s]
  double output_rate = 100.0;          ///< trajectory.csv rows per second [Hz]
  ObjectState initial_state;           ///< object COM pose and twist at t0
  ReducedPlantOptions reduced;         ///< the reduced plant's integrator
  ReferencePlantOptions reference;     ///< the reference plant's integrator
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
enum class TaskType {
  Raster,     ///< control::RasterTaskSupervisor
  Waypoints,  ///< control::WaypointTaskSupervisor
  Trajectory  ///< control::TrajectoryTaskSupervisor (a CSV of references)
};
/// `environment.type`.
enum class ContactType {
  Peeling,       ///< control::PeelingEnvironment (Eq. 36)
  SpringDamper,  ///< control::SpringDamperContact
  None           ///< no contact (free motion)
};

/// Everything a closed-loop run needs: the plant's model, the controller, the contact model,
/// the task, noise, simulation and acceptance parameters (a scenario file's sections).
struct ClosedLoopScenario {
  CooperativeModel model;  ///< the plant (and the controller's model unless controller_model)
  /// What the controller believes (object, tool, grasps, arms); absent: `model`.
  std::optional<CooperativeModel> controller_model;
  control::ControllerParameters controller;             ///< rate, HIC gains, {C}, load sharing
  ContactType environment_type = ContactType::Peeling;  ///< which contact model
  /// The surface {C} (every contact type) and the peeling coefficients (ContactType::Peeling).
  control::PeelingEnvironmentParameters environment;
  control::SpringDamperParameters spring_damper;  ///< ContactType::SpringDamper
  TaskType task_type = TaskType::Raster;          ///< which task supervisor
  control::RasterTaskParameters task;             ///< TaskType::Raster
  control::WaypointTaskParameters waypoints;      ///< TaskType::Waypoints
  control::TrajectoryTaskParameters trajectory;   ///< TaskType::Trajectory
  std::string trajectory_file;      ///< TaskType::Trajectory: the CSV file's path (as resolved)
  NoiseParameters noise;            ///< sensor and object noise
  SimulationParameters simulation;  ///< time span, initial state, integrators
  AcceptanceParameters acceptance;  ///< the limits of acceptanceChecks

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

/// "raster" / "waypoints" (the scenario's `task.type`).
const char* taskTypeName(TaskType type);
/// "peeling" / "spring_damper" (the scenario's `environment.type`).
const char* contactTypeName(ContactType type);

/// The scenario's contact model (surface {C} of `environment.surface`).
std::unique_ptr<control::ContactModel> makeContactModel(const ClosedLoopScenario& scenario);

/// The scenario's task supervisor, started at t0 with the tool's initial pose in {C}.
std::unique_ptr<control::TaskSupervisor> makeTaskSupervisor(const ClosedLoopScenario& scenario,
                                                            double t0, const Pose& tool0_C);

/// One row of the trajectory (world components unless named _C).
struct TrajectorySample {
  double t = 0.0;                                ///< t_k [s]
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
  Vec6 object_wrench_commanded = Vec6::Zero();   ///< h_o^t (Eq. 22), about the COM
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

/// One arm on one output row (world components).
struct ArmSample {
  Vec6 commanded_wrench = Vec6::Zero();  ///< h_i^d (Eq. 23), about grasp point i
  Vec6 wrench = Vec6::Zero();            ///< h_i of the plant (Plant::graspWrenches)
  Pose end_effector;                     ///< x_WO composed with the grasp ^O x_i (plant model)
};

/// Force tracking over one leg (between two reference switches).
/// The force legs' x and z figures are in {C}; the judged window starts
/// acceptance.force_window after the leg's start.
struct LegMetrics {
  int index = 0;             ///< TaskSupervisor::legIndex of the leg
  std::string phase;         ///< TaskSupervisor::legName of the leg
  double start = 0.0;        ///< time of the leg's first control step [s]
  double end = 0.0;          ///< time of its last control step plus one period [s]
  double reference_x = 0.0;  ///< ^C h_t^d on x at the leg's start [N]
  double reference_z = 0.0;  ///< ^C h_t^d on z at the leg's start [N]
  int samples = 0;           ///< control steps in the judged window
  double max_error_x = 0.0;  ///< max |h_e - h_t^d| on ^C x in the window [N]
  double max_error_z = 0.0;  ///< max |h_e - h_t^d| on ^C z in the window [N]
  double rms_error_x = 0.0;  ///< RMS of h_e - h_t^d on ^C x in the window [N]
  double rms_error_z = 0.0;  ///< RMS of h_e - h_t^d on ^C z in the window [N]
  double z_mean = 0.0;       ///< mean ^C z of the tool over the leg [m]
  // Task-independent, in {C}:
  Vec6 reference = Vec6::Zero();        ///< ^C h_t^d at the leg's start
  control::AxisSelection force_axes{};  ///< the selection over the leg
  double max_force_error = 0.0;         ///< max |h_e - h_t^d| over the force axes, window [N|N m]
  double max_position_error = 0.0;      ///< max |p - p^d| over translational position axes [m]
  double position_settling_time = 0.0;  ///< [s] after the leg's start until the position error
                                        ///< stays within acceptance.path_tolerance
  /// How the leg ended (TaskSupervisor::legEnd; Running: the run stopped first).
  control::LegEnd ended_by = control::LegEnd::Running;
};

/// What a run achieved, from every control step (design §7). The depth figures are the
/// raster's (zero or -1 for a waypoint task, whose path extents cover the whole run).
struct RunMetrics {
  double depth_step = 0.0;        ///< |y^d - y_0| in {C} [m]
  double y_settling_time = -1.0;  ///< [s] after t0 (acceptance.settling_band), -1 if not settled
  double y_overshoot = 0.0;       ///< fraction of the depth step, during the plunge
  double y_max_error_after_settling = 0.0;  ///< [m], the whole run after settling
  std::vector<LegMetrics> legs;             ///< one per leg / segment, in order
  double x_min = 0.0;                       ///< smallest ^C x of the tool after the plunge [m]
  double x_max = 0.0;                       ///< largest ^C x of the tool after the plunge [m]
  double z_min = 0.0;                       ///< smallest ^C z of the tool after the plunge [m]
  double z_max = 0.0;                       ///< largest ^C z of the tool after the plunge [m]
  double rms_y_error = 0.0;                 ///< ^C y - depth after the plunge [m]
  double rms_force_error_x = 0.0;           ///< on ^C x over all legs' judged windows [N]
  double rms_force_error_z = 0.0;           ///< on ^C z over all legs' judged windows [N]
  double rms_orientation_error = 0.0;       ///< RMS of |e(q_t, q_t^d)| over the run [rad]
  double max_internal_commanded = 0.0;      ///< max TrajectorySample::internal_commanded [N, N m]
  double max_internal_measured = 0.0;       ///< max TrajectorySample::internal_measured [N, N m]
  double max_constraint_error = 0.0;        ///< max Plant::constraintError over the control steps
  double max_path_error = 0.0;              ///< max over the legs' max_position_error [m]
  double max_force_reference = 0.0;         ///< max |h_t^d| over the force axes of {C} [N | N m]
  long control_steps = 0;                   ///< control steps run (t0 included)
};

/// How to run a scenario (overrides of its own settings).
struct RunOptions {
  double duration = -1.0;  ///< [s]; <= 0: the scenario's simulation.duration
  bool noise = true;       ///< false removes sensor and object noise
  std::uint64_t seed = 1;  ///< the noise seed (the scenario's noise.seed is not read here)
  /// Called at most ~10 times a second of wall time with the simulated time (progress line).
  std::function<void(double t, double duration)> progress;
  /// Called at every control step with the step's sample (before the plant advances). The
  /// internal wrenches are only filled on output rows.
  std::function<void(const TrajectorySample&)> on_step;
};

/// A run's outcome: the recorded trajectory, the metrics and what was run.
struct RunResult {
  bool complete = false;                  ///< the run reached its duration
  std::string failure;                    ///< why the run stopped early (empty when complete)
  double end_time = 0.0;                  ///< time of the last completed control step [s]
  std::vector<TrajectorySample> samples;  ///< at the output rate
  int num_arms = 0;                       ///< arms per output row in arm_samples
  /// Per arm on each output row: samples.size() x num_arms, row-major (arm(row, i)).
  std::vector<ArmSample> arm_samples;
  /// Arm i's sample on output row `row`.
  const ArmSample& arm(std::size_t row, int i) const {
    return arm_samples[row * static_cast<std::size_t>(num_arms) + static_cast<std::size_t>(i)];
  }
  RunMetrics metrics;                    ///< over the control steps run
  PlantKind plant = PlantKind::Reduced;  ///< the plant it ran on
  std::uint64_t seed = 0;                ///< RunOptions::seed
  bool noise = false;                    ///< whether noise was on (options and scenario)
  double duration = 0.0;                 ///< the requested duration [s]
  double wall_seconds = 0.0;             ///< wall-clock time of the run [s]
};

/// Checks the scenario's own parameters; throws std::invalid_argument naming the key.
void validate(const ClosedLoopScenario& scenario);

/// What one control period computed, once, for the observers (world unless named _C).
struct StepView {
  long k = 0;                          ///< control step index
  double t = 0.0;                      ///< t_k [s]
  const ObjectState* state = nullptr;  ///< the plant's object state at t
  Vec3 p_Wt = Vec3::Zero();            ///< the tool point's position [m] (plant model)
  Vec3 v_Wt = Vec3::Zero();            ///< the tool point's velocity [m/s] (plant model)
  Motion tool_C;                       ///< the tool's pose and twist in {C} (plant model)
  SpatialForce h_e;                    ///< the contact model's h_e (about the tool point)
  SpatialForce h_e_measured;           ///< the sensor's h_e (with noise when on)
  SpatialForce h_e_C;                  ///< h_e in {C}
  const control::TaskSupervisor* task = nullptr;   ///< the supervisor, updated at t
  bool event = false;                              ///< a switch at this step (and at k = 0)
  const control::ControllerOutput* out = nullptr;  ///< the controller's output at t
  double constraint_error = 0.0;                   ///< Plant::constraintError at t
};

/// Sees every control step of a ClosedLoop (recording, metrics).
class ClosedLoopObserver {
 public:
  virtual ~ClosedLoopObserver() = default;
  /// Called once per control step, after the controller's step and before the plant advances.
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
  /// Keeps references to `scenario` and `plant` (both must outlive the loop). Throws
  /// std::invalid_argument for invalid parameters (validate(scenario), the controller's and the
  /// task's checks); a plant that cannot start throws nothing: failure() says why and step()
  /// returns false.
  ClosedLoop(const ClosedLoopScenario& scenario, Plant& plant, const RunOptions& options);
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// Hands every later step to `observer` (kept by reference; observers run in the order
  /// added).
  void addObserver(ClosedLoopObserver& observer) { observers_.push_back(&observer); }
  /// One control period. False once the run is over (complete, or stopped with failure()).
  bool step();
  /// True once the last control step (at t0 + duration) ran.
  bool complete() const { return complete_; }
  /// Why the run stopped early (empty while it runs and when complete).
  const std::string& failure() const { return failure_; }
  double time() const { return t_; }  ///< of the last completed control step [s]
  /// The number of control periods in the duration (step k runs at t0 + k T, k = 0 ... steps()).
  long steps() const { return steps_; }
  /// The control period T [s].
  double period() const { return dt_; }
  /// The task supervisor.
  const control::TaskSupervisor& task() const { return *task_; }
  /// The controller.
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
  RigidTransform X_WC_;  ///< the constraint frame {C}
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
  std::string name;         ///< e.g. y_settling_time, force_error_after_switch
  double value = 0.0;       ///< the run's figure (unit in the description)
  double limit = 0.0;       ///< the scenario's limit for it
  bool pass = false;        ///< whether the value meets the limit
  std::string description;  ///< one line: what is measured, and its unit
};

/// The checks of design §7 (meaningful with noise off).
std::vector<AcceptanceCheck> acceptanceChecks(const ClosedLoopScenario& scenario,
                                              const RunResult& result);

}  // namespace coop::sim
