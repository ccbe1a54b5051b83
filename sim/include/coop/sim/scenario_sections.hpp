// Reads the closed-loop sections of a scenario file: `controller`, `environment`,
// `task`, `simulation` and `noise` (see fixtures/paper_peeling.yaml for every key, design
// §5-7 for their meaning). Every key is required unless marked optional below; unknown keys
// are refused.
//
//   controller:
//     rate: 1000                          # [Hz]
//     load_distribution: moore_penrose    # or weighted (then distribution_weights: N x 6
//                                         # diagonal entries of W_i; optional otherwise)
//     hic: {force_axes: [6 bools], mass: [6], damping: [6], stiffness: [6]}   # axes of {C}
//   environment:
//     type: peeling (optional, the default) | spring_damper | none (free motion; surface
//           optional)
//     surface: {position: [..], rpy_deg: [..]}     # {C} in {W} (Eq. 35)
//     peeling: force_coefficient, torque_coefficient, normal_coefficient (optional, 0)
//     spring_damper: stiffness, damping, friction (none | viscous | coulomb, optional),
//                    viscous_friction | friction_coefficient, slip_velocity (optional)
//   task:
//     type: raster (optional, the default) | waypoints | trajectory
//     raster: {plunge_duration, depth, rpy_deg (optional), force, x_min, x_max, z_step}
//     waypoints: segments: [{duration, position, rpy_deg | orientation, wrench, force_axes,
//                            until (optional): {axis, above | below} | {distance}}]
//     trajectory: file (a CSV of time-stamped references, relative to the scenario file)
//   controller_model: (optional; read by io::loadScenario)
//   simulation:
//     duration, output_rate, constraint_tolerance,
//     initial_state: {position, orientation | rpy_deg, velocity, angular_velocity},
//     reduced: {absolute_tolerance, relative_tolerance},
//     reference: {accuracy, constraint_tolerance},
//     acceptance: {settling_band, settling_time, overshoot, force_window, force_tolerance,
//                  path_tolerance}
//   noise: {enabled, seed, sample_time, sensor_power, disturbance_power}  # powers: 1 or 6 numbers
// docs/scenario.md describes every key (unit, default, frame).
#pragma once

#include "coop/io/scenario.hpp"
#include "coop/sim/simulation.hpp"

namespace coop::sim {

/// The closed-loop scenario of a loaded scenario file. Throws coop::io::InputError naming the
/// file, the key and the reason.
ClosedLoopScenario readClosedLoopScenario(const io::Scenario& scenario);

/// The rows of a trajectory task's CSV file (columns: docs/scenario.md). Read with
/// io::readInputFile (a regular file, bounded); throws coop::io::InputError(path, "line L",
/// reason) for a bad header or row (the key empty when the file as a whole is at fault).
control::TrajectoryTaskParameters readTrajectoryCsv(const std::string& path);

/// A file a scenario names (`task.file`): `name` itself when absolute, otherwise relative to
/// the folder of `scenario_file` (the scenario file's path, or a sweep's base scenario).
std::string scenarioRelativePath(const std::string& name, const std::string& scenario_file);

/// The SHA-256 of what a scenario's run reads: the scenario's YAML text, followed for a
/// `trajectory` task by its CSV file's bytes (`trajectory_file`; empty for any other task),
/// so that an edited CSV is a changed scenario. Throws coop::io::InputError when the CSV cannot
/// be read.
std::string scenarioInputsSha256(const std::string& yaml_text, const std::string& trajectory_file);

/// Convenience: loadScenario + readClosedLoopScenario.
ClosedLoopScenario loadClosedLoopScenario(const std::string& path);

}  // namespace coop::sim
