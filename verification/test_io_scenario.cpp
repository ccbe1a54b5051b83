// Scenario files: the paper's scenario loads with the paper's numbers, the matrix and
// pose forms are read as documented, and every class of bad input is refused with the file, the
// key and the reason (design §9).
#include <cmath>
#include <limits>

#include "coop/io/scenario.hpp"
#include "test_io_support.hpp"

using namespace coop;
using namespace coop::io;
using namespace coop::io::test;

namespace {

/// Rotation Rz(yaw) Ry(pitch) Rx(roll) from explicit cosines and sines (angles in degrees):
/// the fixed-axis X-Y-Z roll-pitch-yaw of design §2, independent of quatFromRpy.
Mat3 rotationFromRpyDegrees(double roll, double pitch, double yaw) {
  const double to_rad = std::acos(-1.0) / 180.0;
  const double cr = std::cos(roll * to_rad), sr = std::sin(roll * to_rad);
  const double cp = std::cos(pitch * to_rad), sp = std::sin(pitch * to_rad);
  const double cy = std::cos(yaw * to_rad), sy = std::sin(yaw * to_rad);
  Mat3 Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return Rz * Ry * Rx;
}

/// Loads the paper's scenario edited by `edit` from a scratch file.
template <class Edit>
Scenario loadEditedScenario(const ScratchDirectory& dir, Edit&& edit) {
  YAML::Node root = loadFixtureYaml(paperScenarioPath());
  edit(root);
  return loadScenario(dir.writeYaml("scenario.yaml", root));
}

/// The paper's scenario edited by `edit` must be refused naming `key` and `reason_part`.
template <class Edit>
void checkScenarioRefused(Edit&& edit, const std::string& key, const std::string& reason_part) {
  ScratchDirectory dir;
  YAML::Node root = loadFixtureYaml(paperScenarioPath());
  edit(root);
  const std::string file = dir.writeYaml("bad_scenario.yaml", root);
  checkInputError(requireInputError([&] { loadScenario(file); }), file, key, reason_part);
}

/// A scenario file with exactly this text must be refused naming `key` and `reason_part`.
void checkScenarioTextRefused(const std::string& text, const std::string& key,
                              const std::string& reason_part) {
  ScratchDirectory dir;
  const std::string file = dir.writeText("bad_scenario.yaml", text);
  checkInputError(requireInputError([&] { loadScenario(file); }), file, key, reason_part);
}

YAML::Node yaml(const std::string& text) {
  return YAML::Load(text);
}

}  // namespace

