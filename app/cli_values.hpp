// Command-line numbers read exactly like file keys: the text goes through the same readers as a
// scenario value (coop/io/yaml_read.hpp: finite numbers, whole numbers within 64 bits), then a
// range check; a refusal is an InputError naming the option (exit 2, one line).
#pragma once

#include <cstdint>
#include <string>

namespace coop::cli {

/// A finite number within [low, high].
double optionNumber(const std::string& option, const std::string& text, double low, double high);

/// A whole number within [low, high] (no sign tricks, no fraction, no clamping).
long long optionInteger(const std::string& option, const std::string& text, long long low,
                        long long high);

/// A random seed: a whole number 0 to 2^63 - 1, as a scenario's `noise.seed`.
std::uint64_t optionSeed(const std::string& option, const std::string& text);

}  // namespace coop::cli
