// Small, strict readers for YAML input files (scenario, state, and the sections later parts add:
// controller, environment, task, ...). Every reader refuses what it cannot use with an
// InputError naming the file, the dotted key and the reason (design §9): a missing key, a wrong
// type or size, NaN/Inf, a zero or non-unit quaternion, an asymmetric or indefinite matrix, an
// unknown (misspelled) key.
//
// Usage:
//   const YamlValue root = loadYamlFile(path);        // unreadable file, syntax error
//   root.refuseUnknownKeys({"object", "arms"});
//   const YamlValue object = root.at("object");        // missing key
//   const double mass = readPositiveScalar(object.at("mass"));
//   const Vec3 g = readOptional(root, "gravity", Vec3(0, 0, -9.81), readVector<3>);
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coop/io/input_error.hpp"
#include "coop/model/spatial.hpp"

namespace coop::io {

/// A YAML node together with where it came from: the file and the dotted key path
/// (`arms[1].impedance.stiffness`, 0-based list indices; empty for the document itself), so
/// every reader can name both when it refuses the value.
class YamlValue {
 public:
  /// `node`, found in `file` at the dotted key path `key`.
  YamlValue(YAML::Node node, std::string file, std::string key);

  /// The yaml-cpp node.
  const YAML::Node& node() const { return node_; }
  /// The file it was read from, as the user gave it.
  const std::string& file() const { return file_; }
  /// Its dotted key path (empty for the document).
  const std::string& key() const { return key_; }

  /// Throws InputError(file, key, reason) for this value.
  [[noreturn]] void fail(const std::string& reason) const;

  bool isMap() const { return node_.IsMap(); }            ///< a map of `key: value` entries
  bool isSequence() const { return node_.IsSequence(); }  ///< a list
  bool isScalar() const { return node_.IsScalar(); }      ///< a number, string or boolean
  bool isNull() const { return node_.IsNull(); }          ///< `~`, `null` or nothing

  /// Refuses anything but a map (`key: value` entries) and maps with a key given twice.
  void requireMap() const;
  /// Refuses anything but a list.
  void requireSequence() const;
  /// Refuses anything but a list of exactly `count` entries; `what` names the entries in the
  /// message, e.g. requireSequenceOfSize(3, "numbers") or (N, "wrenches, one per arm").
  void requireSequenceOfSize(std::size_t count, const std::string& what) const;
  /// Number of entries of a list (requireSequence first).
  std::size_t size() const { return node_.size(); }

  /// Map entry `name` (requireMap implied): whether it is present, the entry (refused as a
  /// missing key when absent), or the entry if present.
  bool has(const std::string& name) const;
  /// Map entry `name`; refused as a missing key when absent (requireMap implied).
  YamlValue at(const std::string& name) const;
  /// Map entry `name` if present (requireMap implied).
  std::optional<YamlValue> find(const std::string& name) const;
  /// List entry `index` (requireSequence implied; refused when out of range).
  YamlValue at(std::size_t index) const;

  /// Refuses a map (requireMap implied) that has a key outside `known`: a misspelled optional
  /// key would otherwise be silently ignored.
  void refuseUnknownKeys(const std::vector<std::string>& known) const;

  /// Key path of map entry `name` / list entry `index` below this value.
  std::string childKey(const std::string& name) const;
  /// Key path of list entry `index` below this value: `key[index]`.
  std::string childKey(std::size_t index) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string key_;
};

/// The largest input file read (scenario, state): 16 MiB.
constexpr std::size_t kMaxInputFileBytes = std::size_t(16) << 20;

/// The bytes of an input file: refused (InputError, key empty) unless it is a regular file
/// (a symlink to one is fine) of at most kMaxInputFileBytes.
std::string readInputFile(const std::string& path);

/// Reads (readInputFile) and parses a YAML file holding exactly one document, not empty.
/// Refuses an unusable file (key empty), a syntax error (key `line L, column C`) and a second
/// document after `---`.
YamlValue loadYamlFile(const std::string& path);

/// Parses `text` as the content of the file `path` (the same refusals, the same messages).
YamlValue parseYamlText(const std::string& text, const std::string& path);

/// Short description of what a node is, for messages: "a map", "a list", "nothing", "'text'".
std::string describeYamlNode(const YAML::Node& node);

/// A finite number.
double readScalar(const YamlValue& value);
/// A finite number > 0 (masses, time steps, ...).
double readPositiveScalar(const YamlValue& value);
/// A finite number >= 0.
double readNonNegativeScalar(const YamlValue& value);
/// A finite number within [low, high].
double readScalarWithin(const YamlValue& value, double low, double high);
/// A whole number (seeds, counts).
long long readInteger(const YamlValue& value);
/// A whole number within [low, high].
long long readIntegerWithin(const YamlValue& value, long long low, long long high);
/// true / false (YAML 1.1 spellings such as yes/no, on/off included).
bool readBool(const YamlValue& value);
/// A scalar as text.
std::string readString(const YamlValue& value);

/// One of the named choices, e.g. readEnum(v, {{"reduced", Plant::reduced}, ...}).
template <class Enum>
Enum readEnum(const YamlValue& value, const std::vector<std::pair<std::string, Enum>>& choices) {
  const std::string text = readString(value);
  std::string known;
  for (const auto& [name, choice] : choices) {
    if (name == text) return choice;
    known += (known.empty() ? "'" : ", '") + name + "'";
  }
  value.fail("unknown choice '" + text + "' (expected one of " + known + ")");
}

/// A list of exactly Size finite numbers.
template <int Size>
Eigen::Matrix<double, Size, 1> readVector(const YamlValue& value) {
  value.requireSequenceOfSize(Size, "numbers");
  Eigen::Matrix<double, Size, 1> v;
  for (int i = 0; i < Size; ++i) v[i] = readScalar(value.at(static_cast<std::size_t>(i)));
  return v;
}

/// A 3 x 3 symmetric matrix given as a scalar s (s I, isotropic), a list of 3 numbers (diagonal)
/// or a list of 3 rows of 3 numbers (full; refused unless symmetric).
Mat3 readSymmetricMatrix3(const YamlValue& value);
/// The same, refused unless positive definite (inertias).
Mat3 readPositiveDefiniteMatrix3(const YamlValue& value);
/// The same, refused unless positive semi-definite, zero allowed (dampings, stiffnesses).
Mat3 readPositiveSemiDefiniteMatrix3(const YamlValue& value);

/// A unit quaternion [w, x, y, z]: normalized when its norm is within 1e-6 of 1, refused
/// beyond and when zero.
Quat readQuaternion(const YamlValue& value);
/// Roll, pitch, yaw in degrees about the fixed X, Y, Z axes (design §2) as a unit quaternion.
Quat readRpyDeg(const YamlValue& value);

/// A pose from the entries of a map: `position` [x, y, z] and exactly one of `rpy_deg`
/// [roll, pitch, yaw] or `orientation` [w, x, y, z]. Other entries of the map are the caller's
/// (check them with refuseUnknownKeys).
Pose readPose(const YamlValue& map);

/// Map entry `name` read with `read` if present, else `fallback`.
template <class T, class Reader>
T readOptional(const YamlValue& map, const std::string& name, T fallback, Reader read) {
  const std::optional<YamlValue> entry = map.find(name);
  return entry ? T(read(*entry)) : fallback;
}

}  // namespace coop::io
