#include "coop/control/noise.hpp"

#include <cmath>
#include <stdexcept>

namespace coop::control {

GaussianSource::GaussianSource(std::uint64_t seed, std::uint64_t stream) {
  // seed_seq's algorithm is fixed by the standard, so the streams are platform-independent.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  engine_.seed(seq);
}

double GaussianSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // u1 in (0, 1], u2 in [0, 1), 53-bit resolution.
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * M_PI * u2;
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

BandLimitedWhiteNoise::BandLimitedWhiteNoise(const Vec6& power, double sample_time,
                                             std::uint64_t seed, std::uint64_t stream)
    : sample_time_(sample_time), source_(seed, stream) {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw std::invalid_argument("noise.sample_time: must be positive");
  for (int j = 0; j < 6; ++j) {
    if (!std::isfinite(power[j]) || power[j] < 0.0)
      throw std::invalid_argument("noise power: must be >= 0");
    standard_deviation_[j] = std::sqrt(power[j] / sample_time);
  }
}

void BandLimitedWhiteNoise::draw() {
  for (int j = 0; j < 6; ++j) value_[j] = standard_deviation_[j] * source_.next();
}

const Vec6& BandLimitedWhiteNoise::at(double t) {
  // A relative guard so that t = k Ts computed as k' dt lands in interval k, not k - 1.
  const long long k = static_cast<long long>(std::floor(t / sample_time_ + 1e-9));
  while (index_ < k) {
    draw();
    ++index_;
  }
  return value_;
}

}  // namespace coop::control
