// Limits of one closed-loop run, checked before it starts (docs/security.md, "Limits"): a
// scenario or command line that would run for hours, allocate gigabytes or draw billions of
// noise samples is refused as bad input (exit 2) naming the key and the limit.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "coop/sim/simulation.hpp"

namespace coop::sim {

constexpr double kMaxDuration = 1e5;          ///< simulated time [s]
constexpr double kMaxControlRate = 1e5;       ///< controller.rate [Hz]
constexpr double kMaxControlSteps = 5e7;      ///< duration * controller.rate
constexpr double kMaxOutputRows = 1e7;        ///< duration * simulation.output_rate
constexpr double kMaxNoiseSamples = 1e8;      ///< duration / noise.sample_time
constexpr double kMaxRunMemoryBytes = 2.0e9;  ///< the estimate below
constexpr int kMaxArms = 32;                  ///< arms of a closed-loop scenario

/// The memory a run keeps until its end, an upper bound: per output row one TrajectorySample,
/// an ArmSample per arm and the row of trajectory.csv's text (every number at its longest).
double estimatedRunMemoryBytes(const ClosedLoopScenario& scenario, double duration);

/// Refuses a run above the limits with io::InputError: (scenario_file, key, reason) for a
/// scenario key, (duration_source, "", reason) when the duration is the culprit and came from
/// the command line (duration_source "--duration"; otherwise pass scenario_file).
void checkRunSize(const ClosedLoopScenario& scenario, const RunOptions& run,
                  const std::string& scenario_file, const std::string& duration_source);

/// Warnings (one line each, empty when none) for the impedance axes of Eq. 4 that are
/// discretely unstable at the control period T = 1 / controller.rate. Criterion: the
/// explicit-Euler update of M e'' + D e' + K e = 0 over T is stable, |1 + lambda T| <= 1 for
/// both roots lambda of M lambda^2 + D lambda + K = 0 (K = 0 on a force axis); the controller
/// holds its command over T, so an axis failing this is a likely divergence or stall.
std::vector<std::string> impedanceStabilityWarnings(const ClosedLoopScenario& scenario,
                                                    const std::string& scenario_file);

}  // namespace coop::sim
