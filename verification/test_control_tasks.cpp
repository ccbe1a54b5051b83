// Tasks and contact models beyond the paper's raster: the waypoint supervisor's references
// (quintic time law, consistent feed-forward, force-axis switches), the spring-damper contact
// law, the {C} columns of the trajectory, and the fixtures of fixtures/tasks (2 arms pressing
// on a floor, 4 anisotropic arms on a 45-degree wall, the paper case with a 10 % mass error in
// the controller's model, 2 arms following a trajectory CSV on a floor): both plants agree, and
// the task-aware acceptance holds; waypoint segments ended by a condition on the tool position.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coop/control/environment.hpp"
#include "coop/control/task.hpp"
#include "coop/io/input_error.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "test_control_support.hpp"

using namespace coop;
using namespace coop::sim;
using namespace coop::sim::test;

namespace {

control::WaypointTaskParameters twoSegments() {
  control::WaypointTaskParameters p;
  control::WaypointSegment a;
  a.duration = 2.0;
  a.position = Vec3(0.4, -0.2, 0.1);
  a.orientation = quatFromRpyDeg(Vec3(20, -10, 30));
  a.wrench << 0, 3, 0, 0, 0, 0;
  control::WaypointSegment b;
  b.duration = 1.0;
  b.sets_position = false;
  b.orientation = Quat::Identity();
  b.wrench << 0, 7, 0, 0, 0, 0;
  b.sets_force_axes = true;
  b.force_axes = {false, true, false, false, false, false};
  p.segments = {a, b};
  return p;
}

}  // namespace

TEST_CASE("Quintic time law: ends at rest, derivatives consistent", "[control][task]") {
  using control::quinticTimeLaw;
  CHECK(quinticTimeLaw(0.0)[0] == 0.0);
  CHECK(quinticTimeLaw(1.0)[0] == 1.0);
  CHECK(quinticTimeLaw(0.5)[0] == Approx(0.5));
  for (double e : {1e-9, 1.0 - 1e-9}) {
    CHECK(std::abs(quinticTimeLaw(e)[1]) < 1e-6);
    CHECK(std::abs(quinticTimeLaw(e)[2]) < 1e-6);
  }
  const double h = 1e-6;
  for (double tau : {0.1, 0.3, 0.5, 0.8}) {
    const auto m = quinticTimeLaw(tau - h), c = quinticTimeLaw(tau), p = quinticTimeLaw(tau + h);
    CHECK(c[1] == Approx((p[0] - m[0]) / (2 * h)).epsilon(1e-7));
    CHECK(c[2] == Approx((p[1] - m[1]) / (2 * h)).epsilon(1e-6).margin(1e-6));
  }
}

