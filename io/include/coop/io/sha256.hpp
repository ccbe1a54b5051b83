// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the fingerprint of scenario
// files in golden manifests and verification reports, of sweep files, their base scenarios and
// each derived scenario of a study.
#pragma once

#include <string>

namespace coop::io {

/// The SHA-256 digest of `bytes` in lowercase hexadecimal.
std::string sha256Hex(const std::string& bytes);

/// The SHA-256 digest of a file's bytes (read by readInputFile); throws InputError(path, "",
/// reason) when unreadable.
std::string sha256OfFile(const std::string& path);

}  // namespace coop::io
