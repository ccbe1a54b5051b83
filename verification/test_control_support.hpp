// Shared helpers of the closed-loop test files (test_control_*.cpp): fixture paths, variants
// of a fixture in a temporary file, and a closed-loop run that records every control step.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "coop/sim/simulation.hpp"

namespace coop::sim::test {

/// The repository root (from this file's path).
inline std::string sourceRoot() {
  const std::string file = __FILE__;
  return file.substr(0, file.rfind("/verification/"));
}

/// fixtures/<relative> of the repository.
inline std::string fixture(const std::string& relative) {
  return sourceRoot() + "/fixtures/" + relative;
}

inline std::string taskFixture(const std::string& name) {
  return fixture("tasks/" + name);
}

inline std::string fileText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `text` with `from` replaced by `to` (which must occur once at least; the first is replaced).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

/// The task fixture `name` with `from` replaced by `to`, in a temporary file.
inline std::string variant(const std::string& name, const std::string& from,
                           const std::string& to) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("coop_tasks_variant_" + name);
  std::ofstream(p) << replaced(fileText(taskFixture(name)), from, to);
  return p.string();
}

struct Recorded {
  RunResult result;
  std::vector<TrajectorySample> steps;  ///< every control step
};

/// The closed loop on `kind` for `duration` (< 0: the scenario's), noise off.
inline Recorded run(const ClosedLoopScenario& s, PlantKind kind, double duration) {
  auto plant = makePlant(kind, s.model, s.simulation.reduced, s.simulation.reference);
  Recorded r;
  RunOptions o;
  o.duration = duration;
  o.noise = false;
  o.on_step = [&r](const TrajectorySample& row) { r.steps.push_back(row); };
  r.result = runClosedLoop(s, *plant, o);
  return r;
}

/// Max differences of the tool position [m] and h_e [N] between two runs' steps, and the
/// largest |h_e| of the first (the comparison covers contact when it is not small).
struct Agreement {
  double position = 0.0, wrench = 0.0, max_wrench = 0.0;
};
inline Agreement agreement(const Recorded& a, const Recorded& b) {
  REQUIRE(a.steps.size() == b.steps.size());
  Agreement g;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    g.position = std::max(g.position, (a.steps[k].tool_position - b.steps[k].tool_position).norm());
    g.wrench = std::max(g.wrench, (a.steps[k].tool_wrench - b.steps[k].tool_wrench).norm());
    g.max_wrench = std::max(g.max_wrench, a.steps[k].tool_wrench.norm());
  }
  return g;
}

/// A CSV file with `#` comment lines and a header row: each column by name.
struct CsvColumns {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = columns.find(name);
    REQUIRE(it != columns.end());
    return it->second;
  }
  std::size_t rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }
};
inline CsvColumns readCsvColumns(const std::string& path) {
  CsvColumns c;
  std::istringstream in(fileText(path));
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (c.names.empty()) {
      c.names = split(line);
      continue;
    }
    const std::vector<std::string> f = split(line);
    REQUIRE(f.size() == c.names.size());
    for (std::size_t i = 0; i < f.size(); ++i) c.columns[c.names[i]].push_back(std::stod(f[i]));
  }
  return c;
}

}  // namespace coop::sim::test
