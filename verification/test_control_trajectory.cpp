// The trajectory task (time-stamped references from a CSV file): the supervisor's interpolation
// (through the rows, feed-forward the exact derivatives, C2 for the spline and the quintic
// Hermite, the given feed-forward reproduced at the rows, the rotation unwrapped past 180
// degrees), switch events at selection changes only, the CSV reader's refusals naming the line,
// and the fixture fixtures/tasks/trajectory_line_2arms.yaml (acceptance, references).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "coop/control/trajectory_task.hpp"
#include "coop/io/input_error.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "test_control_support.hpp"

using namespace coop;
using namespace coop::sim;
using namespace coop::sim::test;
using control::ToolReference;
using control::TrajectoryRow;
using control::TrajectoryTaskParameters;
using control::TrajectoryTaskSupervisor;
namespace fs = std::filesystem;

namespace {

/// Rows that move and turn (about a changing axis, past 180 degrees from the first row).
TrajectoryTaskParameters turningRows() {
  TrajectoryTaskParameters p;
  const std::vector<double> t = {0.5, 1.0, 1.7, 2.0, 3.1};
  const std::vector<Vec3> rpy = {
      {0, 0, 0}, {10, 20, 60}, {-5, 10, 130}, {0, 0, 175}, {5, -10, -150}};  // yaw 210 deg
  for (std::size_t k = 0; k < t.size(); ++k) {
    TrajectoryRow r;
    r.t = t[k];
    r.position = Vec3(0.1 * k, -0.05 * k * k, std::sin(static_cast<double>(k)));
    r.orientation = quatFromRpyDeg(rpy[k]);
    r.velocity << 0.2, -0.1 * k, 0.3, 0.4, -0.2, 0.5 + 0.1 * k;
    r.acceleration << 0.5 * k, 0.1, -0.3, 1.0, 0.2 * k, -0.4;
    r.wrench << 0, 2.0 * k, 0, 0, 0, 0.1 * k;
    r.force_axes = {false, k >= 2, false, false, false, k >= 3};
    p.rows.push_back(r);
  }
  return p;
}

ToolReference at(const TrajectoryTaskParameters& p, double t) {
  TrajectoryTaskSupervisor s(p, 2.0);
  s.update(t, Motion{});
  return s.reference();
}

/// The twist and acceleration feed-forward are the derivatives of the pose and the twist
/// (central differences), at times inside the intervals.
void requireConsistentFeedForward(const TrajectoryTaskParameters& p) {
  const double h = 1e-6;
  for (double s : {0.6, 0.93, 1.2, 1.69, 1.85, 2.5, 3.0}) {
    const double t = 2.0 + s;
    const ToolReference a = at(p, t - h), b = at(p, t), c = at(p, t + h);
    const Vec3 v_fd = (c.pose.p - a.pose.p) / (2 * h);
    const Vec3 w_fd = orientationError(c.pose.q, a.pose.q) / (2 * h);
    const Vec6 acc_fd = (c.twist - a.twist) / (2 * h);
    INFO("t - t0 = " << s);
    CHECK((b.twist.head<3>() - v_fd).norm() < 1e-6);
    CHECK((b.twist.tail<3>() - w_fd).norm() < 1e-6);
    CHECK((b.acceleration - acc_fd).norm() < 1e-4);
  }
}

/// At every row the pose is the row's; the left and right limits of the acceleration agree
/// at the interior rows when `c2`.
void requireThroughRows(const TrajectoryTaskParameters& p, bool c2) {
  const double e = 1e-9;
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    const TrajectoryRow& r = p.rows[k];
    const ToolReference x = at(p, 2.0 + r.t);
    INFO("row " << k);
    CHECK((x.pose.p - r.position).norm() < 1e-12);
    CHECK(x.pose.q.angularDistance(r.orientation) < 1e-9);
    CHECK((x.wrench - r.wrench).norm() < 1e-12);
    if (c2 && k > 0 && k + 1 < p.rows.size()) {
      const ToolReference before = at(p, 2.0 + r.t - e), after = at(p, 2.0 + r.t + e);
      CHECK((before.acceleration - after.acceleration).norm() < 1e-5);
      CHECK((before.twist - after.twist).norm() < 1e-6);
    }
  }
}

}  // namespace

