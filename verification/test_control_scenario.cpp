// Reading the closed-loop sections of a scenario (controller, environment, task, simulation,
// noise): the paper's values, and refusals that name the file and the key (design §9).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coop/io/input_error.hpp"
#include "coop/sim/scenario_sections.hpp"

using namespace coop;
using namespace coop::sim;
namespace fs = std::filesystem;

namespace {

std::string fixtureText() {
  const std::string file = __FILE__;
  std::ifstream in(file.substr(0, file.rfind("/verification/")) + "/fixtures/paper_peeling.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The fixture with `from` replaced by `to` (which must occur), written to a temporary file.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = fixtureText();
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  const fs::path p = fs::temp_directory_path() / "coop_control_scenario_variant.yaml";
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST_CASE("Closed-loop sections of the paper's scenario", "[control][scenario]") {
  const std::string file = __FILE__;
  const ClosedLoopScenario s = loadClosedLoopScenario(file.substr(0, file.rfind("/verification/")) +
                                                      "/fixtures/paper_peeling.yaml");
  CHECK(s.controller.rate == 1000.0);
  CHECK(s.controller.hic.force_axis[0]);
  CHECK_FALSE(s.controller.hic.force_axis[1]);
  CHECK(s.controller.hic.force_axis[2]);
  CHECK(s.controller.hic.damping[1] == 8.0);
  CHECK(s.controller.hic.stiffness[3] == 400.0);
  CHECK((s.controller.constraint_frame.p - Vec3(0, 2, 0)).norm() == 0.0);
  CHECK((s.environment.surface.p - s.controller.constraint_frame.p).norm() == 0.0);
  CHECK(s.environment.force_coefficient == 2.0e4);
  CHECK(s.environment.torque_coefficient == 2.0e3);
  CHECK(s.task.depth == 0.01);
  CHECK(s.task.force == 20.0);
  CHECK(s.simulation.duration == 200.0);
  CHECK(s.simulation.output_rate == 100.0);
  CHECK((s.simulation.initial_state.pose.p - Vec3(2, -2, -2)).norm() == 0.0);
  CHECK(s.noise.sample_time == 0.1);
  CHECK(s.noise.sensor_power[5] == 0.2);
  CHECK(s.noise.disturbance_power[0] == 1.0);
  CHECK(s.acceptance.settling_time == 1.5);
  CHECK(s.simulation.reduced.stepper == ReducedStepper::ShuOsher32);
  CHECK(s.simulation.reduced.relative_tolerance == 1e-10);
  CHECK(s.simulation.reference.integrator == ReferenceIntegrator::RungeKutta3);
  CHECK_FALSE(s.simulation.reference.project_every_step);
  CHECK(s.simulation.reference.grasp_joints == ReferenceGraspJoints::Mobilizers);
  // The tool starts on the surface at (0, 2, 0) (design §7).
  const Pose tool = composePose(s.simulation.initial_state.pose, s.model.object.tool);
  CHECK((tool.p - Vec3(0, 2, 0)).norm() < 1e-12);
}

TEST_CASE("Bad closed-loop sections are refused naming the key", "[control][scenario]") {
  auto refused = [](const std::string& path, const std::string& key) {
    try {
      loadClosedLoopScenario(path);
    } catch (const io::InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(key) != std::string::npos);
      return true;
    }
    return false;
  };
  CHECK(refused(variant("  rate: 1000 ", "  rate: -5 "), "controller.rate"));
  CHECK(refused(variant("    mass: [1, 1, 1, 1, 1, 1]", "    mass: [1, 1, 0, 1, 1, 1]"),
                "controller.hic.mass[2]"));
  CHECK(refused(variant("    damping: [0, 8, 0, 40, 40, 40]", "    damping: [0, 8, 0, 40, 40]"),
                "controller.hic.damping"));
  CHECK(refused(variant("  force_coefficient: 2.0e4", "  force_coefficient: .nan"),
                "environment.force_coefficient"));
  CHECK(refused(variant("  z_step: 0.2 ", "  z_step: 0 "), "task.z_step"));
  CHECK(refused(variant("  x_min: -2.0 ", "  x_min: 1.0 "), "task.x_min"));
  CHECK(refused(variant("  output_rate: 100 ", "  output_rate: 5000 "), "output_rate"));
  CHECK(refused(variant("  sample_time: 0.1 ", "  sample_tim: 0.1 "), "noise"));
  CHECK(refused(variant("  sensor_power: 0.2 ", "  sensor_power: -0.2 "), "noise.sensor_power"));
  CHECK(refused(variant("noise:", "noise_off:"), "noise"));
  CHECK(refused(variant("  load_distribution: moore_penrose", "  load_distribution: equal"),
                "controller.load_distribution"));
  CHECK(refused(variant("stepper: shu_osher32", "stepper: rk4"), "simulation.reduced.stepper"));
  CHECK(refused(variant("integrator: runge_kutta_3", "integrator: cpodes"),
                "simulation.reference.integrator"));
  CHECK(refused(variant("  project_every_step: false,", "  project_every_step: sometimes,"),
                "simulation.reference.project_every_step"));
  CHECK(refused(variant("grasp_joints: mobilizers}", "grasp_joints: tree}"),
                "simulation.reference.grasp_joints: unknown choice 'tree'"));
  CHECK(refused(variant("grasp_joints: mobilizers}", "grasp_joints: [mobilizers]}"),
                "simulation.reference.grasp_joints"));
  CHECK(refused(variant("grasp_joints: mobilizers}", "grasp_joint: mobilizers}"),
                "simulation.reference"));
  CHECK(loadClosedLoopScenario(variant("grasp_joints: mobilizers}", "grasp_joints: constraints}"))
            .simulation.reference.grasp_joints == ReferenceGraspJoints::Constraints);
  // Without the keys: Runge-Kutta-Merson, projecting every step, every arm welded by a
  // constraint.
  const ClosedLoopScenario merson = loadClosedLoopScenario(
      variant(", integrator: runge_kutta_3,\n              project_every_step: false, "
              "grasp_joints: mobilizers",
              ""));
  CHECK(merson.simulation.reference.integrator == ReferenceIntegrator::RungeKuttaMerson);
  CHECK(merson.simulation.reference.project_every_step);
  CHECK(merson.simulation.reference.grasp_joints == ReferenceGraspJoints::Constraints);
  // Without the key: Dormand-Prince.
  CHECK(
      loadClosedLoopScenario(variant(", stepper: shu_osher32}", "}")).simulation.reduced.stepper ==
      ReducedStepper::Dopri5);
}
