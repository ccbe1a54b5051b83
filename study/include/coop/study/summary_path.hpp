// Entries of a run's summary.json by key path: `rms.y_error_m`, `force_tracking.legs[2].phase`;
// in a list of objects with a "name" (the acceptance checks) a step may name the entry:
// `acceptance.checks.path_z_step.pass`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace coop::study {

/// The entry at `path`, or nullptr when there is none.
const nlohmann::ordered_json* findInSummary(const nlohmann::ordered_json& summary,
                                            const std::string& path);

}  // namespace coop::study
