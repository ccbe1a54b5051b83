// Machine-readable results of the reference cross-verification, read by the
// verification report. One JSON file per check in the directory named by the
// environment variable COOP_RESULTS_DIR (default: the current directory).
// Header-only; nlohmann-json is header-only too.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace coop::verification {

/// The directory results go to: $COOP_RESULTS_DIR, or "." when unset or empty.
inline std::string resultsDirectory() {
  const char* dir = std::getenv("COOP_RESULTS_DIR");
  return (dir != nullptr && dir[0] != '\0') ? std::string(dir) : std::string(".");
}

/// Writes `result` to `<results dir>/<file_name>` (temporary name, then rename, so a reader never
/// sees half a file), creating the directory if needed. Throws std::runtime_error when the file
/// cannot be written.
inline void writeResult(const std::string& file_name, const nlohmann::json& result) {
  const std::string dir = resultsDirectory();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // a failure shows up when opening below
  const std::string path = dir + "/" + file_name;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write result file " + tmp);
    out << result.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write result file " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

/// One printed-equation adjudication (design §4): the printed form and the form that holds,
/// each with its measured error against the truth (the reference, or finite differences).
struct PrintedEquationResult {
  std::string equation;        ///< "Eq. 6"
  std::string spot;            ///< what is suspect
  std::string printed_form;    ///< the form as printed (and the reading evaluated)
  std::string holding_form;    ///< the form that holds
  double printed_error = 0.0;  ///< the printed form's error (unit: `metric`)
  double holding_error = 0.0;  ///< the holding form's error (unit: `metric`)
  long samples = 0;            ///< samples the errors are the worst of
  std::string metric;          ///< what the errors measure, against what
  nlohmann::json details = nlohmann::json::object();  ///< auxiliary facts, by name

  /// The record as a JSON object (the keys are the member names; `details` only when not empty).
  nlohmann::json toJson() const {
    nlohmann::json j = {{"equation", equation},
                        {"spot", spot},
                        {"printed_form", printed_form},
                        {"holding_form", holding_form},
                        {"printed_error", printed_error},
                        {"holding_error", holding_error},
                        {"samples", samples},
                        {"metric", metric}};
    if (!details.empty()) j["details"] = details;
    return j;
  }
};

}  // namespace coop::verification
