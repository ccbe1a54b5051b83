// SHA-256 (FIPS 180-4), for the fingerprints of scenario files in golden manifests and reports.
#pragma once

#include <string>

namespace coop::verification {

/// The SHA-256 digest of `bytes` as 64 lower-case hex digits.
std::string sha256Hex(const std::string& bytes);

/// The SHA-256 of a file's bytes. Throws coop::io::InputError naming the file when it cannot be
/// read.
std::string sha256OfFile(const std::string& path);

}  // namespace coop::verification
