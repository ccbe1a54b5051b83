// State files for `coop eval`: the paper's moving state loads as written, optional
// disturbances are read, and every class of bad input is refused with file, key and reason.
#include <cmath>

#include "coop/io/eval_state.hpp"
#include "coop/io/scenario.hpp"
#include "test_io_support.hpp"

using namespace coop;
using namespace coop::io;
using namespace coop::io::test;

namespace {

YAML::Node yaml(const std::string& text) {
  return YAML::Load(text);
}

/// The paper's moving state edited by `edit`, loaded for `model` from a scratch file.
template <class Edit>
EvalState loadEditedState(const ScratchDirectory& dir, const CooperativeModel& model, Edit&& edit) {
  YAML::Node root = loadFixtureYaml(paperMovingStatePath());
  edit(root);
  return loadState(dir.writeYaml("state.yaml", root), model);
}

/// The paper's moving state edited by `edit` must be refused for the paper's model naming `key`
/// and `reason_part`.
template <class Edit>
void checkStateRefused(Edit&& edit, const std::string& key, const std::string& reason_part) {
  const Scenario scenario = loadScenario(paperScenarioPath());
  ScratchDirectory dir;
  YAML::Node root = loadFixtureYaml(paperMovingStatePath());
  edit(root);
  const std::string file = dir.writeYaml("bad_state.yaml", root);
  checkInputError(requireInputError([&] { loadState(file, scenario.model); }), file, key,
                  reason_part);
}

Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  Vec6 v;
  v << a, b, c, d, e, f;
  return v;
}

}  // namespace