TEST_CASE("Trajectory supervisor: the spline through the rows (no feed-forward given)",
          "[control][task][trajectory]") {
  const TrajectoryTaskParameters p = [] {
    TrajectoryTaskParameters q = turningRows();
    q.has_velocity = q.has_acceleration = false;
    return q;
  }();
  requireThroughRows(p, true);
  requireConsistentFeedForward(p);
  // At rest at the first and the last row, held outside them.
  CHECK(at(p, 2.0 + 0.5).twist.norm() == 0.0);
  CHECK(at(p, 2.0 + 0.5 + 1e-9).twist.norm() < 1e-6);
  CHECK(at(p, 2.0 + 3.1 - 1e-9).twist.norm() < 1e-6);
  const ToolReference before = at(p, 2.1), after = at(p, 9.0);
  CHECK(before.pose.p == p.rows.front().position);
  CHECK(after.pose.p == p.rows.back().position);
  CHECK(before.twist.norm() + before.acceleration.norm() + after.twist.norm() == 0.0);
  // The rotation passes 180 degrees from the first row's (yaw 175 to 210): no flip back
  // through the small angles (the midpoint stays near yaw 190).
  const ToolReference mid = at(p, 2.0 + 2.55);
  const double yaw =
      std::atan2(2 * (mid.pose.q.w() * mid.pose.q.z() + mid.pose.q.x() * mid.pose.q.y()),
                 1 - 2 * (mid.pose.q.y() * mid.pose.q.y() + mid.pose.q.z() * mid.pose.q.z()));
  CHECK(std::abs(std::remainder(yaw * 180 / M_PI - 190.0, 360.0)) < 25.0);
}

TEST_CASE("Trajectory supervisor: given velocities (cubic Hermite), and accelerations (quintic)",
          "[control][task][trajectory]") {
  for (bool with_acceleration : {false, true}) {
    INFO("accelerations given: " << with_acceleration);
    TrajectoryTaskParameters p = turningRows();
    p.has_velocity = true;
    p.has_acceleration = with_acceleration;
    requireThroughRows(p, with_acceleration);
    requireConsistentFeedForward(p);
    // The given feed-forward at the rows (inside the first and last rows: a row's own values
    // are the held ones at its time, so probe just inside).
    for (std::size_t k = 1; k + 1 < p.rows.size(); ++k) {
      const ToolReference x = at(p, 2.0 + p.rows[k].t);
      INFO("row " << k);
      CHECK((x.twist - p.rows[k].velocity).norm() < 1e-9);
      if (with_acceleration) CHECK((x.acceleration - p.rows[k].acceleration).norm() < 1e-8);
    }
  }
}

TEST_CASE("Trajectory supervisor: wrench linear, selection per row, events at its changes",
          "[control][task][trajectory]") {
  const TrajectoryTaskParameters p = turningRows();
  TrajectoryTaskSupervisor s(p, 2.0);
  CHECK(s.legIndex() == 0);
  CHECK(s.forceAxes() == p.rows[0].force_axes);
  int events = 0;
  std::vector<double> event_times;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 2.0 + 0.001 * k;
    if (s.update(t, Motion{})) {
      ++events;
      event_times.push_back(t - 2.0);
    }
    // Between rows 1 and 2 (1.0 .. 1.7): the wrench linear, row 1's selection.
    if (std::abs(t - 2.0 - 1.35) < 1e-9) {
      CHECK((s.reference().wrench - 0.5 * (p.rows[1].wrench + p.rows[2].wrench)).norm() < 1e-12);
      CHECK(s.forceAxes() == p.rows[1].force_axes);
    }
  }
  // The selection changes at rows 2 and 3 only (rows 0 and 1 select nothing).
  REQUIRE(events == 2);
  CHECK(event_times[0] == Approx(1.7).margin(1.1e-3));  // the first period at or after the row
  CHECK(event_times[1] == Approx(2.0).margin(1.1e-3));
  CHECK(s.legIndex() == 2);
  CHECK(s.forceAxes() == p.rows.back().force_axes);
}