TEST_CASE("Waypoint supervisor: references, feed-forward and switch events", "[control][task]") {
  Pose start;
  start.p = Vec3(0.1, 0.0, -0.05);
  start.q = quatFromRpyDeg(Vec3(0, 5, 0));
  const control::AxisSelection none{};
  control::WaypointTaskSupervisor sup(twoSegments(), 1.0, start, none);
  Motion tool;  // unused by the waypoint supervisor
  // Midpoint of segment 0: halfway (quintic s(1/2) = 1/2).
  CHECK_FALSE(sup.update(2.0, tool));
  CHECK((sup.reference().pose.p - (start.p + 0.5 * (Vec3(0.4, -0.2, 0.1) - start.p))).norm() <
        1e-12);
  CHECK(sup.reference().wrench[1] == 3.0);
  CHECK(sup.forceAxes() == none);
  // Velocity and acceleration feed-forward: the derivatives of pose and velocity.
  const double h = 1e-5;
  for (double t : {1.3, 2.0, 2.6}) {
    control::WaypointTaskSupervisor a(twoSegments(), 1.0, start, none),
        b(twoSegments(), 1.0, start, none), c(twoSegments(), 1.0, start, none);
    a.update(t - h, tool);
    b.update(t, tool);
    c.update(t + h, tool);
    const Vec3 v_fd = (c.reference().pose.p - a.reference().pose.p) / (2 * h);
    const Vec3 w_fd =
        orientationError(c.reference().pose.q, a.reference().pose.q) / (2 * h);  // small angles
    const Vec6 acc_fd = (c.reference().twist - a.reference().twist) / (2 * h);
    INFO("t = " << t);
    CHECK((b.reference().twist.head<3>() - v_fd).norm() < 1e-8);
    CHECK((b.reference().twist.tail<3>() - w_fd).norm() < 1e-6);
    CHECK((b.reference().acceleration - acc_fd).norm() < 1e-6);
  }
  // End of segment 0: at the target, at rest; the switch to segment 1 is an event with the
  // new selection and wrench; segment 1 keeps the position and rotates back to identity.
  CHECK(sup.update(3.0, tool));
  CHECK(sup.legIndex() == 1);
  CHECK(sup.forceAxes()[1]);
  CHECK(sup.reference().wrench[1] == 7.0);
  CHECK((sup.reference().pose.p - Vec3(0.4, -0.2, 0.1)).norm() < 1e-12);
  CHECK(sup.reference().twist.norm() < 1e-12);
  CHECK_FALSE(sup.update(3.5, tool));
  CHECK((sup.reference().pose.p - Vec3(0.4, -0.2, 0.1)).norm() < 1e-12);
  sup.update(10.0, tool);  // after the last segment: holds its end
  CHECK(std::abs(sup.reference().pose.q.angularDistance(Quat::Identity())) < 1e-12);
  CHECK(sup.reference().twist.norm() == 0.0);
}

TEST_CASE("Spring-damper contact law", "[control][environment]") {
  Pose surface;
  surface.p = Vec3(0.1, 0.2, 0.3);
  surface.q = quatFromRpyDeg(Vec3(-45, 10, 0));
  const Mat3 R = surface.q.toRotationMatrix();
  control::SpringDamperParameters p;
  p.stiffness = 1000.0;
  p.damping = 30.0;
  auto wrenchC = [&](const control::SpringDamperParameters& q, const Vec3& p_C, const Vec3& v_C) {
    const SpatialForce h =
        control::SpringDamperContact(surface, q).toolWrench(surface.p + R * p_C, R * v_C);
    CHECK(h.tail<3>().norm() == 0.0);
    return Vec3(R.transpose() * h.head<3>());
  };
  // Above the surface: nothing.
  CHECK(wrenchC(p, Vec3(0.1, -0.01, 0.0), Vec3(1, 1, 1)).norm() == 0.0);
  // In contact: h_e = (k d + c d') e_y (the tool pushes into the material).
  Vec3 h = wrenchC(p, Vec3(0.0, 0.004, 0.0), Vec3(0.0, 0.05, 0.0));
  CHECK(h.y() == Approx(1000.0 * 0.004 + 30.0 * 0.05));
  CHECK(std::abs(h.x()) + std::abs(h.z()) < 1e-12);
  // Unilateral: pulling out fast, the surface does not pull.
  CHECK(wrenchC(p, Vec3(0.0, 0.004, 0.0), Vec3(0.0, -1.0, 0.0)).norm() < 1e-12);
  // Viscous friction: b v_t on the environment.
  control::SpringDamperParameters v = p;
  v.friction = control::FrictionLaw::Viscous;
  v.viscous_friction = 20.0;
  h = wrenchC(v, Vec3(0.0, 0.004, 0.0), Vec3(0.1, 0.0, -0.2));
  CHECK(h.x() == Approx(2.0));
  CHECK(h.z() == Approx(-4.0));
  CHECK(h.y() == Approx(4.0));
  // Regularized Coulomb: mu lambda v_t / sqrt(|v_t|^2 + v_s^2).
  control::SpringDamperParameters c = p;
  c.friction = control::FrictionLaw::Coulomb;
  c.friction_coefficient = 0.3;
  c.slip_velocity = 0.01;
  const Vec3 vt(0.03, 0.0, 0.04);
  h = wrenchC(c, Vec3(0.0, 0.004, 0.0), vt);
  const double lambda = 4.0;
  CHECK(h.x() == Approx(0.3 * lambda * 0.03 / std::sqrt(0.05 * 0.05 + 1e-4)));
  CHECK(h.z() == Approx(0.3 * lambda * 0.04 / std::sqrt(0.05 * 0.05 + 1e-4)));
}

