// The one exception type for bad input files (design §9): it names the file, the key and the
// reason, and the CLI prints it as a single line and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace coop::io {

/// A scenario, state or other input file that cannot be used.
///  - file:   the path as the user gave it;
///  - key:    the dotted path of the offending entry, with 0-based list indices, e.g.
///            `arms[1].impedance.stiffness`; for a YAML syntax error `line L, column C`;
///            empty when the file as a whole is at fault (unreadable);
///  - reason: what is wrong and, where it helps, what is expected.
/// what() is `FILE: KEY: REASON` (`FILE: REASON` when the key is empty), always one line.
class InputError : public std::runtime_error {
 public:
  /// The error for `key` of `file` (key empty: the file as a whole) and why.
  InputError(std::string file, std::string key, std::string reason);

  /// The path as the user gave it.
  const std::string& file() const { return file_; }
  /// The dotted key path of the offending entry (empty: the whole file).
  const std::string& key() const { return key_; }
  /// What is wrong, and what is expected.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string key_;
  std::string reason_;
};

}  // namespace coop::io
