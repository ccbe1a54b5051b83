// The user's system of `coop verify SCENARIO`: the scenario's model, the closed loop it
// describes and the distribution of states the model checks draw around it. A check that gets
// a CheckContext with a system runs on that system instead of the built-in random families
// (or reports itself not applicable, with the reason).
#pragma once

#include <string>

#include "coop/model/cooperative.hpp"
#include "coop/sim/simulation.hpp"

namespace coop::verification {

/// A scenario file loaded for `coop verify SCENARIO`.
struct UserSystem {
  std::string path;                  ///< the scenario file as given
  std::string label;                 ///< its file name, for the report
  std::string sha256;                ///< of the file's bytes
  sim::ClosedLoopScenario scenario;  ///< the scenario as loaded
  /// The model the reduced-model code is evaluated with; the independent solvers (Newton-Euler,
  /// Simbody) always use scenario.model. Equal to scenario.model unless a test perturbs it to
  /// show that the comparisons catch a wrong model.
  CooperativeModel model_under_test;
  /// Half-width of the positions drawn around the scenario's start [m]: half the task's
  /// workspace extent (raster: its x range, z step and depth; other tasks: the bounding box of
  /// the task's position reference in {C} over the run), at least 0.1 m.
  double position_spread = 0.1;
  /// Half-width of the drawn velocity components [m/s] (the workspace crossed in about a
  /// second).
  double speed = 0.1;
  /// Half-width of the drawn angular velocity components [rad/s].
  double angular_speed = 0.5;
  /// Magnitude of the drawn arm and tool wrenches [N, N m]: the largest of the task's force
  /// reference, the object's weight and 1 (disturbances: a tenth of it).
  double wrench_scale = 20.0;
};

/// Loads a closed-loop scenario as a user system. Throws coop::io::InputError naming the file
/// when it is not a file or does not load.
UserSystem loadUserSystem(const std::string& path);

}  // namespace coop::verification
