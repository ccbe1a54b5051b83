// `coop verify SCENARIO` on a user's system (verification/lib user_system.hpp): the checks run
// on the system of fixtures/verify/two_arms.yaml and pass; the same checks with a wrong model
// under test (the reduced-model code evaluated with a perturbed model, the independent solvers
// with the scenario's) fail where they compare against an independent solver; SHA-256 against
// the FIPS 180-4 vectors.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include "coop/io/sha256.hpp"
#include "coop/verification/check.hpp"
#include "coop/verification/checks.hpp"
#include "coop/verification/data_directory.hpp"
#include "coop/verification/user_system.hpp"

using namespace coop;
using namespace coop::verification;

namespace {

CheckContext userContext(const UserSystem& system) {
  CheckContext c;
  c.quick = true;
  c.seed = 20240615;
  c.system = std::make_shared<const UserSystem>(system);
  return c;
}

void show(const CheckResult& r) {
  std::cout << "[" << r.name << "] " << r.verdict() << " worst " << r.worst_error << " " << r.unit
            << " (tolerance " << r.tolerance << ", " << r.samples << " samples) at " << r.worst_at
            << "\n";
}

/// The scenario's system with the object's mass 1 % off in the model under test.
UserSystem withWrongMass(UserSystem system) {
  const CooperativeModel& m = system.scenario.model;
  ObjectParameters object = m.object;
  object.mass *= 1.01;
  system.model_under_test = makeCooperativeModel(object, m.arms, m.gravity);
  return system;
}

}  // namespace

TEST_CASE("verify: SHA-256 of the FIPS 180-4 test vectors", "[verify][sha256]") {
  CHECK(io::sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(io::sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(io::sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(io::sha256Hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // 55 and 56 bytes: the padding needs one more block.
  CHECK(io::sha256Hex(std::string(55, 'a')) ==
        "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  CHECK(io::sha256Hex(std::string(56, 'a')) ==
        "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
}

TEST_CASE("verify: the model checks pass on a user's 2-arm system", "[verify][user]") {
  const UserSystem system = loadUserSystem(fixturePath("verify/two_arms.yaml"));
  REQUIRE(system.scenario.model.numArms() == 2);
  CHECK(system.sha256.size() == 64);
  const CheckContext context = userContext(system);
  for (auto check : {checkReducedVsNewtonEuler, checkReducedVsReference, checkCoriolisSkewSymmetry,
                     checkAppendixB, checkToolJacobian, checkGraspMatrix, checkEnergyConservation,
                     checkPassivity}) {
    const CheckResult r = check(context);
    show(r);
    CHECK(r.samples > 0);
    CHECK(r.passed);
    CHECK_FALSE(r.not_applicable);
  }
  const CheckResult theorem1 = checkTheorem1Regulation(context);
  CHECK(theorem1.not_applicable);
  CHECK(theorem1.passed);
  CHECK_THAT(theorem1.notes.front(), Catch::Matchers::Contains("not a regulation"));
}

TEST_CASE("verify: the checks follow the scenario's task (Theorem 1, acceptance, rows)",
          "[verify][user]") {
  // A waypoint task in position control is a regulation: Theorem 1 runs on its system.
  const UserSystem regulation = loadUserSystem(fixturePath("verify/regulation_2arms.yaml"));
  const CheckResult theorem1 = checkTheorem1Regulation(userContext(regulation));
  show(theorem1);
  CHECK_FALSE(theorem1.not_applicable);
  CHECK(theorem1.samples > 0);
  CHECK(theorem1.passed);
  // The states are drawn over the task's workspace: the bounding box of its reference path.
  CHECK(regulation.position_spread == Approx(0.1));      // a 0.1 m lift: the floor of 0.1 m
  CHECK(regulation.wrench_scale == Approx(4.0 * 9.81));  // no force reference: the weight
  {
    std::ifstream in(fixturePath("verify/regulation_2arms.yaml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string lift = "position: [0, -1.1, 0]";
    REQUIRE(text.find(lift) != std::string::npos);
    text.replace(text.find(lift), lift.size(), "position: [0.8, -1.1, 0.3]");
    const std::string path =
        (std::filesystem::temp_directory_path() / "coop_verify_user_wide.yaml").string();
    std::ofstream(path) << text;
    CHECK(loadUserSystem(path).position_spread == Approx(0.4).epsilon(1e-9));  // 0.8 m / 2
    std::filesystem::remove(path);
  }
  // A waypoint task with a force axis is hybrid force/position control: not applicable.
  const UserSystem press = loadUserSystem(fixturePath("tasks/floor_press_2arms.yaml"));
  const CheckResult not_applicable = checkTheorem1Regulation(userContext(press));
  CHECK(not_applicable.not_applicable);
  CHECK_THAT(not_applicable.notes.front(), Catch::Matchers::Contains("selects a force axis"));
  CHECK(press.wrench_scale == Approx(5.0 * 9.81));  // the weight is above the 10 N press

  // The acceptance claims are the waypoint task's (as `coop simulate` judges them), and the
  // rows describe its task, not a raster.
  const CheckResult acceptance = checkPaperClaims(userContext(press));
  show(acceptance);
  CHECK(acceptance.name == "acceptance");
  CHECK(acceptance.passed);
  std::vector<std::string> rows;
  for (const ResultRow& row : acceptance.rows) rows.push_back(row.quantity);
  for (const char* claim : {"position_settling_time", "force_error_after_switch", "path_error",
                            "max ^C position error on the position axes"})
    CHECK(std::find(rows.begin(), rows.end(), claim) != rows.end());
  for (const char* raster : {"y_settling_time", "path_z_step", "raster extents ^C x, z"})
    CHECK(std::find(rows.begin(), rows.end(), raster) == rows.end());
  // Its figures are the task figures in {C}, not the paper's Fig. 7-14 (when gnuplot draws).
  for (const Figure& f : acceptance.figures) CHECK(f.id.rfind("fig", 0) != 0);
}

TEST_CASE("verify: a wrong model under test fails the comparisons with independent solvers",
          "[verify][user]") {
  const UserSystem system = withWrongMass(loadUserSystem(fixturePath("verify/two_arms.yaml")));
  const CheckContext context = userContext(system);
  // Against the Newton-Euler solve and Simbody, both with the scenario's true mass: fail.
  for (auto check : {checkReducedVsNewtonEuler, checkReducedVsReference}) {
    const CheckResult r = check(context);
    show(r);
    CHECK_FALSE(r.passed);
    CHECK(r.worst_error > 1e-4);
  }
  // The closed loop on the reduced plant (the wrong model) against the reference plant (the
  // scenario's): the tool's {C} position and wrench differ by far more than the tolerances.
  const CheckResult plants = checkClosedLoopPlants(context);
  show(plants);
  CHECK_FALSE(plants.passed);
  CHECK(plants.worst_error > 10.0);
  // Self-consistency of the model (its own H and C) does not see a wrong parameter: it passes.
  const CheckResult skew = checkCoriolisSkewSymmetry(context);
  show(skew);
  CHECK(skew.passed);
}