TEST_CASE("Task fixtures: both plants agree", "[control][sim][tasks]") {
  // Long enough to cover contact (the floor: the approach, touch-down and the force switch).
  const std::vector<std::pair<const char*, double>> cases = {{"floor_press_2arms.yaml", 1.5},
                                                             {"wall45_circle_4arms.yaml", 1.2},
                                                             {"paper_mass_error.yaml", 0.3},
                                                             {"trajectory_line_2arms.yaml", 2.0}};
  for (const auto& [name, duration] : cases) {
    INFO(name);
    const ClosedLoopScenario s = loadClosedLoopScenario(taskFixture(name));
    const Recorded a = run(s, PlantKind::Reduced, duration);
    const Recorded b = run(s, PlantKind::Reference, duration);
    REQUIRE(a.result.complete);
    REQUIRE(b.result.complete);
    const Agreement g = agreement(a, b);
    CHECK(g.position < 1e-6);
    CHECK(g.wrench < 1e-4);
    CHECK(g.max_wrench > 0.1);  // in contact: the comparison covers the contact law
  }
}

TEST_CASE("Floor press: acceptance, {C} columns and the contact law in the loop",
          "[control][sim][tasks]") {
  const ClosedLoopScenario s = loadClosedLoopScenario(taskFixture("floor_press_2arms.yaml"));
  REQUIRE(s.task_type == TaskType::Waypoints);
  REQUIRE(s.environment_type == ContactType::SpringDamper);
  const Recorded r = run(s, PlantKind::Reduced, -1.0);
  REQUIRE(r.result.complete);
  for (const AcceptanceCheck& c : acceptanceChecks(s, r.result)) {
    INFO(c.name << " = " << c.value << " (limit " << c.limit << ")");
    CHECK(c.pass);
  }
  REQUIRE(r.result.metrics.legs.size() == 5);
  const Pose& x_WC = s.controller.constraint_frame;
  const Mat3 R_WC = x_WC.q.toRotationMatrix();
  const control::SpringDamperParameters& k = s.spring_damper;
  int pressed = 0;
  for (const TrajectorySample& row : r.steps) {
    // {C} columns are the world ones seen from {C}.
    CHECK((row.tool_position_C - R_WC.transpose() * (row.tool_position - x_WC.p)).norm() < 1e-12);
    CHECK((row.tool_wrench_C - unrotateSpatial(R_WC, SpatialForce(row.tool_wrench))).norm() < 1e-9);
    CHECK(
        (row.reference_wrench - rotateSpatial(R_WC, SpatialForce(row.reference_wrench_C))).norm() <
        1e-9);
    // The floor is z = 0 with {C} y = -Z: ^C y is the depth below the floor.
    CHECK(row.tool_position_C.y() == Approx(-row.tool_position.z()).margin(1e-12));
    // The contact law at the recorded tool motion: normal (k d + c d'), viscous friction.
    const double d = row.tool_position_C.y();
    const double lambda =
        d > 0.0 ? std::max(0.0, k.stiffness * d + k.damping * row.tool_twist_C[1]) : 0.0;
    CHECK(row.tool_wrench_C[1] == Approx(lambda).margin(1e-9));
    if (d > 0.0) {
      CHECK(row.tool_wrench_C[0] == Approx(k.viscous_friction * row.tool_twist_C[0]).margin(1e-9));
      CHECK(row.tool_wrench_C[2] == Approx(k.viscous_friction * row.tool_twist_C[2]).margin(1e-9));
    }
    // Pressing segments (from 0.5 s after the switch): 10 N into the floor, world -Z.
    if (row.t > 1.5 + 0.5) {
      ++pressed;
      CHECK(row.force_axes == 2);
      CHECK(row.tool_wrench_C[1] == Approx(10.0).margin(0.2));
      CHECK(row.tool_wrench[2] == Approx(-10.0).margin(0.2));
    }
  }
  CHECK(pressed > 5000);
  // The path: the tool reached the square's corners in {C} (x = 0.2 m, then z = 0.2 m).
  const TrajectorySample& end = r.steps.back();
  CHECK(end.tool_position_C.x() == Approx(0.2).margin(s.acceptance.path_tolerance));
  CHECK(end.tool_position_C.z() == Approx(0.2).margin(s.acceptance.path_tolerance));
  CHECK(end.tool_position.y() == Approx(0.2).margin(s.acceptance.path_tolerance));  // ^C z = Y
}

