#include "coop/io/yaml_read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <Eigen/Eigenvalues>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>

#include "coop/io/sha256.hpp"
#include "coop/io/text.hpp"
#include "coop/model/cooperative.hpp"

namespace coop::io {

namespace {

std::string quotedList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "'" : ", '") + name + "'";
  return list;
}

double smallestEigenvalue(const Mat3& symmetric) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(symmetric, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().minCoeff();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// YamlValue

YamlValue::YamlValue(YAML::Node node, std::string file, std::string key)
    : node_(std::move(node)), file_(std::move(file)), key_(std::move(key)) {}

void YamlValue::fail(const std::string& reason) const {
  throw InputError(file_, key_, reason);
}

std::string YamlValue::childKey(const std::string& name) const {
  return key_.empty() ? name : key_ + "." + name;
}

std::string YamlValue::childKey(std::size_t index) const {
  return key_ + "[" + std::to_string(index) + "]";
}

void YamlValue::requireMap() const {
  if (!node_.IsMap())
    fail("expected a map of 'key: value' entries, got " + describeYamlNode(node_));
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) fail("a key must be a name, got " + describeYamlNode(it->first));
    const std::string& name = it->first.Scalar();
    if (!seen.insert(name).second) throw InputError(file_, childKey(name), "key given twice");
  }
}

void YamlValue::requireSequence() const {
  if (!node_.IsSequence()) fail("expected a list, got " + describeYamlNode(node_));
}

void YamlValue::requireSequenceOfSize(std::size_t count, const std::string& what) const {
  if (!node_.IsSequence()) {
    fail("expected a list of " + std::to_string(count) + " " + what + ", got " +
         describeYamlNode(node_));
  }
  if (node_.size() != count) {
    fail("expected a list of " + std::to_string(count) + " " + what + ", got " +
         std::to_string(node_.size()) + " entries");
  }
}

bool YamlValue::has(const std::string& name) const {
  requireMap();
  return static_cast<bool>(node_[name]);  // a const lookup does not insert the key
}

YamlValue YamlValue::at(const std::string& name) const {
  std::optional<YamlValue> entry = find(name);
  if (!entry) throw InputError(file_, childKey(name), "missing key");
  return *entry;
}

std::optional<YamlValue> YamlValue::find(const std::string& name) const {
  requireMap();
  const YAML::Node& map = node_;
  YAML::Node entry = map[name];
  if (!entry) return std::nullopt;
  return YamlValue(entry, file_, childKey(name));
}

YamlValue YamlValue::at(std::size_t index) const {
  requireSequence();
  if (index >= node_.size()) {
    fail("expected at least " + std::to_string(index + 1) + " entries, got " +
         std::to_string(node_.size()));
  }
  const YAML::Node& list = node_;
  return YamlValue(list[index], file_, childKey(index));
}

void YamlValue::refuseUnknownKeys(const std::vector<std::string>& known) const {
  requireMap();
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string& name = it->first.Scalar();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw InputError(file_, childKey(name),
                       "unknown key (known keys here: " + quotedList(known) + ")");
    }
  }
}

// ---------------------------------------------------------------------------------------
// Files

namespace {

/// Refuses what the YAML spec does not allow in a stream (malformed UTF-8, control characters
/// other than tab, line feed and carriage return) before yaml-cpp sees it: yaml-cpp 0.7 can
/// loop without end on such bytes (found by fuzzing, docs/security.md).
void refuseNonYamlText(const std::string& text, const std::string& path) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    std::size_t length = 1;
    if (c >= 0xC2 && c <= 0xDF)
      length = 2;
    else if (c >= 0xE0 && c <= 0xEF)
      length = 3;
    else if (c >= 0xF0 && c <= 0xF4)
      length = 4;
    else if (c >= 0x80 || (c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F)
      throw InputError(
          path, "line " + std::to_string(line),
          "not YAML text: byte " + std::to_string(c) + " (a control character or malformed UTF-8)");
    if (length > 1) {
      bool ok = i + length <= text.size();
      for (std::size_t k = 1; ok && k < length; ++k)
        ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
      if (!ok)
        throw InputError(path, "line " + std::to_string(line), "not YAML text: malformed UTF-8");
    }
    i += length;
  }
}

