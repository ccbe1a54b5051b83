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

/// The largest extent of the task's tool path in {C} [m]. Raster: max(|x_max - x_min|, z_step,
/// depth). Other tasks: the bounding box of the supervisor's position reference over the run,
/// sampled at 1000 instants with the tool following the reference exactly (so that a task that
/// reacts to the tool's position advances as it would).
double taskExtent(const sim::ClosedLoopScenario& scenario) {
  if (scenario.task_type == sim::TaskType::Raster) {
    const control::RasterTaskParameters& task = scenario.task;
    return std::max(
        {std::abs(task.x_max - task.x_min), std::abs(task.z_step), std::abs(task.depth)});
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
  constexpr int samples = 1000;
  for (int k = 0; k <= samples; ++k) {
    task->update(t0 + duration * k / samples, tool_C);
    const control::ToolReference& reference = task->reference();
    tool_C.pose = reference.pose;
    tool_C.twist = reference.twist;
    low = low.cwiseMin(reference.pose.p);
    high = high.cwiseMax(reference.pose.p);
  }
  return (high - low).maxCoeff();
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
  s.position_spread = std::max(0.5 * taskExtent(s.scenario), 0.1);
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
    const int n = system->scenario.model.numArms();
    f.input = [n](Rng& rng, const ObjectState& x) { return randomInput(rng, x, n); };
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