TEST_CASE("the paper's moving state loads as written", "[io]") {
  const Scenario scenario = loadScenario(paperScenarioPath());
  const EvalState state = loadState(paperMovingStatePath(), scenario.model);
  CHECK(state.path == paperMovingStatePath());
  CHECK(state.object.pose.p == Vec3(2.05, -1.97, -2.02));
  const Vec4 written(0.996306620476, 0.052305597522, -0.043604666385, 0.052305597522);
  CHECK((quatToWxyz(state.object.pose.q) - written.normalized()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(state.object.twist == vec6(0.1, -0.05, 0.02, 0.3, -0.2, 0.5));
  CHECK(state.input.desired.pose.p == Vec3(2, -2, -2));
  CHECK(quatToWxyz(state.input.desired.pose.q) == Vec4(1, 0, 0, 0));
  CHECK(state.input.desired.twist == vec6(0.1, 0, 0, 0, 0, 0.1));
  CHECK(state.input.desired.acceleration == vec6(0.2, 0, -0.1, 0, 0.1, 0));
  REQUIRE(state.input.arm_wrenches.size() == 3);
  CHECK(state.input.arm_wrenches[0] == vec6(1, 2, 32.7, 0.1, 0, 0));
  CHECK(state.input.arm_wrenches[1] == vec6(-1, 0, 32.7, 0, 0.2, 0));
  CHECK(state.input.arm_wrenches[2] == vec6(0, -2, 32.7, 0, 0, -0.1));
  CHECK(state.input.tool_wrench == vec6(-20, 4, 0, 0, 2, 0));
  CHECK(state.input.object_disturbance == Vec6::Zero());
  REQUIRE(state.input.arm_disturbances.size() == 3);
  for (const Vec6& d : state.input.arm_disturbances) CHECK(d == Vec6::Zero());
}

TEST_CASE("state: optional disturbances and rpy_deg orientations are read", "[io]") {
  const Scenario scenario = loadScenario(paperScenarioPath());
  ScratchDirectory dir;
  const EvalState state = loadEditedState(dir, scenario.model, [](YAML::Node& r) {
    r["object_disturbance"] = yaml("[1, 2, 3, 4, 5, 6]");
    r["arm_disturbances"] = yaml("[[1, 0, 0, 0, 0, 0], [0, 2, 0, 0, 0, 0], [0, 0, 3, 0, 0, 0]]");
    r["desired"].remove("orientation");
    r["desired"]["rpy_deg"] = yaml("[0, 0, 90]");
  });
  CHECK(state.input.object_disturbance == vec6(1, 2, 3, 4, 5, 6));
  CHECK(state.input.arm_disturbances[2] == vec6(0, 0, 3, 0, 0, 0));
  const double half = std::sqrt(0.5);
  CHECK((quatToWxyz(state.input.desired.pose.q) - Vec4(half, 0, 0, half)).norm() < 1e-15);
}

TEST_CASE("state: a quaternion within 1e-6 of unit norm is normalized", "[io]") {
  const Scenario scenario = loadScenario(paperScenarioPath());
  ScratchDirectory dir;
  const EvalState state = loadEditedState(dir, scenario.model, [](YAML::Node& r) {
    r["desired"]["orientation"] = yaml("[0.0, 0.0, 0.0000009, 1.0]");  // norm 1 + 4e-13
    r["object"]["orientation"] = yaml("[1.0000008, 0, 0, 0]");
  });
  CHECK(quatToWxyz(state.object.pose.q) == Vec4(1, 0, 0, 0));
  CHECK(std::abs(state.input.desired.pose.q.norm() - 1.0) < 1e-15);
}

TEST_CASE("bad state: wrench count not equal to the arm count", "[io][bad-input]") {
  checkStateRefused(
      [](YAML::Node& r) { r["arm_wrenches"] = yaml("[[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, 0, 0]]"); },
      "arm_wrenches", "expected a list of 3 wrenches");
  checkStateRefused([](YAML::Node& r) { r["arm_disturbances"] = yaml("[[0, 0, 1, 0, 0, 0]]"); },
                    "arm_disturbances", "got 1 entries");
  // The same (good) state against a one-arm scenario.
  ScratchDirectory dir;
  YAML::Node one_arm = loadFixtureYaml(paperScenarioPath());
  one_arm["arms"].remove(2);
  one_arm["arms"].remove(1);
  const Scenario scenario = loadScenario(dir.writeYaml("one_arm.yaml", one_arm));
  REQUIRE(scenario.model.numArms() == 1);
  checkInputError(requireInputError([&] { loadState(paperMovingStatePath(), scenario.model); }),
                  paperMovingStatePath(), "arm_wrenches", "expected a list of 1 wrenches");
}

TEST_CASE("bad state: missing keys, wrong types and sizes, NaN, unknown keys", "[io][bad-input]") {
  checkStateRefused([](YAML::Node& r) { r["desired"].remove("angular_acceleration"); },
                    "desired.angular_acceleration", "missing key");
  checkStateRefused([](YAML::Node& r) { r.remove("tool_wrench"); }, "tool_wrench", "missing key");
  checkStateRefused([](YAML::Node& r) { r["object"].remove("orientation"); }, "object.rpy_deg",
                    "missing key (give 'rpy_deg'");
  checkStateRefused([](YAML::Node& r) { r["object"]["velocity"] = "fast"; }, "object.velocity",
                    "expected a list of 3 numbers, got 'fast'");
  checkStateRefused([](YAML::Node& r) { r["arm_wrenches"][1] = yaml("[1, 2, 3, 4, 5]"); },
                    "arm_wrenches[1]", "expected a list of 6 numbers, got 5 entries");
  checkStateRefused([](YAML::Node& r) { r["tool_wrench"][3] = ".nan"; }, "tool_wrench[3]",
                    "not a finite number");
  checkStateRefused([](YAML::Node& r) { r["desired"]["velocity"][0] = "-.inf"; },
                    "desired.velocity[0]", "not a finite number");
  checkStateRefused([](YAML::Node& r) { r["tool_wrenches"] = r["tool_wrench"]; }, "tool_wrenches",
                    "unknown key");
  checkStateRefused([](YAML::Node& r) { r["desired"]["angular_acceleraton"] = yaml("[0, 0, 0]"); },
                    "desired.angular_acceleraton", "unknown key");
}

TEST_CASE("bad state: zero and non-unit quaternions", "[io][bad-input]") {
  checkStateRefused([](YAML::Node& r) { r["object"]["orientation"] = yaml("[0, 0, 0, 0]"); },
                    "object.orientation", "zero quaternion");
  checkStateRefused([](YAML::Node& r) { r["desired"]["orientation"] = yaml("[1, 0, 0, 0.1]"); },
                    "desired.orientation", "not a unit quaternion [w, x, y, z]: its norm is");
  // Just beyond the accepted 1e-6.
  checkStateRefused(
      [](YAML::Node& r) { r["object"]["orientation"] = yaml("[1.0000011, 0, 0, 0]"); },
      "object.orientation", "not a unit quaternion");
  checkStateRefused([](YAML::Node& r) { r["object"]["orientation"] = yaml("[1, 0, 0]"); },
                    "object.orientation", "expected a list of 4 numbers, got 3 entries");
}

TEST_CASE("bad state: unreadable file", "[io][bad-input]") {
  const Scenario scenario = loadScenario(paperScenarioPath());
  ScratchDirectory dir;
  const std::string missing = dir.path() + "/no_such_state.yaml";
  checkInputError(requireInputError([&] { loadState(missing, scenario.model); }), missing, "",
                  "cannot open");
  const std::string broken = dir.writeText("broken.yaml", "object: [1, 2\n");
  const InputError syntax = requireInputError([&] { loadState(broken, scenario.model); });
  CHECK(syntax.file() == broken);
  CHECK_THAT(syntax.key(), Catch::Matchers::StartsWith("line "));
  CHECK_THAT(syntax.reason(), Catch::Matchers::StartsWith("YAML syntax error"));
}