/// Refuses a ',' where a document's first node starts (after comments, directives, a '---' and
/// node properties): yaml-cpp 0.7 consumes no token there, so `YAML::LoadAll` returns an empty
/// document and starts the next one at the same token, without end and allocating each time
/// (upstream issue 1040; found by fuzzing, docs/security.md). Only the first document is
/// checked: a later one is refused as a second document by `countDocumentsUpToTwo`.
void refuseFlowEntryAtDocumentStart(const std::string& text, const std::string& path) {
  int line = 1;
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a byte order mark
  auto atLineStart = [&](std::size_t k) { return k == 0 || text[k - 1] == '\n'; };
  auto skipToLineEnd = [&] {
    while (i < text.size() && text[i] != '\n') ++i;
  };
  auto isMarker = [&](const char* marker) {
    return atLineStart(i) && text.compare(i, 3, marker) == 0 &&
           (i + 3 == text.size() || std::isspace(static_cast<unsigned char>(text[i + 3])));
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '#' || (c == '%' && atLineStart(i))) {  // a comment or a directive
      skipToLineEnd();
    } else if (isMarker("---") || isMarker("...")) {
      i += 3;
    } else if (c == '&' || c == '!') {  // an anchor or a tag: the node follows
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) &&
             text[i] != ',')
        ++i;
    } else {
      if (c == ',')
        throw InputError(path, "line " + std::to_string(line),
                         "YAML syntax error: a document cannot start with ','");
      return;
    }
  }
}

/// Parses documents without building them, stopping at the second: bounded even where
/// `YAML::LoadAll` is not (see `refuseFlowEntryAtDocumentStart`).
bool holdsMoreThanOneDocument(const std::string& text) {
  struct Ignore final : YAML::EventHandler {
    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } ignore;
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  return parser.HandleNextDocument(ignore) && parser.HandleNextDocument(ignore);
}

}  // namespace

std::string readInputFile(const std::string& path) {
  // O_NONBLOCK: opening a FIFO does not wait for a writer (it is refused below anyway).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  struct stat info {};
  std::string text;
  try {
    if (::fstat(fd, &info) != 0)
      throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
    if (S_ISDIR(info.st_mode))
      throw InputError(path, "", "cannot read: is a directory, not a file");
    if (!S_ISREG(info.st_mode))
      throw InputError(path, "", "cannot read: not a regular file (a device, FIFO or socket)");
    if (info.st_size > static_cast<off_t>(kMaxInputFileBytes))
      throw InputError(path, "",
                       "the file is " + std::to_string(info.st_size) +
                           " bytes, above the limit of " + std::to_string(kMaxInputFileBytes) +
                           " (16 MiB)");
    char buffer[65536];
    for (;;) {  // bounded even if the file grows while it is read
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
      if (n == 0) break;
      text.append(buffer, static_cast<std::size_t>(n));
      if (text.size() > kMaxInputFileBytes)
        throw InputError(path, "",
                         "the file grew above the limit of " + std::to_string(kMaxInputFileBytes) +
                             " bytes (16 MiB)");
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return text;
}

YamlValue loadYamlFile(const std::string& path) {
  return parseYamlText(readInputFile(path), path);
}

YamlValue parseYamlText(const std::string& text, const std::string& path) {
  refuseNonYamlText(text, path);
  refuseFlowEntryAtDocumentStart(text, path);
  YAML::Node root;
  try {
    if (holdsMoreThanOneDocument(text))
      throw InputError(path, "",
                       "the file holds more than one YAML document ('---', or text after the first "
                       "document's end); expected one");
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        path,
        "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1),
        "YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) throw InputError(path, "", "the file is empty");
  return YamlValue(root, path, "");
}

std::string describeYamlNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

// ---------------------------------------------------------------------------------------
// Scalars

double readScalar(const YamlValue& value) {
  const YAML::Node& node = value.node();
  double x = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, x)) {
    value.fail("expected a number, got " + describeYamlNode(node));
  }
  if (!std::isfinite(x)) value.fail("not a finite number (got " + node.Scalar() + ")");
  return x;
}

double readPositiveScalar(const YamlValue& value) {
  const double x = readScalar(value);
  if (!(x > 0.0)) value.fail("must be positive, got " + formatNumber(x));
  return x;
}

double readNonNegativeScalar(const YamlValue& value) {
  const double x = readScalar(value);
  if (x < 0.0) value.fail("must not be negative, got " + formatNumber(x));
  return x;
}

long long readInteger(const YamlValue& value) {
  const YAML::Node& node = value.node();
  long long n = 0;
  if (!node.IsScalar() || !YAML::convert<long long>::decode(node, n)) {
    value.fail("expected a whole number, got " + describeYamlNode(node));
  }
  return n;
}

namespace {

template <class T>
std::string rangeText(T low, T high) {
  std::ostringstream s;
  s.precision(12);
  s << "must be within [" << low << ", " << high << "]";
  return s.str();
}

}  // namespace

double readScalarWithin(const YamlValue& value, double low, double high) {
  const double x = readScalar(value);
  if (!(x >= low && x <= high)) value.fail(rangeText(low, high));
  return x;
}

long long readIntegerWithin(const YamlValue& value, long long low, long long high) {
  const long long n = readInteger(value);
  if (n < low || n > high) value.fail(rangeText(low, high));
  return n;
}

bool readBool(const YamlValue& value) {
  const YAML::Node& node = value.node();
  bool b = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, b)) {
    value.fail("expected true or false, got " + describeYamlNode(node));
  }
  return b;
}