TEST_CASE("the paper's scenario loads with the numbers of Eq. 33-34 and Section 5", "[io]") {
  const Scenario scenario = loadScenario(paperScenarioPath());
  const CooperativeModel& model = scenario.model;
  CHECK(scenario.path == paperScenarioPath());
  CHECK(model.gravity == Vec3(0.0, 0.0, -9.81));
  CHECK(model.object.mass == 10.0);
  CHECK(model.object.inertia == 8.0 * Mat3::Identity());
  CHECK(model.object.tool.p == Vec3(-2.0, 4.0, 2.0));  // Eq. 34
  CHECK(model.object.tool.q.toRotationMatrix().isApprox(Mat3::Identity(), 1e-15));

  // Eq. 33: [x y z roll pitch yaw] per arm.
  const double grasps[3][6] = {
      {1, -1, 1, 30, -30, 20}, {1, 2, 1, 0, 0, 40}, {-2, -1, 1, -30, 30, -20}};
  REQUIRE(model.numArms() == 3);
  REQUIRE(scenario.arm_names == std::vector<std::string>{"arm1", "arm2", "arm3"});
  for (int i = 0; i < 3; ++i) {
    INFO("arm " << i);
    const ArmParameters& arm = model.arms[i];
    CHECK(arm.name == scenario.arm_names[i]);
    CHECK(arm.grasp.p == Vec3(grasps[i][0], grasps[i][1], grasps[i][2]));
    const Mat3 expected = rotationFromRpyDegrees(grasps[i][3], grasps[i][4], grasps[i][5]);
    CHECK((arm.grasp.q.toRotationMatrix() - expected).cwiseAbs().maxCoeff() < 1e-15);
    CHECK(std::abs(arm.grasp.q.norm() - 1.0) < 1e-15);
    // Section 5: m_i = 1.2, J_i = 1.3, d_i = 12, k_i = 2.3, delta_i = 10, kappa_i = 5.
    CHECK(arm.mass == 1.2);
    CHECK(arm.inertia == 1.3 * Mat3::Identity());
    CHECK(arm.damping == 12.0 * Mat3::Identity());
    CHECK(arm.stiffness == 2.3 * Mat3::Identity());
    CHECK(arm.rot_damping == 10.0 * Mat3::Identity());
    CHECK(arm.rot_stiffness == 5.0 * Mat3::Identity());
  }
  // Arm 1's quaternion, from its own half angles (q = qz(20) qy(-30) qx(30)), as a second,
  // sign-sensitive check of the composition order.
  const double h = std::acos(-1.0) / 360.0;
  const Quat qx(std::cos(30 * h), std::sin(30 * h), 0, 0);
  const Quat qy(std::cos(-30 * h), 0, std::sin(-30 * h), 0);
  const Quat qz(std::cos(20 * h), 0, 0, std::sin(20 * h));
  const Quat q1 = qz * qy * qx;
  CHECK(std::abs(std::abs(q1.dot(model.arms[0].grasp.q)) - 1.0) < 1e-15);
  CHECK(std::abs(model.arms[0].grasp.q.w() - q1.w()) < 1e-15);

  // The parsed document stays available for the sections other loaders read.
  CHECK(scenario.document.file() == paperScenarioPath());
  CHECK(readScalar(scenario.document.at("object").at("mass")) == 10.0);
}

TEST_CASE("scenario defaults and optional keys", "[io]") {
  ScratchDirectory dir;
  SECTION("gravity defaults to [0, 0, -9.81] and is read when given") {
    const Scenario without = loadEditedScenario(dir, [](YAML::Node& r) { r.remove("gravity"); });
    CHECK(without.model.gravity == Vec3(0.0, 0.0, -9.81));
    const Scenario moon =
        loadEditedScenario(dir, [](YAML::Node& r) { r["gravity"] = yaml("[0, 0, -1.62]"); });
    CHECK(moon.model.gravity == Vec3(0.0, 0.0, -1.62));
  }
  SECTION("arm names default to arm<i+1> and are read when given") {
    const Scenario renamed = loadEditedScenario(dir, [](YAML::Node& r) {
      r["arms"][0].remove("name");
      r["arms"][1]["name"] = "left";
      r["arms"][2].remove("name");
    });
    CHECK(renamed.arm_names == std::vector<std::string>{"arm1", "left", "arm3"});
    CHECK(renamed.model.arms[1].name == "left");
  }
  SECTION("the sections other loaders read are accepted and kept in the document") {
    const Scenario extended = loadEditedScenario(dir, [](YAML::Node& r) {
      r["controller"] = yaml("{rate: 1000}");
      r["environment"] = yaml("{A_f: 2.0e4}");
      r["task"] = yaml("{depth: 2.01}");
      r["simulation"] = yaml("{duration: 200}");
      r["noise"] = yaml("{seed: 1}");
    });
    CHECK(readScalar(extended.document.at("controller").at("rate")) == 1000.0);
    CHECK(extended.document.has("noise"));
  }
  SECTION("zero damping and stiffness are allowed (positive semi-definite)") {
    const Scenario loose = loadEditedScenario(dir, [](YAML::Node& r) {
      r["arms"][0]["impedance"]["damping"] = 0;
      r["arms"][0]["impedance"]["rot_stiffness"] = yaml("[0, 0, 0]");
    });
    CHECK(loose.model.arms[0].damping == Mat3::Zero());
    CHECK(loose.model.arms[0].rot_stiffness == Mat3::Zero());
  }
}

