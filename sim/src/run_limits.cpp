#include "coop/sim/run_limits.hpp"

#include <algorithm>
#include <complex>

#include "coop/io/input_error.hpp"
#include "coop/io/text.hpp"
#include "coop/sim/output.hpp"

namespace coop::sim {

namespace {

/// The most a trajectory.csv number takes: "%.12g" with a sign and a 3-digit exponent, and
/// its comma ("-1.23456789012e-305,").
constexpr double kCsvBytesPerNumber = 20.0;

}  // namespace

double estimatedRunMemoryBytes(const ClosedLoopScenario& s, double duration) {
  const double rows = duration * s.simulation.output_rate + 2.0;
  const int arms = s.model.numArms();
  const double recorded =
      static_cast<double>(sizeof(TrajectorySample)) + arms * static_cast<double>(sizeof(ArmSample));
  const double written = kCsvBytesPerNumber * static_cast<double>(trajectoryCsvColumnCount(arms));
  return rows * (recorded + written);
}

void checkRunSize(const ClosedLoopScenario& s, const RunOptions& run,
                  const std::string& scenario_file, const std::string& duration_source) {
  const double duration = run.duration > 0.0 ? run.duration : s.simulation.duration;
  const bool cli = duration_source != scenario_file;
  // A limit involving the duration names the command-line option when that set it.
  auto refuse = [&](const std::string& key, const std::string& reason, bool with_duration = true) {
    if (cli && with_duration) throw io::InputError(duration_source, "", reason);
    throw io::InputError(scenario_file, key, reason);
  };
  if (s.model.numArms() > kMaxArms)
    refuse(
        "arms",
        std::to_string(s.model.numArms()) + " arms, above the limit of " + std::to_string(kMaxArms),
        false);
  if (!(duration <= kMaxDuration))
    refuse("simulation.duration", io::formatNumber(duration, 6) + " s, above the limit of " +
                                      io::formatNumber(kMaxDuration, 6) + " s");
  if (!(s.controller.rate <= kMaxControlRate))
    refuse("controller.rate", io::formatNumber(s.controller.rate, 6) + " Hz, above the limit of " +
                                  io::formatNumber(kMaxControlRate, 6) + " Hz");
  const double steps = duration * s.controller.rate;
  if (!(steps <= kMaxControlSteps))
    refuse("simulation.duration",
           io::formatNumber(steps, 6) + " control steps (duration x controller.rate), " +
               "above the limit of " + io::formatNumber(kMaxControlSteps, 6));
  const double rows = duration * s.simulation.output_rate;
  if (!(rows <= kMaxOutputRows))
    refuse("simulation.output_rate",
           io::formatNumber(rows, 6) +
               " output rows (duration x output_rate), above the limit of " +
               io::formatNumber(kMaxOutputRows, 6));
  const double memory = estimatedRunMemoryBytes(s, duration);
  if (!(memory <= kMaxRunMemoryBytes))
    refuse("simulation.output_rate", "the run would keep about " +
                                         io::formatNumber(memory / 1e9, 6) +
                                         " GB of output rows, above the limit of " +
                                         io::formatNumber(kMaxRunMemoryBytes / 1e9, 6) + " GB");
  const bool noise = run.noise && s.noise.enabled;
  if (noise && !(duration / s.noise.sample_time <= kMaxNoiseSamples))
    refuse("noise.sample_time", io::formatNumber(duration / s.noise.sample_time, 6) +
                                    " noise samples (duration / sample_time), above the limit of " +
                                    io::formatNumber(kMaxNoiseSamples, 6));
}

std::vector<std::string> impedanceStabilityWarnings(const ClosedLoopScenario& s,
                                                    const std::string& scenario_file) {
  static const char* axes[6] = {"x", "y", "z", "rx", "ry", "rz"};
  const control::HybridImpedanceParameters& p = s.controller.hic;
  const double T = 1.0 / s.controller.rate;
  std::vector<std::string> warnings;
  for (int j = 0; j < 6; ++j) {
    const double m = p.mass[j], d = p.damping[j], k = p.force_axis[j] ? 0.0 : p.stiffness[j];
    const std::complex<double> root = std::sqrt(std::complex<double>(d * d - 4.0 * m * k));
    double growth = 0.0;
    for (const std::complex<double> lambda : {(-d + root) / (2.0 * m), (-d - root) / (2.0 * m)})
      growth = std::max(growth, std::abs(1.0 + lambda * T));
    if (growth > 1.0 + 1e-12)
      warnings.push_back(scenario_file + ": controller.hic (axis " + axes[j] +
                         "): discretely unstable at the control rate " +
                         io::formatNumber(s.controller.rate, 6) +
                         " Hz: |1 + lambda T| = " + io::formatNumber(growth, 6) +
                         " > 1 for a root lambda of M lambda^2 + D lambda + K (M " +
                         io::formatNumber(m, 6) + ", D " + io::formatNumber(d, 6) + ", K " +
                         io::formatNumber(k, 6) + ", T " + io::formatNumber(T, 6) + " s)");
  }
  return warnings;
}

}  // namespace coop::sim
