// The scenario templates of fixtures/templates (a floor, a tilted wall, a 2-arm carry): each
// loads, gives no sanity warning, runs on both plants with the same result, and passes its
// acceptance; the floor's approach ends by its condition (in contact) and the normal axis then
// switches to force control. The outputs: the per-arm columns of trajectory.csv (sum G_i h_i^d
// is the commanded object wrench, the EE pose the object pose composed with the grasp, h_i the
// plant's) and the {C} columns (the world columns seen from {C}) as written to the file.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "coop/model/grasp.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "test_control_support.hpp"

using namespace coop;
using namespace coop::sim;
using namespace coop::sim::test;
namespace fs = std::filesystem;

namespace {

/// Runs `s` on `kind` for `duration` and writes its trajectory.csv; returns the columns.
CsvColumns writtenColumns(const ClosedLoopScenario& s, PlantKind kind, double duration,
                          const std::string& name) {
  const Recorded r = run(s, kind, duration);
  REQUIRE(r.result.complete);
  const fs::path path = fs::temp_directory_path() / ("coop_columns_" + name + ".csv");
  writeTrajectoryCsv(path.string(), s, r.result, RunDescription{name});
  CsvColumns c = readCsvColumns(path.string());
  fs::remove(path);
  REQUIRE(c.rows() == r.result.samples.size());
  return c;
}

Vec6 wrenchAt(const CsvColumns& c, const std::string& prefix, std::size_t k) {
  static const char* names[6] = {"fx", "fy", "fz", "tx", "ty", "tz"};
  Vec6 h;
  for (int j = 0; j < 6; ++j) h[j] = c[prefix + names[j]][k];
  return h;
}

Vec3 vec3At(const CsvColumns& c, const std::string& x, const std::string& y, const std::string& z,
            std::size_t k) {
  return Vec3(c[x][k], c[y][k], c[z][k]);
}

}  // namespace

TEST_CASE("Templates: load, no sanity warning, both plants agree, acceptance",
          "[control][sim][templates]") {
  // Short runs on both plants (long enough for contact on the floor and the wall).
  const std::vector<std::pair<const char*, double>> cases = {
      {"floor_press.yaml", 1.5}, {"tilted_wall.yaml", 1.2}, {"carry_2arms.yaml", 1.0}};
  for (const auto& [name, duration] : cases) {
    INFO(name);
    const ClosedLoopScenario s = loadClosedLoopScenario(fixture(std::string("templates/") + name));
    const std::vector<std::string> warnings = sanityWarnings(s);
    for (const std::string& w : warnings) INFO(w);
    CHECK(warnings.empty());
    const Recorded a = run(s, PlantKind::Reduced, duration);
    const Recorded b = run(s, PlantKind::Reference, duration);
    REQUIRE(a.result.complete);
    REQUIRE(b.result.complete);
    const Agreement g = agreement(a, b);
    CHECK(g.position < 1e-6);
    CHECK(g.wrench < 1e-4);
    if (s.environment_type != ContactType::None) CHECK(g.max_wrench > 0.1);
    const Recorded full = run(s, PlantKind::Reduced, -1.0);
    REQUIRE(full.result.complete);
    for (const AcceptanceCheck& c : acceptanceChecks(s, full.result)) {
      INFO(c.name << " = " << c.value << " (limit " << c.limit << ")");
      CHECK(c.pass);
    }
  }
}

