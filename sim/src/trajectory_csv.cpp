// The trajectory task's CSV file (docs/scenario.md, `task.type: trajectory`): `#` comment lines
// and blank lines skipped, a header row of column names (any order, each once), one row per
// time-stamped reference.
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "coop/io/yaml_read.hpp"
#include "coop/sim/scenario_sections.hpp"

namespace coop::sim {

namespace {

// Column groups: {name, ...}; index into a row's values.
const std::array<const char*, 1> kTime = {"t"};
const std::array<const char*, 3> kPosition = {"x", "y", "z"};
const std::array<const char*, 4> kQuaternion = {"qw", "qx", "qy", "qz"};
const std::array<const char*, 6> kVelocity = {"vx", "vy", "vz", "wx", "wy", "wz"};
const std::array<const char*, 6> kAcceleration = {"ax", "ay", "az", "awx", "awy", "awz"};
const std::array<const char*, 6> kWrench = {"fx", "fy", "fz", "tx", "ty", "tz"};
const std::array<const char*, 1> kAxes = {"force_axes"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

/// Calls f(name) for every known column name.
template <class F>
void forEachColumn(F f) {
  auto group = [&f](const auto& names) {
    for (const char* name : names) f(std::string(name));
  };
  group(kTime);
  group(kPosition);
  group(kQuaternion);
  group(kVelocity);
  group(kAcceleration);
  group(kWrench);
  group(kAxes);
}

std::string knownColumns() {
  std::string text;
  forEachColumn([&text](const std::string& name) { text += (text.empty() ? "" : ", ") + name; });
  return text;
}

bool isColumn(const std::string& candidate) {
  bool found = false;
  forEachColumn([&](const std::string& name) { found = found || name == candidate; });
  return found;
}

/// The header: the field index of every column name (-1: absent).
struct Header {
  std::vector<std::pair<std::string, int>> index;
  int at(const std::string& name) const {
    for (const auto& [n, i] : index)
      if (n == name) return i;
    return -1;
  }
};

}  // namespace

control::TrajectoryTaskParameters readTrajectoryCsv(const std::string& path) {
  const std::string text = io::readInputFile(path);
  control::TrajectoryTaskParameters p;
  std::vector<long> row_lines;
  Header header;
  std::size_t fields_per_row = 0;
  bool have_header = false;
  long line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const std::string where = "line " + std::to_string(line_number);
    auto fail = [&](const std::string& reason) { throw io::InputError(path, where, reason); };
    const std::vector<std::string> fields = splitFields(line);
    if (!have_header) {
      have_header = true;
      fields_per_row = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string& name = fields[i];
        if (!isColumn(name))
          fail("unknown column '" + name + "' (the header names the columns: " + knownColumns() +
               ")");
        if (header.at(name) >= 0) fail("column '" + name + "' given twice");
        header.index.emplace_back(name, static_cast<int>(i));
      }
      auto required = [&](const auto& group) {
        for (const char* name : group)
          if (header.at(name) < 0) fail(std::string("missing column '") + name + "'");
      };
      auto optional = [&](const auto& group, const char* what) {
        int present = 0;
        for (const char* name : group) present += header.at(name) >= 0 ? 1 : 0;
        if (present != 0 && present != static_cast<int>(group.size())) {
          std::string names;
          for (const char* name : group) names += std::string(names.empty() ? "" : ", ") + name;
          fail(std::string(what) + " columns: give all of " + names + " or none");
        }
        return present != 0;
      };
      required(kTime);
      required(kPosition);
      required(kQuaternion);
      required(kWrench);
      required(kAxes);
      p.has_velocity = optional(kVelocity, "velocity");
      p.has_acceleration = optional(kAcceleration, "acceleration");
      if (p.has_acceleration && !p.has_velocity)
        fail("the acceleration columns need the velocity columns (vx .. wz) too");
      continue;
    }
    if (fields.size() != fields_per_row)
      fail(std::to_string(fields.size()) + " fields, the header has " +
           std::to_string(fields_per_row));
    auto number = [&](const char* name) {
      const std::string& f = fields[static_cast<std::size_t>(header.at(name))];
      char* stop = nullptr;
      const double v = std::strtod(f.c_str(), &stop);
      if (f.empty() || stop != f.c_str() + f.size())
        fail(std::string("column '") + name + "': not a number: '" + f.substr(0, 40) + "'");
      if (!std::isfinite(v))
        fail(std::string("column '") + name + "': not finite: '" + f.substr(0, 40) + "'");
      return v;
    };
    control::TrajectoryRow row;
    row.t = number("t");
    for (int j = 0; j < 3; ++j) row.position[j] = number(kPosition[static_cast<std::size_t>(j)]);
    const Vec4 wxyz(number("qw"), number("qx"), number("qy"), number("qz"));
    const double norm = wxyz.norm();
    if (!(std::abs(norm - 1.0) <= 1e-6))
      fail("the quaternion (qw, qx, qy, qz) has norm " + std::to_string(norm) +
           ", not 1 (within 1e-6)");
    row.orientation = quatFromWxyz(wxyz / norm);
    for (int j = 0; j < 6; ++j) {
      const auto u = static_cast<std::size_t>(j);
      row.wrench[j] = number(kWrench[u]);
      if (p.has_velocity) row.velocity[j] = number(kVelocity[u]);
      if (p.has_acceleration) row.acceleration[j] = number(kAcceleration[u]);
    }
    const double bits = number("force_axes");
    if (bits != std::floor(bits) || bits < 0.0 || bits > 63.0)
      fail(
          "column 'force_axes': not a whole number from 0 to 63 (the selection as bits: x 1, "
          "y 2, z 4, rx 8, ry 16, rz 32)");
    for (int j = 0; j < 6; ++j)
      row.force_axes[static_cast<std::size_t>(j)] = ((static_cast<int>(bits) >> j) & 1) != 0;
    p.rows.push_back(row);
    row_lines.push_back(line_number);
  }
  if (!have_header) throw io::InputError(path, "", "no header row (the column names)");
  if (p.rows.empty()) throw io::InputError(path, "", "no data row after the header");
  try {
    control::validate(p);
  } catch (const control::TrajectoryRowError& e) {
    throw io::InputError(path, "line " + std::to_string(row_lines[e.row()]), e.reason());
  } catch (const std::invalid_argument& e) {
    throw io::InputError(path, "", e.what());
  }
  return p;
}

}  // namespace coop::sim
