// State files for `coop eval`: one state of the object and the inputs of Eq. 13.
//
//   object:  {position: [..], orientation: [w, x, y, z], velocity: [..], angular_velocity: [..]}
//   desired: {position: [..], orientation: [w, x, y, z], velocity: [..], angular_velocity: [..],
//             acceleration: [..], angular_acceleration: [..]}
//   arm_wrenches: [[fx, fy, fz, tx, ty, tz], ...]   # h_i^d, one per arm, in scenario order
//   tool_wrench: [fx, fy, fz, tx, ty, tz]            # h_e (the tool on the environment)
//   object_disturbance: [..]                         # optional h~_o (6), default 0
//   arm_disturbances: [[..], ...]                    # optional h~_i (N x 6), default 0
//
// Positions, velocities and accelerations are of the object COM frame {O} in world components;
// `rpy_deg` may replace `orientation`. Each arm's desired motion follows from `desired` by the
// rigid grasp (Eq. 8-10) inside the model. Unknown keys are refused.
#pragma once

#include <string>

#include "coop/io/yaml_read.hpp"
#include "coop/model/cooperative.hpp"

namespace coop::io {

/// One evaluation point of the reduced model.
struct EvalState {
  std::string path;        ///< the file, as given
  ObjectState object;      ///< x_o, xd_o
  CooperativeInput input;  ///< desired object motion, h_i^d, h_e, disturbances (sized for N)
};

/// Loads and validates a state file for `model` (its arm count sizes the wrench lists).
/// Throws InputError naming file, key and reason.
EvalState loadState(const std::string& path, const CooperativeModel& model);

/// The same from a parsed document (parseYamlText, loadYamlFile): the file is root.file().
EvalState readState(const YamlValue& root, const CooperativeModel& model);

}  // namespace coop::io
