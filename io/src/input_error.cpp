#include "coop/io/input_error.hpp"

#include <algorithm>
#include <utility>

namespace coop::io {

namespace {

/// The CLI promises one line per error: fold any line break in a part into a space.
std::string singleLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

std::string formatInputError(const std::string& file, const std::string& key,
                             const std::string& reason) {
  return key.empty() ? file + ": " + reason : file + ": " + key + ": " + reason;
}

}  // namespace

InputError::InputError(std::string file, std::string key, std::string reason)
    : std::runtime_error(formatInputError(singleLine(file), singleLine(key), singleLine(reason))),
      file_(singleLine(std::move(file))),
      key_(singleLine(std::move(key))),
      reason_(singleLine(std::move(reason))) {}

}  // namespace coop::io