TEST_CASE("Wall at 45 degrees, 4 arms, circle: acceptance", "[control][sim][tasks]") {
  const ClosedLoopScenario s = loadClosedLoopScenario(taskFixture("wall45_circle_4arms.yaml"));
  const Recorded r = run(s, PlantKind::Reduced, -1.0);
  REQUIRE(r.result.complete);
  for (const AcceptanceCheck& c : acceptanceChecks(s, r.result)) {
    INFO(c.name << " = " << c.value << " (limit " << c.limit << ")");
    CHECK(c.pass);
  }
  // On the circle (radius 0.1 m about (-0.1, *, 0) in {C}) at every segment end.
  double worst = 0.0;
  for (const TrajectorySample& row : r.steps) {
    if (row.t < 1.0) continue;
    const double dt = std::fmod(row.t - 1.0 + 1e-9, 0.5);
    if (dt > 2e-9) continue;
    const double rho = std::hypot(row.tool_position_C.x() + 0.1, row.tool_position_C.z());
    worst = std::max(worst, std::abs(rho - 0.1));
  }
  CHECK(worst < s.acceptance.path_tolerance);
  CHECK(r.steps.back().tool_wrench_C[1] == Approx(5.0).margin(0.1));
}

TEST_CASE("Paper case with a 10 % mass error in the controller's model", "[control][sim][tasks]") {
  const ClosedLoopScenario s = loadClosedLoopScenario(taskFixture("paper_mass_error.yaml"));
  REQUIRE(s.controller_model);
  CHECK(s.controller_model->object.mass == 11.0);
  CHECK(s.model.object.mass == 10.0);
  CHECK(s.controllerModel().arms[1].grasp.p == s.model.arms[1].grasp.p);
  const Recorded r = run(s, PlantKind::Reduced, 30.0);
  REQUIRE(r.result.complete);
  for (const AcceptanceCheck& c : acceptanceChecks(s, r.result)) {
    INFO(c.name << " = " << c.value << " (limit " << c.limit << ")");
    CHECK(c.pass);
  }
  // The error is felt: the run differs from the exact model's.
  ClosedLoopScenario exact = s;
  exact.controller_model.reset();
  const Recorded e = run(exact, PlantKind::Reduced, 3.0);
  double diff = 0.0;
  for (std::size_t k = 0; k < e.steps.size(); ++k)
    diff = std::max(diff, (e.steps[k].tool_position - r.steps[k].tool_position).norm());
  CHECK(diff > 1e-6);
}

