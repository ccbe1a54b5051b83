#include "coop/io/eval_state.hpp"

#include "coop/io/yaml_read.hpp"

namespace coop::io {

namespace {

ObjectState readObjectState(const YamlValue& object) {
  object.refuseUnknownKeys({"position", "orientation", "rpy_deg", "velocity", "angular_velocity"});
  ObjectState state;
  state.pose = readPose(object);
  state.twist << readVector<3>(object.at("velocity")), readVector<3>(object.at("angular_velocity"));
  return state;
}

Motion readDesiredMotion(const YamlValue& desired) {
  desired.refuseUnknownKeys({"position", "orientation", "rpy_deg", "velocity", "angular_velocity",
                             "acceleration", "angular_acceleration"});
  Motion motion;
  motion.pose = readPose(desired);
  motion.twist << readVector<3>(desired.at("velocity")),
      readVector<3>(desired.at("angular_velocity"));
  motion.acceleration << readVector<3>(desired.at("acceleration")),
      readVector<3>(desired.at("angular_acceleration"));
  return motion;
}

/// One wrench [fx, fy, fz, tx, ty, tz] per arm, in scenario order.
void readArmWrenchList(const YamlValue& list, std::vector<SpatialForce>& wrenches) {
  list.requireSequenceOfSize(wrenches.size(),
                             "wrenches [fx, fy, fz, tx, ty, tz], one per arm of the scenario");
  for (std::size_t i = 0; i < wrenches.size(); ++i) wrenches[i] = readVector<6>(list.at(i));
}

}  // namespace

EvalState loadState(const std::string& path, const CooperativeModel& model) {
  return readState(loadYamlFile(path), model);
}

EvalState readState(const YamlValue& root, const CooperativeModel& model) {
  const std::string& path = root.file();
  root.refuseUnknownKeys({"object", "desired", "arm_wrenches", "tool_wrench", "object_disturbance",
                          "arm_disturbances"});
  EvalState state{path, ObjectState{}, CooperativeInput(model.numArms())};
  state.object = readObjectState(root.at("object"));
  state.input.desired = readDesiredMotion(root.at("desired"));
  readArmWrenchList(root.at("arm_wrenches"), state.input.arm_wrenches);
  state.input.tool_wrench = readVector<6>(root.at("tool_wrench"));
  state.input.object_disturbance =
      readOptional(root, "object_disturbance", Vec6(Vec6::Zero()), readVector<6>);
  if (const auto disturbances = root.find("arm_disturbances")) {
    readArmWrenchList(*disturbances, state.input.arm_disturbances);
  }
  return state;
}

}  // namespace coop::io