std::string readString(const YamlValue& value) {
  if (!value.isScalar()) value.fail("expected a text, got " + describeYamlNode(value.node()));
  return value.node().Scalar();
}

// ---------------------------------------------------------------------------------------
// Matrices

Mat3 readSymmetricMatrix3(const YamlValue& value) {
  const std::string forms =
      "a number (isotropic), a list of 3 numbers (diagonal) or 3 rows of 3 numbers (full)";
  if (value.isScalar()) return readScalar(value) * Mat3::Identity();
  if (!value.isSequence() || value.size() != 3) {
    const std::string got = value.isSequence() ? "a list of " + std::to_string(value.size())
                                               : describeYamlNode(value.node());
    value.fail("expected " + forms + ", got " + got);
  }
  const bool full = value.at(std::size_t{0}).isSequence();
  if (!full) return readVector<3>(value).asDiagonal();
  Mat3 m;
  for (std::size_t row = 0; row < 3; ++row) {
    const YamlValue entry = value.at(row);
    if (!entry.isSequence()) {
      entry.fail("expected a row of 3 numbers (the matrix has rows), got " +
                 describeYamlNode(entry.node()));
    }
    m.row(static_cast<int>(row)) = readVector<3>(entry).transpose();
  }
  if (!isSymmetric(m)) value.fail("the matrix is not symmetric");
  return m;
}

Mat3 readPositiveDefiniteMatrix3(const YamlValue& value) {
  const Mat3 m = readSymmetricMatrix3(value);
  if (!isSymmetricPositiveDefinite(m)) {
    value.fail("must be positive definite, smallest eigenvalue is " +
               formatNumber(smallestEigenvalue(m)));
  }
  return m;
}

Mat3 readPositiveSemiDefiniteMatrix3(const YamlValue& value) {
  const Mat3 m = readSymmetricMatrix3(value);
  if (!isSymmetricPositiveSemiDefinite(m)) {
    value.fail(
        "must be positive semi-definite (zero is allowed, negative is not), smallest "
        "eigenvalue is " +
        formatNumber(smallestEigenvalue(m)));
  }
  return m;
}

// ---------------------------------------------------------------------------------------
// Orientations and poses

Quat readQuaternion(const YamlValue& value) {
  const Vec4 wxyz = readVector<4>(value);
  const double norm = wxyz.norm();
  if (norm == 0.0) value.fail("zero quaternion: expected a unit quaternion [w, x, y, z]");
  if (std::abs(norm - 1.0) > 1e-6) {
    value.fail("not a unit quaternion [w, x, y, z]: its norm is " + formatNumber(norm) +
               " (accepted within 1e-6 of 1)");
  }
  return quatFromWxyz(wxyz / norm);
}

Quat readRpyDeg(const YamlValue& value) {
  return quatFromRpyDeg(readVector<3>(value));
}

Pose readPose(const YamlValue& map) {
  Pose pose;
  pose.p = readVector<3>(map.at("position"));
  const std::optional<YamlValue> rpy = map.find("rpy_deg");
  const std::optional<YamlValue> quaternion = map.find("orientation");
  if (rpy && quaternion)
    map.fail("give the orientation once: 'rpy_deg' or 'orientation', not both");
  if (!rpy && !quaternion) {
    throw InputError(map.file(), map.childKey("rpy_deg"),
                     "missing key (give 'rpy_deg' [roll, pitch, yaw] in degrees or "
                     "'orientation' [w, x, y, z])");
  }
  pose.q = rpy ? readRpyDeg(*rpy) : readQuaternion(*quaternion);
  return pose;
}

}  // namespace coop::io