TEST_CASE("Floor template: the approach ends in contact, then y is force-controlled",
          "[control][sim][templates][until]") {
  const ClosedLoopScenario s = loadClosedLoopScenario(fixture("templates/floor_press.yaml"));
  const control::SegmentEndCondition& until = s.waypoints.segments[0].until;
  REQUIRE(until.kind == control::SegmentEndCondition::Kind::Above);
  const Recorded r = run(s, PlantKind::Reduced, -1.0);
  REQUIRE(r.result.complete);
  REQUIRE(r.result.metrics.legs.size() == 4);
  const double switch_time = r.result.metrics.legs[1].start;
  CHECK(switch_time < s.simulation.start_time + s.waypoints.segments[0].duration - 0.1);
  // The first period with ^C y above the threshold is the switch; the one before is not.
  std::size_t k = 0;
  while (r.steps[k].t < switch_time - 1e-12) ++k;
  REQUIRE(k > 0);
  CHECK(r.steps[k].tool_position_C.y() > until.value);
  CHECK(r.steps[k - 1].tool_position_C.y() <= until.value);
  CHECK(r.steps[k - 1].force_axes == 0);
  CHECK(r.steps[k].force_axes == 2);
  // In contact from then on, pressing with 10 N once settled; the slide reached 0.2 m.
  for (const TrajectorySample& row : r.steps)
    if (row.t > switch_time + 0.5) CHECK(row.tool_wrench_C[1] == Approx(10.0).margin(0.2));
  CHECK(r.steps.back().tool_position_C.x() == Approx(0.2).margin(s.acceptance.path_tolerance));
}

TEST_CASE("trajectory.csv per-arm columns: h_i^d, h_i and the EE pose", "[control][output]") {
  const ClosedLoopScenario s = loadClosedLoopScenario(fixture("templates/tilted_wall.yaml"));
  REQUIRE_FALSE(s.controller_model);
  const int n = s.model.numArms();
  const CsvColumns reduced = writtenColumns(s, PlantKind::Reduced, 1.2, "arms_reduced");
  const CsvColumns reference = writtenColumns(s, PlantKind::Reference, 1.2, "arms_reference");
  // The existing columns come first, unchanged in order; the appended ones after force_axes.
  const auto at = [&](const std::string& name) {
    return std::find(reduced.names.begin(), reduced.names.end(), name) - reduced.names.begin();
  };
  CHECK(at("t") == 0);
  CHECK(at("object_cmd_fx") == at("force_axes") + 1);
  CHECK(at("arm1_hd_fx") == at("object_cmd_tz") + 1);
  CHECK(static_cast<int>(reduced.names.size()) == at("force_axes") + 1 + 6 + 19 * n);
  double worst_sum = 0.0, worst_internal = 0.0, worst_pose = 0.0, worst_h = 0.0, h_max = 0.0;
  for (std::size_t k = 0; k < reduced.rows(); ++k) {
    Pose x_WO;
    x_WO.p = vec3At(reduced, "object_x", "object_y", "object_z", k);
    x_WO.q = quatFromWxyz(reduced["object_qw"][k], reduced["object_qx"][k], reduced["object_qy"][k],
                          reduced["object_qz"][k]);
    std::vector<Vec3> p_oi;
    VecX h_d(6 * n), scratch(6 * n);
    for (int i = 0; i < n; ++i) {
      const std::string arm = "arm" + std::to_string(i + 1) + "_";
      p_oi.push_back(x_WO.q * s.model.arms[i].grasp.p);
      h_d.segment<6>(6 * i) = wrenchAt(reduced, arm + "hd_", k);
      // EE pose = x_WO composed with the grasp pose.
      const Pose ee = composePose(x_WO, s.model.arms[i].grasp);
      const Vec3 p = vec3At(reduced, arm + "x", arm + "y", arm + "z", k);
      const Quat q = quatFromWxyz(reduced[arm + "qw"][k], reduced[arm + "qx"][k],
                                  reduced[arm + "qy"][k], reduced[arm + "qz"][k]);
      worst_pose = std::max({worst_pose, (p - ee.p).norm(), q.angularDistance(ee.q)});
      // h_i of the two plants (independent: the reduced model's and Simbody's weld reactions).
      // Not on the first row: there Simbody's cached realization of the initial state still
      // holds the inputs from before the first control step (internal_meas shows the same).
      const Vec6 h = wrenchAt(reduced, arm + "h_", k), h_ref = wrenchAt(reference, arm + "h_", k);
      if (k > 0) worst_h = std::max(worst_h, (h - h_ref).norm());
      h_max = std::max(h_max, h.norm());
    }
    // sum_i G_i h_i^d = h_o^t (Eq. 23 distributes h_o^t exactly), and the internal part is
    // the internal_cmd column.
    const Vec6 h_o = wrenchAt(reduced, "object_cmd_", k);
    worst_sum =
        std::max(worst_sum, (applyGraspMatrix(p_oi, h_d) - h_o).norm() / (1.0 + h_o.norm()));
    applyInternalWrenchProjector(p_oi, h_d, scratch);
    worst_internal =
        std::max(worst_internal, std::abs(scratch.norm() - reduced["internal_cmd"][k]));
  }
  CHECK(worst_sum < 1e-9);
  CHECK(worst_internal < 1e-8);
  CHECK(worst_pose < 1e-9);
  CHECK(h_max > 1.0);
  CHECK(worst_h < 1e-4);
}

