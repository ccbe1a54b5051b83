// The closed loop of Fig. 4 on either plant: controller at a fixed rate with zero-order hold,
// task supervisor, the peeling environment acting inside the integration, sensor and object
// noise, and the metrics the paper's Figures 7-14 show (DESIGN §5-7).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "coop/control/controller.hpp"
#include "coop/control/environment.hpp"
#include "coop/control/task.hpp"
#include "coop/sim/plant.hpp"

namespace coop::sim {

/// Band-limited white noise of DESIGN §6.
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

/// The claims of DESIGN §7 the summary checks (noise off).
struct AcceptanceParameters {
  double settling_band = 0.02;    ///< fraction of the depth step
  double settling_time = 1.5;     ///< [s]
  double overshoot = 0.005;       ///< fraction of the depth step
  double force_window = 1.0;      ///< [s] after a switch before the force error is judged
  double force_tolerance = 0.02;  ///< fraction of |F|
  double path_tolerance = 0.01;   ///< [m] on the raster's extents and steps
};

struct ClosedLoopScenario {
  CooperativeModel model;  ///< the plant, and the controller's model of it
  control::ControllerParameters controller;
  control::PeelingEnvironmentParameters environment;
  control::RasterTaskParameters task;
  NoiseParameters noise;
  SimulationParameters simulation;
  AcceptanceParameters acceptance;
};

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
  int phase = 0;                                 ///< control::RasterPhase
  int leg = 0;                                   ///< 0 plunge, then 1, 2, ...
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

/// Runs the closed loop on `plant` (which is initialized here). Divergence (plant failure,
/// non-finite state, constraint error above tolerance) ends the run with complete = false and
/// what was recorded so far.
RunResult runClosedLoop(const ClosedLoopScenario& scenario, Plant& plant,
                        const RunOptions& options);

/// One acceptance check of DESIGN §7.
struct AcceptanceCheck {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  bool pass = false;
  std::string description;
};

/// The checks of DESIGN §7 (meaningful with noise off).
std::vector<AcceptanceCheck> acceptanceChecks(const ClosedLoopScenario& scenario,
                                              const RunResult& result);

}  // namespace coop::sim