TEST_CASE("Bad task, contact and controller_model input is refused naming the key",
          "[control][scenario][tasks]") {
  auto refused = [](const std::string& path, const std::string& key) {
    try {
      loadClosedLoopScenario(path);
    } catch (const io::InputError& e) {
      INFO(e.what());
      CHECK(e.file() == path);
      CHECK(std::string(e.what()).find(key) != std::string::npos);
      return true;
    }
    return false;
  };
  const char* floor = "floor_press_2arms.yaml";
  CHECK(refused(variant(floor, "type: waypoints", "type: spiral"), "task.type"));
  CHECK(refused(variant(floor, "type: spring_damper", "type: jelly"), "environment.type"));
  CHECK(refused(variant(floor, "{duration: 1.0, position: [0, 0.0005, 0]}",
                        "{duration: 0, position: [0, 0.0005, 0]}"),
                "task.segments[0].duration"));
  CHECK(refused(variant(floor, "{duration: 1.0, position: [0, 0.0005, 0]}",
                        "{duration: -1, position: [0, 0.0005, 0]}"),
                "task.segments[0].duration"));
  CHECK(refused(variant(floor, "  segments:", "  segments: []\n  old_segments:"), "task"));
  CHECK(refused(variant(floor, "  stiffness: 2000.0", "  stiffness: -2000.0"),
                "environment.stiffness"));
  CHECK(refused(variant(floor, "  damping: 40.0 ", "  damping: -1 "), "environment.damping"));
  CHECK(refused(variant(floor, "  viscous_friction: 20.0", "  friction_coefficient: 0.2"),
                "environment"));
  const char* paper = "paper_mass_error.yaml";
  CHECK(refused(variant(paper, "  object: {mass: 11.0}", "  object: {mass: 11.0, volume: 2}"),
                "controller_model.object"));
  CHECK(refused(variant(paper, "  object: {mass: 11.0}", "  objects: {mass: 11.0}"),
                "controller_model"));
  CHECK(refused(variant(paper, "  object: {mass: 11.0}", "  object: {mass: -11.0}"),
                "controller_model.object.mass"));
  CHECK(refused(variant(paper, "  object: {mass: 11.0}", "  arms: [{}, {}]"),
                "controller_model.arms"));
  // Each arm entry may override a part: the rest stays the plant's.
  const ClosedLoopScenario ok = loadClosedLoopScenario(
      variant(paper, "  object: {mass: 11.0}", "  arms: [{}, {impedance: {mass: 1.5}}, {}]"));
  REQUIRE(ok.controller_model);
  CHECK(ok.controller_model->arms[1].mass == 1.5);
  CHECK(ok.controller_model->arms[1].damping == ok.model.arms[1].damping);
  CHECK(ok.controller_model->object.mass == ok.model.object.mass);
}

TEST_CASE("Sanity warnings", "[control][scenario][tasks]") {
  const ClosedLoopScenario floor = loadClosedLoopScenario(taskFixture("floor_press_2arms.yaml"));
  const auto w = sanityWarnings(floor);
  REQUIRE(w.size() == 1);  // the tool starts 5 mm above the floor
  CHECK_THAT(w[0], Catch::Matchers::Contains("outside the material"));
  const ClosedLoopScenario paper = loadClosedLoopScenario(fixture("paper_peeling.yaml"));
  CHECK(sanityWarnings(paper).empty());
  ClosedLoopScenario turned = paper;
  turned.task.orientation = quatFromRpyDeg(Vec3(0, 0, 90));
  turned.controller.hic.force_axis[1] = true;
  const auto t = sanityWarnings(turned);
  REQUIRE(t.size() == 2);
  CHECK_THAT(t[0], Catch::Matchers::Contains("task.rpy_deg"));
  CHECK_THAT(t[1], Catch::Matchers::Contains("force axis y"));
}

