#include "coop/io/scenario.hpp"

#include <stdexcept>

namespace coop::io {

namespace {

const std::vector<std::string> kPoseKeys = {"position", "rpy_deg", "orientation"};

ObjectParameters readObjectParameters(const YamlValue& object) {
  object.refuseUnknownKeys({"mass", "inertia", "tool"});
  ObjectParameters parameters;
  parameters.mass = readPositiveScalar(object.at("mass"));
  parameters.inertia = readPositiveDefiniteMatrix3(object.at("inertia"));
  const YamlValue tool = object.at("tool");
  tool.refuseUnknownKeys(kPoseKeys);
  parameters.tool = readPose(tool);
  return parameters;
}

// The impedance of Eq. 7: M_i = diag(m_i, J_i), D_i = diag(d_i, delta_i), K_i = (k_i, kappa_i).
void readArmImpedance(const YamlValue& impedance, ArmParameters& arm) {
  impedance.refuseUnknownKeys(
      {"mass", "inertia", "damping", "stiffness", "rot_damping", "rot_stiffness"});
  arm.mass = readPositiveScalar(impedance.at("mass"));
  arm.inertia = readPositiveDefiniteMatrix3(impedance.at("inertia"));
  arm.damping = readPositiveSemiDefiniteMatrix3(impedance.at("damping"));
  arm.stiffness = readPositiveSemiDefiniteMatrix3(impedance.at("stiffness"));
  arm.rot_damping = readPositiveSemiDefiniteMatrix3(impedance.at("rot_damping"));
  arm.rot_stiffness = readPositiveSemiDefiniteMatrix3(impedance.at("rot_stiffness"));
}

ArmParameters readArmParameters(const YamlValue& entry, std::size_t index) {
  entry.refuseUnknownKeys({"name", "grasp", "impedance"});
  ArmParameters arm;
  arm.name = readOptional(entry, "name", "arm" + std::to_string(index + 1), readString);
  if (arm.name.empty()) entry.at("name").fail("an arm name must not be empty");
  const YamlValue grasp = entry.at("grasp");
  grasp.refuseUnknownKeys(kPoseKeys);
  arm.grasp = readPose(grasp);
  readArmImpedance(entry.at("impedance"), arm);
  return arm;
}

std::vector<ArmParameters> readArms(const YamlValue& arms) {
  arms.requireSequence();
  if (arms.size() == 0) arms.fail("no arms: at least one arm is needed");
  std::vector<ArmParameters> parameters;
  for (std::size_t i = 0; i < arms.size(); ++i) {
    ArmParameters arm = readArmParameters(arms.at(i), i);
    for (std::size_t j = 0; j < i; ++j) {
      if (parameters[j].name == arm.name) {
        throw InputError(arms.file(), arms.childKey(i) + ".name",
                         "arm name '" + arm.name + "' is already used by " + arms.childKey(j));
      }
    }
    parameters.push_back(std::move(arm));
  }
  return parameters;
}

}  // namespace

const std::vector<std::string>& scenarioSectionsReadElsewhere() {
  static const std::vector<std::string> sections = {"controller", "environment", "task",
                                                    "simulation", "noise"};
  return sections;
}

Scenario loadScenario(const std::string& path) {
  return readScenario(loadYamlFile(path));
}

Scenario readScenario(const YamlValue& root) {
  const std::string& path = root.file();
  std::vector<std::string> known = {"gravity", "object", "arms"};
  known.insert(known.end(), scenarioSectionsReadElsewhere().begin(),
               scenarioSectionsReadElsewhere().end());
  root.refuseUnknownKeys(known);

  const Vec3 gravity = readOptional(root, "gravity", Vec3(0.0, 0.0, -9.81), readVector<3>);
  ObjectParameters object = readObjectParameters(root.at("object"));
  std::vector<ArmParameters> arms = readArms(root.at("arms"));
  std::vector<std::string> names;
  for (const ArmParameters& arm : arms) names.push_back(arm.name);

  CooperativeModel model;
  try {
    model = makeCooperativeModel(std::move(object), std::move(arms), gravity);
  } catch (const std::invalid_argument& e) {
    // Everything makeCooperativeModel checks is checked above with the key; this keeps a
    // future model check from escaping as an internal error.
    throw InputError(path, "", e.what());
  }
  return Scenario{path, root, std::move(model), std::move(names)};
}

}  // namespace coop::io