TEST_CASE("matrices: a number is isotropic, a 3-list diagonal, 3 rows full symmetric", "[io]") {
  ScratchDirectory dir;
  const Scenario scenario = loadEditedScenario(dir, [](YAML::Node& r) {
    r["object"]["inertia"] = yaml("[7, 8, 9]");
    r["arms"][0]["impedance"]["inertia"] = yaml("[[2, 0.5, 0], [0.5, 3, 0.25], [0, 0.25, 4]]");
    // Positive semi-definite with a zero eigenvalue (eigenvalues 3, 1, 0): accepted.
    r["arms"][1]["impedance"]["stiffness"] = yaml("[[2, 1, 0], [1, 2, 0], [0, 0, 0]]");
  });
  Mat3 diagonal = Mat3::Zero();
  diagonal.diagonal() << 7, 8, 9;
  CHECK(scenario.model.object.inertia == diagonal);
  Mat3 full_inertia;
  full_inertia << 2, 0.5, 0, 0.5, 3, 0.25, 0, 0.25, 4;
  CHECK(scenario.model.arms[0].inertia == full_inertia);
  Mat3 full_stiffness;
  full_stiffness << 2, 1, 0, 1, 2, 0, 0, 0, 0;
  CHECK(scenario.model.arms[1].stiffness == full_stiffness);
  CHECK(scenario.model.arms[2].stiffness == 2.3 * Mat3::Identity());
}

TEST_CASE("poses: rpy_deg or a quaternion orientation, normalized within 1e-6", "[io]") {
  ScratchDirectory dir;
  // cos/sin of 20 degrees about Z, scaled off unit by 5e-7 (inside the accepted 1e-6).
  const double c = std::cos(std::acos(-1.0) / 18.0), s = std::sin(std::acos(-1.0) / 18.0);
  const double scale = 1.0 + 5e-7;
  const Scenario scenario = loadEditedScenario(dir, [&](YAML::Node& r) {
    YAML::Node grasp = r["arms"][1]["grasp"];
    grasp.remove("rpy_deg");
    grasp["orientation"] =
        yaml("[" + std::to_string(scale * c) + ", 0, 0, " + std::to_string(scale * s) + "]");
  });
  const Quat& q = scenario.model.arms[1].grasp.q;
  CHECK(std::abs(q.norm() - 1.0) < 1e-15);
  CHECK(std::abs(q.w() - c) < 1e-6);
  CHECK(std::abs(q.z() - s) < 1e-6);
  CHECK(q.x() == 0.0);
  CHECK(q.y() == 0.0);
}

TEST_CASE("bad scenario: missing keys", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["object"].remove("mass"); }, "object.mass",
                       "missing key");
  checkScenarioRefused([](YAML::Node& r) { r.remove("object"); }, "object", "missing key");
  checkScenarioRefused([](YAML::Node& r) { r["object"].remove("tool"); }, "object.tool",
                       "missing key");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][1]["impedance"].remove("rot_stiffness"); },
                       "arms[1].impedance.rot_stiffness", "missing key");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][0]["grasp"].remove("position"); },
                       "arms[0].grasp.position", "missing key");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][2]["grasp"].remove("rpy_deg"); },
                       "arms[2].grasp.rpy_deg", "missing key");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][2].remove("impedance"); }, "arms[2].impedance",
                       "missing key");
  checkScenarioTextRefused("object:\n  mass:\n", "object.mass", "expected a number, got nothing");
}

TEST_CASE("bad scenario: wrong types", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["object"]["mass"] = "heavy"; }, "object.mass",
                       "expected a number, got 'heavy'");
  checkScenarioRefused([](YAML::Node& r) { r["object"] = yaml("[1, 2]"); }, "object",
                       "expected a map");
  checkScenarioRefused([](YAML::Node& r) { r["arms"] = yaml("{arm1: 1}"); }, "arms",
                       "expected a list");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][1]["impedance"]["damping"] = yaml("{d: 1}"); },
                       "arms[1].impedance.damping", "expected a number (isotropic)");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][0]["grasp"] = yaml("[1, -1, 1]"); },
                       "arms[0].grasp", "expected a map");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][0]["name"] = yaml("[a, b]"); }, "arms[0].name",
                       "expected a text");
  checkScenarioTextRefused("- 1\n- 2\n", "", "expected a map");
}

