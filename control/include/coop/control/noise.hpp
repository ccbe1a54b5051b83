// Band-limited white noise as Simulink's block makes it (design §6): a Gaussian sample held
// for the sample time Ts, with variance power / Ts, on each channel; seeded and
// platform-independent (std::mt19937_64, whose output the standard fixes, and our own
// Box-Muller transform instead of std::normal_distribution, whose algorithm it does not).
#pragma once

#include <cstdint>
#include <random>

#include "coop/model/spatial.hpp"

namespace coop::control {

/// Standard normal numbers from mt19937_64 by the Box-Muller transform (both outputs used).
class GaussianSource {
 public:
  /// The generator for (seed, stream): distinct streams of one seed are independent sequences.
  explicit GaussianSource(std::uint64_t seed, std::uint64_t stream);
  /// The next standard normal number.
  double next();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Six channels of band-limited white noise: on [k Ts, (k+1) Ts) every channel j holds
/// sqrt(power_j / Ts) n_kj with n_kj standard normal. Samples are drawn in order k = 0, 1, ...
/// (channels 0..5 within each k), so the sequence depends on the seed and stream only.
class BandLimitedWhiteNoise {
 public:
  /// Noise of power spectral density `power` (6, per channel, >= 0) held for `sample_time`
  /// Ts > 0 [s], drawn from GaussianSource(seed, stream).
  BandLimitedWhiteNoise(const Vec6& power, double sample_time, std::uint64_t seed,
                        std::uint64_t stream);
  /// The held value at time t >= 0. Times must not decrease between calls.
  const Vec6& at(double t);
  /// Ts [s].
  double sampleTime() const { return sample_time_; }

 private:
  void draw();

  Vec6 standard_deviation_;
  double sample_time_;
  GaussianSource source_;
  long long index_ = -1;
  Vec6 value_ = Vec6::Zero();
};

}  // namespace coop::control
