#include "coop/verification/user_system.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "check_util.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/sha256.hpp"
#include "coop/model/spatial.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "reference_systems.hpp"
#include "systems.hpp"

namespace coop::verification {

namespace {

/// The task's magnitudes: the largest extent of its tool path in {C} [m] and its largest force
/// reference [N]. Raster: max(|x_max - x_min|, z_step, depth) and |F|. Other tasks: the bounding
/// box of the supervisor's position reference and the largest |force part of h_t^d| over the
/// run, sampled at 1000 instants with the tool following the reference exactly (so that a task
/// that reacts to the tool's position advances as it would).
struct TaskMagnitudes {
  double extent = 0.0;
  double force = 0.0;
};

TaskMagnitudes taskMagnitudes(const sim::ClosedLoopScenario& scenario) {
  if (scenario.task_type == sim::TaskType::Raster) {
    const control::RasterTaskParameters& task = scenario.task;
    return {
        std::max({std::abs(task.x_max - task.x_min), std::abs(task.z_step), std::abs(task.depth)}),
        std::abs(task.force)};
  }
  const Pose& x_WC = scenario.controller.constraint_frame;
  const Pose tool_W =
      composePose(scenario.simulation.initial_state.pose, scenario.model.object.tool);
  Motion tool_C;
  tool_C.pose.p = control::pointInFrame(x_WC, tool_W.p);
  tool_C.pose.q = x_WC.q.conjugate() * tool_W.q;
  const double t0 = scenario.simulation.start_time, duration = scenario.simulation.duration;
  const std::unique_ptr<control::TaskSupervisor> task =
      sim::makeTaskSupervisor(scenario, t0, tool_C.pose);
  Vec3 low = tool_C.pose.p, high = low;
  double force = 0.0;
  constexpr int samples = 1000;
  for (int k = 0; k <= samples; ++k) {
    task->update(t0 + duration * k / samples, tool_C);
    const control::ToolReference& reference = task->reference();
    tool_C.pose = reference.pose;
    tool_C.twist = reference.twist;
    low = low.cwiseMin(reference.pose.p);
    high = high.cwiseMax(reference.pose.p);
    force = std::max(force, reference.wrench.head<3>().norm());
  }
  return {(high - low).maxCoeff(), force};
}

/// Inputs of the user system's magnitude (the same draws as randomInput, scaled): desired
/// pose within the state spread, desired twist of the state's speeds, arm and tool wrenches up
/// to the wrench scale, disturbances a tenth of it.
CooperativeInput userInput(Rng& rng, const ObjectState& state, const UserSystem& system) {
  const int n = system.scenario.model.numArms();
  CooperativeInput in(n);
  in.desired.pose.p = state.pose.p + randomVec3(rng, system.position_spread);
  const Vec3 axis_angle = randomVec3(rng, 0.3);
  in.desired.pose.q =
      (Quat(Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized())) * state.pose.q)
          .normalized();
  Vec6 speeds, accelerations;
  speeds << Vec3::Constant(system.speed), Vec3::Constant(system.angular_speed);
  accelerations = 2.0 * speeds;
  in.desired.twist = randomVec6(rng, 1.0).cwiseProduct(speeds);
  in.desired.acceleration = randomVec6(rng, 1.0).cwiseProduct(accelerations);
  for (int i = 0; i < n; ++i) {
    in.arm_wrenches[i] = randomVec6(rng, system.wrench_scale);
    in.arm_disturbances[i] = randomVec6(rng, 0.1 * system.wrench_scale);
  }
  in.tool_wrench = randomVec6(rng, system.wrench_scale);
  in.object_disturbance = randomVec6(rng, 0.1 * system.wrench_scale);
  return in;
}

}  // namespace

UserSystem loadUserSystem(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw io::InputError(path, "", "is not a file");
  UserSystem s;
  s.path = path;
  s.label = std::filesystem::path(path).filename().string();
  s.sha256 = io::sha256OfFile(path);
  s.scenario = sim::loadClosedLoopScenario(path);
  s.model_under_test = s.scenario.model;
  const TaskMagnitudes task = taskMagnitudes(s.scenario);
  s.position_spread = std::max(0.5 * task.extent, 0.1);
  s.wrench_scale =
      std::max({task.force, s.scenario.model.object.mass * s.scenario.model.gravity.norm(), 1.0});
  s.speed = 2.0 * s.position_spread;
  s.angular_speed = 0.5;
  return s;
}

namespace detail {

std::vector<SystemFamily> systemFamilies(const CheckContext& context, bool physical) {
  std::vector<SystemFamily> families;
  if (context.system) {
    const std::shared_ptr<const UserSystem> system = context.system;
    SystemFamily f;
    f.label = system->label;
    f.weight = 16;
    f.models = [system](Rng&) {
      return ModelPair{system->scenario.model, system->model_under_test};
    };
    f.state = [system](Rng& rng) {
      ObjectState x = system->scenario.simulation.initial_state;
      x.pose.p += randomVec3(rng, system->position_spread);
      const Vec3 r = randomVec3(rng, 0.5);
      x.pose.q = (Quat(Eigen::AngleAxisd(r.norm(), r.normalized())) * x.pose.q).normalized();
      x.twist.head<3>() = randomVec3(rng, system->speed);
      x.twist.tail<3>() = randomVec3(rng, system->angular_speed);
      return x;
    };
    f.input = [system](Rng& rng, const ObjectState& x) { return userInput(rng, x, *system); };
    families.push_back(f);
    return families;
  }
  for (int n = 1; n <= 8; ++n) {
    for (const bool anisotropic : {false, true}) {
      SystemFamily f;
      f.label = caseName(n, anisotropic);
      f.anisotropic = anisotropic;
      f.models = [n, anisotropic, physical](Rng& rng) {
        const CooperativeModel m =
            physical ? randomPhysicalModel(rng, n, anisotropic) : randomModel(rng, n, anisotropic);
        return ModelPair{m, m};
      };
      f.state = [](Rng& rng) { return randomState(rng); };
      f.input = [n](Rng& rng, const ObjectState& x) { return randomInput(rng, x, n); };
      families.push_back(f);
    }
  }
  return families;
}

CheckResult notApplicable(const std::string& name, const std::string& title,
                          const std::string& reason) {
  CheckResult r;
  r.name = name;
  r.title = title;
  r.not_applicable = true;
  r.passed = true;
  r.worst_error = 0.0;
  r.metric = "not applicable";
  r.notes.push_back("not applicable: " + reason);
  return r;
}

}  // namespace detail

}  // namespace coop::verification