TEST_CASE("bad scenario: wrong sizes", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["arms"][0]["grasp"]["position"] = yaml("[1, 2]"); },
                       "arms[0].grasp.position", "expected a list of 3 numbers, got 2 entries");
  checkScenarioRefused([](YAML::Node& r) { r["gravity"] = yaml("[0, 0, -9.81, 0]"); }, "gravity",
                       "expected a list of 3 numbers, got 4 entries");
  checkScenarioRefused([](YAML::Node& r) { r["object"]["inertia"] = yaml("[8, 8]"); },
                       "object.inertia", "got a list of 2");
  checkScenarioRefused(
      [](YAML::Node& r) { r["object"]["inertia"] = yaml("[[8, 0, 0], [0, 8], [0, 0, 8]]"); },
      "object.inertia[1]", "expected a list of 3 numbers, got 2 entries");
  checkScenarioRefused(
      [](YAML::Node& r) { r["object"]["inertia"] = yaml("[[8, 0, 0], 8, [0, 0, 8]]"); },
      "object.inertia[1]", "expected a row of 3 numbers");
}

TEST_CASE("bad scenario: NaN and Inf", "[io][bad-input]") {
  checkScenarioRefused(
      [](YAML::Node& r) { r["object"]["mass"] = std::numeric_limits<double>::quiet_NaN(); },
      "object.mass", "not a finite number");
  checkScenarioRefused([](YAML::Node& r) { r["gravity"] = yaml("[0, 0, .inf]"); }, "gravity[2]",
                       "not a finite number");
  checkScenarioRefused(
      [](YAML::Node& r) { r["arms"][2]["impedance"]["stiffness"] = yaml("[1, -.inf, 1]"); },
      "arms[2].impedance.stiffness[1]", "not a finite number");
  checkScenarioRefused(
      [](YAML::Node& r) { r["arms"][1]["grasp"]["rpy_deg"] = yaml("[0, .nan, 0]"); },
      "arms[1].grasp.rpy_deg[1]", "not a finite number");
}

TEST_CASE("bad scenario: non-positive masses", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["object"]["mass"] = 0; }, "object.mass",
                       "must be positive, got 0");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][2]["impedance"]["mass"] = -1.2; },
                       "arms[2].impedance.mass", "must be positive, got -1.2");
}

TEST_CASE("bad scenario: inertias that are not positive definite", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["object"]["inertia"] = 0; }, "object.inertia",
                       "must be positive definite");
  checkScenarioRefused(
      [](YAML::Node& r) { r["arms"][0]["impedance"]["inertia"] = yaml("[1.3, -1, 1.3]"); },
      "arms[0].impedance.inertia", "must be positive definite, smallest eigenvalue is -1");
  // Symmetric, positive diagonal, but indefinite (eigenvalues 3, -1, 1).
  checkScenarioRefused(
      [](YAML::Node& r) { r["object"]["inertia"] = yaml("[[1, 2, 0], [2, 1, 0], [0, 0, 1]]"); },
      "object.inertia", "must be positive definite, smallest eigenvalue is -1");
}

TEST_CASE("bad scenario: asymmetric matrices", "[io][bad-input]") {
  checkScenarioRefused(
      [](YAML::Node& r) {
        r["arms"][1]["impedance"]["stiffness"] = yaml("[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]");
      },
      "arms[1].impedance.stiffness", "not symmetric");
  checkScenarioRefused(
      [](YAML::Node& r) { r["object"]["inertia"] = yaml("[[8, 0, 0], [0, 8, 1e-3], [0, 0, 8]]"); },
      "object.inertia", "not symmetric");
}

