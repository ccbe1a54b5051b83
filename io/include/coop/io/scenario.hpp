// Scenario files: the cooperative system's parameters, validated.
//
//   gravity: [0, 0, -9.81]        # optional (this default)
//   object:
//     mass: 10.0                  # m_o > 0
//     inertia: 8.0                # J_o about the COM, in {O}: SPD
//     tool: {position: [-2, 4, 2], rpy_deg: [0, 0, 0]}     # ^O x_t
//   arms:                         # N >= 1
//     - name: arm1                # optional, default arm<i+1>; unique
//       grasp: {position: [1, -1, 1], rpy_deg: [30, -30, 20]}   # ^O x_i
//       impedance: {mass: 1.2, inertia: 1.3, damping: 12, stiffness: 2.3,
//                   rot_damping: 10, rot_stiffness: 5}
//
// Matrices (inertia, damping, stiffness, rot_damping, rot_stiffness) are a number (isotropic),
// a list of 3 (diagonal) or 3 rows of 3 (full symmetric); inertias must be positive definite,
// the others positive semi-definite. A pose gives `rpy_deg` (degrees, fixed X-Y-Z) or
// `orientation` [w, x, y, z]. Unknown keys are refused; the top-level sections `controller`,
// `environment`, `task`, `simulation` and `noise` belong to other loaders, which read them
// from Scenario::document. The optional `controller_model` section overrides any of the keys
// above for the controller only:
//   controller_model:
//     object: {mass: 11.0}                # the others kept from `object`
//     arms: [{}, {grasp: {position: [1, -1, 1.05], rpy_deg: [30, -30, 20]}}, {}]
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "coop/io/yaml_read.hpp"
#include "coop/model/cooperative.hpp"

namespace coop::io {

/// A loaded scenario: the validated model plus what later loaders need to read their sections.
struct Scenario {
  std::string path;                    ///< the file, as given
  YamlValue document;                  ///< the parsed file (root), for the other sections
  CooperativeModel model;              ///< validated by makeCooperativeModel
  std::vector<std::string> arm_names;  ///< in scenario order (== model.arms[i].name)
  /// The optional `controller_model:` section: what the controller believes, the plant's
  /// model with the section's keys overriding (same names as `gravity`, `object` and `arms`;
  /// `arms` a list of one (possibly empty) entry per arm). Absent: no value.
  std::optional<CooperativeModel> controller_model;
};

/// Top-level sections of a scenario that loadScenario accepts without reading them.
const std::vector<std::string>& scenarioSectionsReadElsewhere();

/// Loads and validates a scenario file. Throws InputError naming file, key and reason.
Scenario loadScenario(const std::string& path);

/// The same from a parsed document (e.g. a scenario derived in memory); messages name
/// root.file().
Scenario readScenario(const YamlValue& root);

}  // namespace coop::io