TEST_CASE("Waypoint segments ended by a condition on the tool position", "[control][task][until]") {
  using Kind = control::SegmentEndCondition::Kind;
  control::WaypointTaskParameters p;
  control::WaypointSegment approach;  // towards 2 mm deep, until deeper than 0.3 mm
  approach.duration = 2.0;
  approach.position = Vec3(0, 0.002, 0);
  approach.sets_orientation = false;
  approach.until = {Kind::Above, 1, 0.0003};
  control::WaypointSegment press;  // y force-controlled; keeps the pose it starts from
  press.duration = 1.0;
  press.sets_position = press.sets_orientation = false;
  press.wrench << 0, 10, 0, 0, 0, 0;
  press.sets_force_axes = true;
  press.force_axes = {false, true, false, false, false, false};
  control::WaypointSegment retract;  // back up, until within 1 mm of the target (last segment)
  retract.duration = 1.0;
  retract.position = Vec3(0, -0.01, 0);
  retract.sets_orientation = false;
  retract.sets_force_axes = true;
  retract.force_axes = {};
  retract.until = {Kind::Within, 1, 0.001};
  p.segments = {approach, press, retract};
  Pose start;
  start.p = Vec3(0, -0.001, 0);
  const double t0 = 0.5;
  auto tool = [](double y) {
    Motion m;
    m.pose.p = Vec3(0, y, 0);
    return m;
  };
  control::WaypointTaskSupervisor s(p, t0, start, control::AxisSelection{});
  // Not yet: y at the threshold is not above it.
  CHECK_FALSE(s.update(t0 + 0.5, tool(0.0003)));
  CHECK(s.legIndex() == 0);
  const Vec3 reference_before = s.reference().pose.p;
  // Above it at t0 + 0.6: the segment ends now; the next starts from the reference pose of
  // this moment (not the approach's target), with its own selection and wrench.
  control::WaypointTaskSupervisor probe(p, t0, start, control::AxisSelection{});
  probe.update(t0 + 0.6, tool(0.0));
  const Vec3 reference_at_end = probe.reference().pose.p;
  CHECK(reference_at_end.y() > reference_before.y());
  CHECK(s.legEnd(0) == control::LegEnd::Running);
  CHECK(s.update(t0 + 0.6, tool(0.00031)));
  CHECK(s.legIndex() == 1);
  CHECK(s.endedByCondition(0));
  CHECK(s.legEnd(0) == control::LegEnd::Condition);
  CHECK(s.legEnd(1) == control::LegEnd::Running);
  CHECK(s.segmentStart() == Approx(t0 + 0.6));
  CHECK(s.forceAxes()[1]);
  CHECK(s.reference().wrench[1] == 10.0);
  CHECK((s.reference().pose.p - reference_at_end).norm() < 1e-15);
  CHECK(s.reference().twist.norm() == 0.0);
  // The press has no condition: it lasts its duration, then the retract starts (from the
  // press's end pose, i.e. where the approach stopped).
  CHECK_FALSE(s.update(t0 + 1.5, tool(0.002)));
  CHECK(s.update(t0 + 1.6, tool(0.002)));
  CHECK(s.legIndex() == 2);
  CHECK_FALSE(s.endedByCondition(1));
  CHECK(s.legEnd(1) == control::LegEnd::Duration);
  CHECK(s.segmentStart() == Approx(t0 + 1.6));
  // The retract (last) ends within 1 mm of its target: the reference pose of that moment is
  // held from then on, at rest.
  CHECK_FALSE(s.update(t0 + 1.9, tool(-0.0085)));
  CHECK_FALSE(s.endedByCondition(2));
  CHECK_FALSE(s.update(t0 + 2.0, tool(-0.0095)));
  CHECK(s.endedByCondition(2));
  CHECK(s.legEnd(2) == control::LegEnd::Condition);
  const Vec3 held = s.reference().pose.p;
  CHECK(held.y() > -0.01 + 1e-4);  // stopped short of the target
  s.update(t0 + 5.0, tool(-0.0095));
  CHECK((s.reference().pose.p - held).norm() == 0.0);
  CHECK(s.reference().twist.norm() == 0.0);
  // A condition that never holds: the duration is a timeout.
  control::WaypointTaskSupervisor timeout(p, t0, start, control::AxisSelection{});
  CHECK_FALSE(timeout.update(t0 + 1.999, tool(-0.001)));
  CHECK(timeout.update(t0 + 2.0, tool(-0.001)));
  CHECK_FALSE(timeout.endedByCondition(0));
  CHECK(timeout.legEnd(0) == control::LegEnd::Duration);
  CHECK((timeout.reference().pose.p - Vec3(0, 0.002, 0)).norm() < 1e-15);
  // The last segment (the retract, its condition never holding) ends by its duration, at
  // t0 + 2 + 1 + 1: running before, its end held after.
  timeout.update(t0 + 3.999, tool(-0.001));
  CHECK(timeout.legIndex() == 2);
  CHECK(timeout.legEnd(2) == control::LegEnd::Running);
  timeout.update(t0 + 4.0, tool(-0.001));
  CHECK(timeout.legEnd(2) == control::LegEnd::Duration);
  // The raster: the plunge ends by its duration, its legs at their position limits.
  control::RasterTaskParameters raster;
  control::RasterTaskSupervisor r(raster, Pose{});
  r.update(raster.plunge_duration + 1e-9, Vec3::Zero());
  r.update(raster.plunge_duration + 0.1, Vec3(raster.x_min - 0.01, 0, 0));
  REQUIRE(r.legIndex() == 2);
  CHECK(r.legEnd(0) == control::LegEnd::Duration);
  CHECK(r.legEnd(1) == control::LegEnd::Condition);
  CHECK(r.legEnd(2) == control::LegEnd::Running);
}