TEST_CASE("Trajectory parameters: bad rows refused naming the row", "[control][task][trajectory]") {
  auto reason = [](const TrajectoryTaskParameters& p) -> std::string {
    try {
      control::validate(p);
    } catch (const control::TrajectoryRowError& e) {
      return "row " + std::to_string(e.row()) + ": " + e.reason();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  TrajectoryTaskParameters p = turningRows();
  CHECK(reason(p).empty());
  TrajectoryTaskParameters unsorted = p;
  unsorted.rows[3].t = unsorted.rows[2].t;
  CHECK_THAT(reason(unsorted), Catch::Matchers::StartsWith("row 3: time not after"));
  TrajectoryTaskParameters nan = p;
  nan.rows[1].wrench[4] = std::nan("");
  CHECK_THAT(reason(nan), Catch::Matchers::StartsWith("row 1: not finite"));
  TrajectoryTaskParameters turned = p;
  turned.rows[4].orientation = quatFromRpyDeg(Vec3(0, 0, -60));  // 300 degrees unwrapped
  CHECK_THAT(reason(turned), Catch::Matchers::StartsWith("row 4: the orientation turned"));
  TrajectoryTaskParameters none;
  CHECK_THAT(reason(none), Catch::Matchers::Contains("no row"));
}

TEST_CASE("Trajectory CSV: bad files refused naming the file, the line and the reason",
          "[control][scenario][trajectory]") {
  const std::string good = fileText(taskFixture("trajectory_line_2arms.csv"));
  const fs::path dir = fs::temp_directory_path() / "coop_trajectory_csv_test";
  fs::create_directories(dir);
  auto refused = [&](const std::string& text, const std::string& key, const std::string& why) {
    const std::string path = (dir / "bad.csv").string();
    std::ofstream(path, std::ios::trunc) << text;
    try {
      readTrajectoryCsv(path);
    } catch (const io::InputError& e) {
      INFO(e.what());
      CHECK(e.file() == path);
      CHECK(e.key() == key);
      CHECK_THAT(e.reason(), Catch::Matchers::Contains(why));
      return;
    }
    FAIL("accepted: " << why);
  };
  const std::string header =
      "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,awx,awy,awz,fx,fy,fz,tx,ty,tz,force_axes";
  REQUIRE(good.find(header) != std::string::npos);
  const std::string row7 = "0.1,0,-0.00495292,0,1,0,0,0,0,0.0013365,0,0,0,0,0,0.02376,0";
  REQUIRE(good.find(row7) != std::string::npos);  // line 8 (5 comment lines, header, t = 0)
  refused(replaced(good, row7, "0.0,0,-0.00495292,0,1,0,0,0,0,0.0013365,0,0,0,0,0,0.02376,0"),
          "line 8", "time not after the previous row's");
  refused(replaced(good, row7, "0.1,nan,-0.00495292,0,1,0,0,0,0,0.0013365,0,0,0,0,0,0.02376,0"),
          "line 8", "column 'x': not finite");
  refused(replaced(good, row7, "0.1,0,-0.00495292,0,1,0,0,0,0,0.0013365,0,0,0,0,0,0.02376"),
          "line 8", "fields, the header has 27");
  refused(replaced(good, row7, "0.1,0,-0.00495292,0,2,0,0,0,0,0.0013365,0,0,0,0,0,0.02376,0"),
          "line 8", "the quaternion");
  refused(replaced(good, row7, "0.1,0,-0.00495292,0,1,0,0,0,0,0.0013365,0,0,0,0,0,0.02376,x"),
          "line 8", "not a number: 'x'");
  refused(replaced(good, header, replaced(header, ",fy,", ",fq,")), "line 6",
          "unknown column 'fq'");
  refused(replaced(good, header, replaced(header, ",fy,", ",fx,")), "line 6",
          "column 'fx' given twice");
  refused(replaced(good, header, replaced(header, ",vz,", ",")), "line 6",
          "velocity columns: give all of");
  refused(replaced(good, header + "\n", "# only comments\n"), "line 7", "unknown column '0'");
  refused("# nothing\n", "", "no header row");
  refused(header + "\n", "", "no data row");
  refused(replaced(good, ",2\n", ",64\n"), "line 22", "'force_axes': not a whole number");
  // Not a regular file, missing: the bounded reader's refusals (the file as a whole).
  refused("", "", "no header row");
  try {
    readTrajectoryCsv(dir.string());
    FAIL("a directory accepted");
  } catch (const io::InputError& e) {
    CHECK_THAT(e.reason(), Catch::Matchers::Contains("is a directory"));
  }
  try {
    readTrajectoryCsv((dir / "missing.csv").string());
    FAIL("a missing file accepted");
  } catch (const io::InputError& e) {
    CHECK_THAT(e.reason(), Catch::Matchers::Contains("cannot open"));
  }
  // The scenario names its CSV relative to itself; a missing one is refused naming the CSV.
  const std::string scenario =
      variant("trajectory_line_2arms.yaml", "file: trajectory_line_2arms.csv", "file: no_such.csv");
  try {
    loadClosedLoopScenario(scenario);
    FAIL("a missing CSV accepted");
  } catch (const io::InputError& e) {
    CHECK(e.file() == (fs::path(scenario).parent_path() / "no_such.csv").string());
  }
  fs::remove_all(dir);
}

TEST_CASE("Trajectory fixture: acceptance and the supervisor's references",
          "[control][sim][tasks][trajectory]") {
  const ClosedLoopScenario s = loadClosedLoopScenario(taskFixture("trajectory_line_2arms.yaml"));
  REQUIRE(s.task_type == TaskType::Trajectory);
  REQUIRE(s.trajectory.rows.size() == 47);
  const Recorded r = run(s, PlantKind::Reduced, -1.0);
  REQUIRE(r.result.complete);
  for (const AcceptanceCheck& c : acceptanceChecks(s, r.result)) {
    INFO(c.name << " = " << c.value << " (limit " << c.limit << ")");
    CHECK(c.pass);
  }
  REQUIRE(r.result.metrics.legs.size() == 2);  // one switch: y to force control at 1.5 s
  CHECK(r.result.metrics.legs[1].start == Approx(1.5).margin(1e-9));
  // The references are the CSV's time law (its rows sample a quintic law with its exact
  // derivatives, which the quintic Hermite interpolation reproduces): the approach of y from
  // -5 mm to +0.5 mm over 0-1 s, the line of 0.3 m along x over 1.5-4.5 s.
  auto law = [](double tau) {
    tau = std::min(1.0, std::max(0.0, tau));
    return std::array<double, 2>{tau * tau * tau * (10 - 15 * tau + 6 * tau * tau),
                                 30 * tau * tau * (1 - 2 * tau + tau * tau)};
  };
  double worst_p = 0.0, worst_v = 0.0, pressed = 0;
  for (const TrajectorySample& row : r.steps) {
    const double t = row.t - s.simulation.start_time;
    const auto y = law(t), x = law((t - 1.5) / 3.0);
    const Vec3 p(0.3 * x[0], -0.005 + 0.0055 * y[0], 0.0);
    const Vec3 v(0.1 * x[1], 0.0055 * y[1], 0.0);
    worst_p = std::max(worst_p, (row.reference_position_C - p).norm());
    worst_v = std::max(worst_v, (row.reference_velocity_C - v).norm());
    CHECK(row.force_axes == (t >= 1.5 - 1e-9 ? 2 : 0));
    if (t < 1.4 || t >= 1.5 - 1e-9)  // linear from the row at 1.4 s (0 N) to 1.5 s (10 N)
      CHECK(row.reference_wrench_C[1] == Approx(t >= 1.5 - 1e-9 ? 10.0 : 0.0).margin(1e-12));
    if (t > 2.0) {
      ++pressed;
      CHECK(row.tool_wrench_C[1] == Approx(10.0).margin(0.2));
    }
  }
  CHECK(worst_p < 1e-10);  // the CSV's 12 significant digits
  CHECK(worst_v < 1e-9);
  CHECK(pressed > 2900);
  CHECK(r.steps.back().tool_position_C.x() == Approx(0.3).margin(s.acceptance.path_tolerance));
}