TEST_CASE("trajectory.csv {C} columns are the world columns seen from {C} (45-degree wall)",
          "[control][output]") {
  const ClosedLoopScenario s = loadClosedLoopScenario(taskFixture("wall45_circle_4arms.yaml"));
  const Pose& x_WC = s.controller.constraint_frame;
  const Mat3 R_WC = x_WC.q.toRotationMatrix();
  REQUIRE(std::abs(R_WC(1, 1) - std::sqrt(0.5)) < 1e-12);  // tilted: a wrong transform shows
  const CsvColumns c = writtenColumns(s, PlantKind::Reduced, 2.0, "wall45");
  double worst_p = 0.0, worst_f = 0.0, worst_m = 0.0, worst_r = 0.0, worst_e = 0.0, f_max = 0.0;
  for (std::size_t k = 0; k < c.rows(); ++k) {
    const Vec3 p_W = vec3At(c, "tool_x", "tool_y", "tool_z", k);
    const Vec3 p_C = vec3At(c, "tool_x_C", "tool_y_C", "tool_z_C", k);
    worst_p = std::max(worst_p, (p_C - R_WC.transpose() * (p_W - x_WC.p)).norm());
    const Vec6 f_W = wrenchAt(c, "tool_", k);
    Vec6 tool_C, meas_C, ref_C;
    static const char* names[6] = {"fx", "fy", "fz", "tx", "ty", "tz"};
    for (int j = 0; j < 6; ++j) {
      tool_C[j] = c[std::string("tool_") + names[j] + "_C"][k];
      meas_C[j] = c[std::string("meas_") + names[j] + "_C"][k];
      ref_C[j] = c[std::string("ref_") + names[j] + "_C"][k];
    }
    worst_f = std::max(worst_f, (tool_C - unrotateSpatial(R_WC, SpatialForce(f_W))).norm());
    worst_m = std::max(
        worst_m, (meas_C - unrotateSpatial(R_WC, SpatialForce(wrenchAt(c, "meas_", k)))).norm());
    const Vec3 ref_W = vec3At(c, "ref_fx", "ref_fy", "ref_fz", k);
    worst_r = std::max(worst_r, (ref_W - R_WC * ref_C.head<3>()).norm());
    const Vec3 ref_p_C = vec3At(c, "ref_x_C", "ref_y_C", "ref_z_C", k);
    const Vec3 err_C = vec3At(c, "err_x_C", "err_y_C", "err_z_C", k);
    worst_e = std::max({worst_e, (err_C - (p_C - ref_p_C)).norm(),
                        std::abs(c["ref_y"][k] - (x_WC.p + R_WC * ref_p_C).y())});
    f_max = std::max(f_max, f_W.head<3>().norm());
  }
  CHECK(f_max > 1.0);  // in contact: the force columns are not all zero
  CHECK(worst_p < 1e-9);
  CHECK(worst_f < 1e-8);
  CHECK(worst_m < 1e-8);
  CHECK(worst_r < 1e-8);
  CHECK(worst_e < 1e-9);
}