TEST_CASE("summary.json says how each segment ended", "[control][sim][until]") {
  // The floor press with an approach that ends at contact (the tool below the floor, ^C y > 0).
  // (Its own file: the variant() of this fixture is rewritten by a test that may run beside.)
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "coop_tasks_summary_ended_by.yaml";
  std::ofstream(file) << replaced(
      fileText(taskFixture("floor_press_2arms.yaml")), "{duration: 1.0, position: [0, 0.0005, 0]}",
      "{duration: 1.0, position: [0, 0.0005, 0], until: {axis: y, above: 0.0}}");
  const ClosedLoopScenario s = loadClosedLoopScenario(file.string());
  const Recorded r = run(s, PlantKind::Reduced, 3.0);
  REQUIRE(r.result.complete);
  const auto legs = summaryJson(s, r.result, {"test"}, {}, "")["force_tracking"]["legs"];
  REQUIRE(legs.size() == 3);
  CHECK(legs[0]["ended_by"] == "condition");
  CHECK(legs[0]["end_s"].get<double>() < 1.0);
  CHECK(legs[1]["ended_by"] == "duration");  // 1.5 s, no condition
  CHECK(legs[2]["ended_by"] == "running");   // 3 s long, the run stopped at 3 s
  // Without the condition the approach lasts its second.
  const ClosedLoopScenario plain = loadClosedLoopScenario(taskFixture("floor_press_2arms.yaml"));
  const Recorded p = run(plain, PlantKind::Reduced, 3.0);
  const auto plain_legs = summaryJson(plain, p.result, {"test"}, {}, "")["force_tracking"]["legs"];
  CHECK(plain_legs[0]["ended_by"] == "duration");
  CHECK(plain_legs[0]["end_s"].get<double>() == Approx(1.0).margin(1e-9));
}

TEST_CASE("Bad segment end conditions are refused naming the key", "[control][scenario][until]") {
  const char* floor = "floor_press_2arms.yaml";
  const std::string from = "{duration: 1.0, position: [0, 0.0005, 0]}";
  auto refused = [&](const std::string& until, const std::string& key) {
    const std::string path =
        variant(floor, from, "{duration: 1.0, position: [0, 0.0005, 0], until: " + until + "}");
    try {
      loadClosedLoopScenario(path);
    } catch (const io::InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(key) != std::string::npos);
      return;
    }
    FAIL("accepted: " << until);
  };
  refused("{axis: w, above: 0}", "task.segments[0].until.axis");
  refused("{axis: y}", "task.segments[0].until");
  refused("{axis: y, above: 0, below: 1}", "task.segments[0].until");
  refused("{distance: 0}", "task.segments[0].until.distance");
  refused("{distance: 0.1, axis: y}", "task.segments[0].until.axis");
  refused("{axis: y, above: .nan}", "task.segments[0].until.above");
  refused("{axis: y, beyond: 0}", "task.segments[0].until");
}
