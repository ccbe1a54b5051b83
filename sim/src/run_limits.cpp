#include "coop/sim/run_limits.hpp"

#include <algorithm>
#include <complex>
#include <sstream>

#include "coop/io/input_error.hpp"

namespace coop::sim {

namespace {

std::string number(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

constexpr double kCsvBytesPerRow = 420.0;  // the written row, about 36 numbers of 12 digits

}  // namespace

double estimatedRunMemoryBytes(const ClosedLoopScenario& s, double duration) {
  const double rows = duration * s.simulation.output_rate + 2.0;
  return rows * (static_cast<double>(sizeof(TrajectorySample)) + kCsvBytesPerRow);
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
    refuse("simulation.duration",
           number(duration) + " s, above the limit of " + number(kMaxDuration) + " s");
  if (!(s.controller.rate <= kMaxControlRate))
    refuse("controller.rate", number(s.controller.rate) + " Hz, above the limit of " +
                                  number(kMaxControlRate) + " Hz");
  const double steps = duration * s.controller.rate;
  if (!(steps <= kMaxControlSteps))
    refuse("simulation.duration", number(steps) + " control steps (duration x controller.rate), " +
                                      "above the limit of " + number(kMaxControlSteps));
  const double rows = duration * s.simulation.output_rate;
  if (!(rows <= kMaxOutputRows))
    refuse("simulation.output_rate",
           number(rows) + " output rows (duration x output_rate), above the limit of " +
               number(kMaxOutputRows));
  const double memory = estimatedRunMemoryBytes(s, duration);
  if (!(memory <= kMaxRunMemoryBytes))
    refuse("simulation.output_rate", "the run would keep about " + number(memory / 1e9) +
                                         " GB of output rows, above the limit of " +
                                         number(kMaxRunMemoryBytes / 1e9) + " GB");
  const bool noise = run.noise && s.noise.enabled;
  if (noise && !(duration / s.noise.sample_time <= kMaxNoiseSamples))
    refuse("noise.sample_time", number(duration / s.noise.sample_time) +
                                    " noise samples (duration / sample_time), above the limit of " +
                                    number(kMaxNoiseSamples));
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
                         "): discretely unstable at the control rate " + number(s.controller.rate) +
                         " Hz: |1 + lambda T| = " + number(growth) +
                         " > 1 for a root lambda of M lambda^2 + D lambda + K (M " + number(m) +
                         ", D " + number(d) + ", K " + number(k) + ", T " + number(T) + " s)");
  }
  return warnings;
}

}  // namespace coop::sim
