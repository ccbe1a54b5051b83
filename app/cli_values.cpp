#include "cli_values.hpp"

#include <limits>

#include "coop/io/yaml_read.hpp"

namespace coop::cli {

namespace {

io::YamlValue optionValue(const std::string& option, const std::string& text) {
  return io::YamlValue(YAML::Node(text), option, "");
}

}  // namespace

double optionNumber(const std::string& option, const std::string& text, double low, double high) {
  return io::readScalarWithin(optionValue(option, text), low, high);
}

long long optionInteger(const std::string& option, const std::string& text, long long low,
                        long long high) {
  return io::readIntegerWithin(optionValue(option, text), low, high);
}

std::uint64_t optionSeed(const std::string& option, const std::string& text) {
  return static_cast<std::uint64_t>(
      optionInteger(option, text, 0, std::numeric_limits<long long>::max()));
}

}  // namespace coop::cli