TEST_CASE("bad scenario: negative damping or stiffness", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["arms"][1]["impedance"]["damping"] = -12; },
                       "arms[1].impedance.damping", "must be positive semi-definite");
  checkScenarioRefused(
      [](YAML::Node& r) { r["arms"][0]["impedance"]["rot_stiffness"] = yaml("[5, -5, 5]"); },
      "arms[0].impedance.rot_stiffness", "smallest eigenvalue is -5");
  checkScenarioRefused(
      [](YAML::Node& r) {
        r["arms"][2]["impedance"]["rot_damping"] = yaml("[[1, 2, 0], [2, 1, 0], [0, 0, 1]]");
      },
      "arms[2].impedance.rot_damping", "must be positive semi-definite");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][2]["impedance"]["stiffness"] = -1e-3; },
                       "arms[2].impedance.stiffness", "must be positive semi-definite");
}

TEST_CASE("bad scenario: no arms", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["arms"] = yaml("[]"); }, "arms", "no arms");
  checkScenarioRefused([](YAML::Node& r) { r.remove("arms"); }, "arms", "missing key");
}

TEST_CASE("bad scenario: unknown and repeated keys, repeated arm names", "[io][bad-input]") {
  checkScenarioRefused([](YAML::Node& r) { r["gravty"] = yaml("[0, 0, -9.81]"); }, "gravty",
                       "unknown key");
  checkScenarioRefused([](YAML::Node& r) { r["object"]["inertial"] = 8; }, "object.inertial",
                       "unknown key");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][0]["impedence"] = 1; }, "arms[0].impedence",
                       "unknown key");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][2]["impedance"]["stifness"] = 1; },
                       "arms[2].impedance.stifness", "unknown key");
  checkScenarioRefused([](YAML::Node& r) { r["object"]["tool"]["rpy"] = yaml("[0, 0, 0]"); },
                       "object.tool.rpy", "unknown key");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][2]["name"] = "arm1"; }, "arms[2].name",
                       "arm name 'arm1' is already used by arms[0]");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][0]["name"] = ""; }, "arms[0].name",
                       "must not be empty");
  checkScenarioTextRefused(
      "object: {mass: 10, inertia: 8, tool: {position: [0, 0, 0], rpy_deg: [0, 0, 0]}}\n"
      "object: {mass: 11}\narms: []\n",
      "object", "key given twice");
}

TEST_CASE("bad scenario: orientations", "[io][bad-input]") {
  checkScenarioRefused(
      [](YAML::Node& r) { r["arms"][0]["grasp"]["orientation"] = yaml("[1, 0, 0, 0]"); },
      "arms[0].grasp", "'rpy_deg' or 'orientation', not both");
  checkScenarioRefused(
      [](YAML::Node& r) {
        r["arms"][0]["grasp"].remove("rpy_deg");
        r["arms"][0]["grasp"]["orientation"] = yaml("[0, 0, 0, 0]");
      },
      "arms[0].grasp.orientation", "zero quaternion");
  checkScenarioRefused(
      [](YAML::Node& r) {
        r["object"]["tool"].remove("rpy_deg");
        r["object"]["tool"]["orientation"] = yaml("[1, 0.01, 0, 0]");  // norm 1 + 5e-5
      },
      "object.tool.orientation", "not a unit quaternion");
  checkScenarioRefused([](YAML::Node& r) { r["arms"][1]["grasp"]["rpy_deg"] = yaml("[0, 0]"); },
                       "arms[1].grasp.rpy_deg", "expected a list of 3 numbers");
}

TEST_CASE("bad scenario: unreadable files and YAML syntax errors", "[io][bad-input]") {
  ScratchDirectory dir;
  const std::string missing = dir.path() + "/no_such_scenario.yaml";
  checkInputError(requireInputError([&] { loadScenario(missing); }), missing, "",
                  "cannot open: No such file or directory");
  checkInputError(requireInputError([&] { loadScenario(dir.path()); }), dir.path(), "",
                  "is a directory");
  checkScenarioTextRefused("", "", "the file is empty");
  checkScenarioTextRefused("object: {mass: 10, inertia: 8\narms: []\n", "line 2, column 5",
                           "YAML syntax error");
  checkScenarioTextRefused("object:\n  mass: [10\n", "line 3, column 1", "YAML syntax error");
}
