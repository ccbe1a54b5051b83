// makeCooperativeModel refuses invalid parameters (design §9), naming the parameter.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "coop/model/cooperative.hpp"

using namespace coop;

namespace {

ObjectParameters validObject() {
  ObjectParameters o;
  o.mass = 10.0;
  o.inertia = 8.0 * Mat3::Identity();
  o.tool.p = Vec3(-2, 4, 2);
  return o;
}

ArmParameters validArm() {
  ArmParameters a;
  a.grasp.p = Vec3(1, -1, 1);
  a.grasp.q = quatFromRpyDeg(Vec3(30, -30, 20));
  a.mass = 1.2;
  a.inertia = 1.3 * Mat3::Identity();
  a.damping = 12.0 * Mat3::Identity();
  a.stiffness = 2.3 * Mat3::Identity();
  a.rot_damping = 10.0 * Mat3::Identity();
  a.rot_stiffness = 5.0 * Mat3::Identity();
  return a;
}

/// The message of the std::invalid_argument that makeCooperativeModel throws, or "" if none.
std::string refusal(const ObjectParameters& o, const std::vector<ArmParameters>& arms,
                    const Vec3& g = Vec3(0, 0, -9.81)) {
  try {
    makeCooperativeModel(o, arms, g);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Mat3 notPositiveDefinite() {
  return Vec3(1.0, 2.0, 0.0).asDiagonal();
}
Mat3 indefinite() {
  return Vec3(1.0, -0.5, 2.0).asDiagonal();
}
Mat3 asymmetric() {
  Mat3 m = 2.0 * Mat3::Identity();
  m(0, 1) = 0.5;
  return m;
}

}  // namespace

TEST_CASE("makeCooperativeModel accepts valid parameters, PSD (zero) damping and stiffness",
          "[model][validation]") {
  CHECK(refusal(validObject(), {validArm(), validArm()}).empty());
  ArmParameters zero = validArm();
  zero.damping.setZero();
  zero.stiffness.setZero();
  zero.rot_damping.setZero();
  zero.rot_stiffness = Vec3(1.0, 0.0, 2.0).asDiagonal();  // semi-definite
  CHECK(refusal(validObject(), {zero}).empty());
  const CooperativeModel m = makeCooperativeModel(validObject(), {validArm(), zero});
  CHECK(m.numArms() == 2);
  CHECK(m.arms[1].rot_stiffness(1, 1) == 0.0);
}

TEST_CASE("makeCooperativeModel refuses zero arms", "[model][validation]") {
  CHECK(refusal(validObject(), {}).find("arms") != std::string::npos);
}

TEST_CASE("makeCooperativeModel refuses non-positive or non-finite masses", "[model][validation]") {
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    INFO("mass " << bad);
    ObjectParameters o = validObject();
    o.mass = bad;
    CHECK(refusal(o, {validArm()}).find("object.mass") != std::string::npos);
    ArmParameters a = validArm();
    a.mass = bad;
    CHECK(refusal(validObject(), {validArm(), a}).find("arms[1].impedance.mass") !=
          std::string::npos);
  }
}

TEST_CASE("makeCooperativeModel refuses inertias that are not symmetric positive definite",
          "[model][validation]") {
  for (const Mat3& bad : {notPositiveDefinite(), indefinite(), asymmetric(), Mat3(Mat3::Zero()),
                          Mat3(std::numeric_limits<double>::quiet_NaN() * Mat3::Identity())}) {
    INFO("inertia\n" << bad);
    ObjectParameters o = validObject();
    o.inertia = bad;
    CHECK(refusal(o, {validArm()}).find("object.inertia") != std::string::npos);
    ArmParameters a = validArm();
    a.inertia = bad;
    CHECK(refusal(validObject(), {a}).find("arms[0].impedance.inertia") != std::string::npos);
  }
}

TEST_CASE("makeCooperativeModel refuses damping and stiffness that are not symmetric PSD",
          "[model][validation]") {
  for (const Mat3& bad : {indefinite(), asymmetric(), Mat3(-1.0 * Mat3::Identity()),
                          Mat3(std::numeric_limits<double>::infinity() * Mat3::Identity())}) {
    INFO("matrix\n" << bad);
    ArmParameters a = validArm();
    a.damping = bad;
    CHECK(refusal(validObject(), {a}).find("arms[0].impedance.damping") != std::string::npos);
    a = validArm();
    a.stiffness = bad;
    CHECK(refusal(validObject(), {a}).find("arms[0].impedance.stiffness") != std::string::npos);
    a = validArm();
    a.rot_damping = bad;
    CHECK(refusal(validObject(), {a}).find("arms[0].impedance.rot_damping") != std::string::npos);
    a = validArm();
    a.rot_stiffness = bad;
    CHECK(refusal(validObject(), {a}).find("arms[0].impedance.rot_stiffness") != std::string::npos);
  }
}

TEST_CASE("makeCooperativeModel refuses non-unit quaternions and non-finite poses or gravity",
          "[model][validation]") {
  ArmParameters a = validArm();
  a.grasp.q = Quat(1.0, 0.1, 0.0, 0.0);  // |q| = 1.005
  CHECK(refusal(validObject(), {a}).find("arms[0].grasp.orientation") != std::string::npos);
  a = validArm();
  a.grasp.p.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK(refusal(validObject(), {a}).find("arms[0].grasp.position") != std::string::npos);
  ObjectParameters o = validObject();
  o.tool.q = Quat(0.0, 0.0, 0.0, 0.0);
  CHECK(refusal(o, {validArm()}).find("object.tool.orientation") != std::string::npos);
  CHECK(refusal(validObject(), {validArm()}, Vec3(0, 0, std::numeric_limits<double>::infinity()))
            .find("gravity") != std::string::npos);
}
