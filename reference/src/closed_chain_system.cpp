#include "closed_chain_system.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coop::reference_detail {

namespace {

SimTK::Transform toTransform(const Pose& x) {
  const Quat q = x.q.normalized();
  return SimTK::Transform(SimTK::Rotation(SimTK::Quaternion(q.w(), q.x(), q.y(), q.z())),
                          toSimTK(x.p));
}

bool allFinite(const Vec6& v) {
  return v.allFinite();
}

double maxAbs(const SimTK::Vec6& v) {
  double m = 0.0;
  for (int k = 0; k < 6; ++k) m = std::max(m, std::abs(v[k]));
  return m;
}

/// A rigid body's inertia is J = tr(S) I - S with S (the second moment of its mass) positive
/// semi-definite; equivalently its principal moments satisfy the triangle inequality. Simbody
/// accepts nothing else, so refuse other SPD matrices here with a message naming the key.
void checkPhysicalInertia(const Mat3& J, const std::string& what) {
  const Mat3 S = 0.5 * J.trace() * Mat3::Identity() - J;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (S + S.transpose()), Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() < -1e-9 * J.trace())
    throw ReferenceSetupError(what,
                              "not the inertia of a rigid body (principal moments violate the "
                              "triangle inequality); the Simbody reference cannot represent it");
}

}  // namespace

void checkObjectState(const ObjectState& state) {
  if (!state.pose.p.allFinite()) throw std::invalid_argument("object state: position not finite");
  if (!state.pose.q.coeffs().allFinite() || state.pose.q.norm() < 1e-12)
    throw std::invalid_argument("object state: orientation is not a finite non-zero quaternion");
  if (!allFinite(state.twist)) throw std::invalid_argument("object state: twist not finite");
}

void checkInput(const CooperativeInput& input, int num_arms) {
  if (static_cast<int>(input.arm_wrenches.size()) != num_arms ||
      static_cast<int>(input.arm_disturbances.size()) != num_arms)
    throw std::invalid_argument(
        "reference inputs: arm_wrenches (" + std::to_string(input.arm_wrenches.size()) +
        ") and arm_disturbances (" + std::to_string(input.arm_disturbances.size()) +
        ") must have one entry per arm (" + std::to_string(num_arms) + ")");
  const Motion& d = input.desired;
  if (!d.pose.p.allFinite() || !d.pose.q.coeffs().allFinite() || d.pose.q.norm() < 1e-12 ||
      !allFinite(d.twist) || !allFinite(d.acceleration))
    throw std::invalid_argument(
        "reference inputs: desired object motion not finite or zero "
        "quaternion");
  if (!allFinite(input.tool_wrench) || !allFinite(input.object_disturbance))
    throw std::invalid_argument("reference inputs: tool_wrench or object_disturbance not finite");
  for (int i = 0; i < num_arms; ++i)
    if (!allFinite(input.arm_wrenches[i]) || !allFinite(input.arm_disturbances[i]))
      throw std::invalid_argument("reference inputs: arm " + std::to_string(i + 1) +
                                  " wrench or disturbance not finite");
}

// ---------------------------------------------------------------------------------------
// The force element: impedance law on each EE body (Eq. 7), gravity, -h_e and h~_o on the
// object.

class PlantLoads : public SimTK::Force::Custom::Implementation {
 public:
  explicit PlantLoads(const ClosedChainSystem& plant) : plant_(plant) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const CooperativeInput& input = plant_.inputsAt(s);
    bodyForces[plant_.object_.getMobilizedBodyIndex()] +=
        toSpatialVec(plant_.objectLoadWrench(s, input));
    for (int i = 0; i < plant_.model_.numArms(); ++i)
      bodyForces[plant_.end_effectors_[i].getMobilizedBodyIndex()] +=
          toSpatialVec(plant_.impedanceWrench(i, s, input));
  }

  // The inputs move the springs' set points, so there is no time-invariant potential; the
  // simulator reports the energy itself (ClosedChainSystem::totalEnergy).
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const ClosedChainSystem& plant_;
};

// ---------------------------------------------------------------------------------------

ClosedChainSystem::ClosedChainSystem(const CooperativeModel& model,
                                     ReferenceGraspJoints grasp_joints)
    : model_(makeCooperativeModel(model.object, model.arms, model.gravity)),
      grasp_joints_(grasp_joints),
      matter_(system_),
      forces_(system_) {
  const ObjectParameters& obj = model_.object;
  checkPhysicalInertia(obj.inertia, "object.inertia");
  for (int i = 0; i < model_.numArms(); ++i)
    checkPhysicalInertia(model_.arms[i].inertia,
                         "arms[" + std::to_string(i) + "].impedance.inertia");
  const SimTK::Body::Rigid object_body(
      SimTK::MassProperties(obj.mass, SimTK::Vec3(0), SimTK::Inertia(toSimTK(obj.inertia))));
  object_ = SimTK::MobilizedBody::Free(matter_.Ground(), SimTK::Transform(), object_body,
                                       SimTK::Transform());
  const int n = model_.numArms();
  end_effectors_.reserve(n);
  free_end_effectors_.reserve(n);
  welds_.reserve(n);
  welded_arms_.reserve(n);
  weld_of_arm_.reserve(n);
  X_O_Xi_.reserve(n);
  for (int i = 0; i < n; ++i) {
    const ArmParameters& arm = model_.arms[i];
    const SimTK::Body::Rigid ee_body(
        SimTK::MassProperties(arm.mass, SimTK::Vec3(0), SimTK::Inertia(toSimTK(arm.inertia))));
    X_O_Xi_.push_back(toTransform(arm.grasp));
    if (grasp_joints_ == ReferenceGraspJoints::Constraints || i == 0) {
      free_end_effectors_.emplace_back(matter_.Ground(), SimTK::Transform(), ee_body,
                                       SimTK::Transform());
      end_effectors_.push_back(free_end_effectors_.back());
      weld_of_arm_.push_back(static_cast<int>(welds_.size()));
      welded_arms_.push_back(i);
      // Body 1: the EE body at its own frame {X_i}; body 2: the object at ^O x_i (Eq. 8). The
      // weld's point force acts at the frame origin on body 2, i.e. the grasp point.
      welds_.emplace_back(free_end_effectors_.back(), SimTK::Transform(), object_, X_O_Xi_.back());
    } else {
      // Eq. 8 as a joint: the EE frame {X_i} (mobilizer frame M, the identity on the EE body)
      // is the object's frame ^O x_i (frame F on the object), with no coordinates of its own.
      end_effectors_.push_back(
          SimTK::MobilizedBody::Weld(object_, X_O_Xi_.back(), ee_body, SimTK::Transform()));
      weld_of_arm_.push_back(-1);
    }
  }
  SimTK::Force::Custom(forces_, new PlantLoads(*this));
  inputs_.scratch = CooperativeInput(n);
  system_.realizeTopology();
  default_state_ = system_.getDefaultState();
  system_.realizeModel(default_state_);
}

void ClosedChainSystem::placeBodies(SimTK::State& s, const ObjectState& object) const {
  checkObjectState(object);
  const Quat q_o = object.pose.q.normalized();
  const Vec3 w = object.twist.tail<3>();
  object_.setQ(s, SimTK::Vec7(q_o.w(), q_o.x(), q_o.y(), q_o.z(), object.pose.p.x(),
                              object.pose.p.y(), object.pose.p.z()));
  object_.setU(s,
               SimTK::Vec6(w.x(), w.y(), w.z(), object.twist[0], object.twist[1], object.twist[2]));
  const Mat3 R_WO = q_o.toRotationMatrix();
  for (std::size_t k = 0; k < welded_arms_.size(); ++k) {  // a Weld mobilizer has no q, u
    const ArmParameters& arm = model_.arms[welded_arms_[k]];
    const Vec3 r = R_WO * arm.grasp.p;                               // grasp point from the COM
    const Vec3 p_i = object.pose.p + r;                              // Eq. 8
    const Quat q_i = (q_o * arm.grasp.q.normalized()).normalized();  // Eq. 8
    const Vec3 v_i = object.twist.head<3>() + w.cross(r);            // Eq. 9
    free_end_effectors_[k].setQ(
        s, SimTK::Vec7(q_i.w(), q_i.x(), q_i.y(), q_i.z(), p_i.x(), p_i.y(), p_i.z()));
    free_end_effectors_[k].setU(s, SimTK::Vec6(w.x(), w.y(), w.z(), v_i.x(), v_i.y(), v_i.z()));
  }
}

ObjectState ClosedChainSystem::objectState(const SimTK::State& s) const {
  const SimTK::Vec7& q = object_.getQ(s);
  const SimTK::Vec6& u = object_.getU(s);
  ObjectState x;
  x.pose.q = Quat(q[0], q[1], q[2], q[3]).normalized();
  x.pose.p = Vec3(q[4], q[5], q[6]);
  x.twist << u[3], u[4], u[5], u[0], u[1], u[2];
  return x;
}

const CooperativeInput& ClosedChainSystem::inputsAt(const SimTK::State& s) const {
  if (inputs_.fixed != nullptr) {
    checkInput(*inputs_.fixed, model_.numArms());
    return *inputs_.fixed;
  }
  if (!inputs_.function)
    throw std::logic_error("reference: no inputs set (call setInputFunction first)");
  inputs_.function(s.getTime(), objectState(s), inputs_.scratch);
  checkInput(inputs_.scratch, model_.numArms());
  return inputs_.scratch;
}

// Eq. 7 (design §3), from the EE body's own pose and twist; the desired EE motion follows
// from the desired object motion by the rigid grasp (Eq. 8-10).
Vec6 ClosedChainSystem::impedanceWrench(int i, const SimTK::State& s,
                                        const CooperativeInput& input) const {
  const ArmParameters& arm = model_.arms[i];
  const SimTK::MobilizedBody& ee = end_effectors_[i];
  const SimTK::Transform& X_WX = ee.getBodyTransform(s);
  const SimTK::SpatialVec& V_WX = ee.getBodyVelocity(s);
  const Mat3 R_WX = toEigen(X_WX.R().asMat33());
  const Vec3 p_i = toEigen(X_WX.p());
  const Quat q_i(R_WX);
  const Vec3 w_i = toEigen(V_WX[0]);
  const Vec3 v_i = toEigen(V_WX[1]);
  const Motion desired = rigidGraspMotion(input.desired, arm.grasp);  // Eq. 8-10
  const Mat3 J_W = R_WX * arm.inertia * R_WX.transpose();
  Vec6 F;
  F.head<3>() = arm.mass * desired.acceleration.head<3>() +
                arm.damping * (desired.twist.head<3>() - v_i) +
                arm.stiffness * (desired.pose.p - p_i);
  F.tail<3>() = J_W * desired.acceleration.tail<3>() +
                arm.rot_damping * (desired.twist.tail<3>() - w_i) -
                arm.rot_stiffness * orientationError(q_i, desired.pose.q);
  F += input.arm_wrenches[i] + input.arm_disturbances[i];
  return F;
}

Vec6 ClosedChainSystem::objectLoadWrench(const SimTK::State& s,
                                         const CooperativeInput& input) const {
  const SimTK::Transform& X_WO = object_.getBodyTransform(s);
  const Vec3 p_ot = toEigen(X_WO.R() * toSimTK(model_.object.tool.p));  // tool point - COM
  Vec6 load;
  load.head<3>() = model_.object.mass * model_.gravity;
  load.tail<3>().setZero();
  load += shiftWrench(p_ot, -input.tool_wrench);  // -h_e acts at the tool point
  load += input.object_disturbance;
  return load;
}

ReferenceConstraintErrors ClosedChainSystem::constraintErrors(const SimTK::State& s) const {
  ReferenceConstraintErrors e;
  const bool have_acc = s.getSystemStage() >= SimTK::Stage::Acceleration;
  for (const SimTK::Constraint::Weld& weld : welds_) {
    e.position = std::max(e.position, maxAbs(weld.getPositionErrors(s)));
    e.velocity = std::max(e.velocity, maxAbs(weld.getVelocityErrors(s)));
    if (have_acc) e.acceleration = std::max(e.acceleration, maxAbs(weld.getAccelerationErrors(s)));
  }
  return e;
}

double ClosedChainSystem::weldPower(const SimTK::State& s) const {
  double power = 0.0;
  for (const SimTK::Constraint::Weld& weld : welds_) power += weld.calcPower(s);
  return power;
}

void ClosedChainSystem::readEvaluation(const SimTK::State& s, ReferenceEvaluation& out) const {
  const int n = model_.numArms();
  out.grasp_wrenches.resize(n);
  out.end_effector_reactions.resize(n);
  out.impedance_wrenches.resize(n);
  out.end_effector_accelerations.resize(n);
  out.acceleration = fromSpatialVec(object_.getBodyAcceleration(s));
  const SimTK::Transform& X_WO = object_.getBodyTransform(s);
  const CooperativeInput& input = inputsAt(s);
  const SimTK::MobilizedBodyIndex object_index = object_.getMobilizedBodyIndex();
  for (int i = 0; i < n; ++i) {
    if (weld_of_arm_[i] >= 0) {
      const SimTK::Constraint::Weld& weld = welds_[weld_of_arm_[i]];
      // Constraint forces are in Ground, applied at each body origin, with the sign opposite
      // to applied forces: negate them to get what acts on each body.
      const SimTK::Vector_<SimTK::SpatialVec> forces = weld.getConstrainedBodyForcesAsVector(s);
      for (SimTK::ConstrainedBodyIndex cb(0); cb < weld.getNumConstrainedBodies(); ++cb) {
        const Vec6 on_body = -fromSpatialVec(forces[cb]);
        if (weld.getMobilizedBodyFromConstrainedBody(cb).getMobilizedBodyIndex() == object_index) {
          // About the COM -> about the grasp point: r = COM - grasp point = -R_WO ^O p_oi.
          const Vec3 r_grasp_to_com = -toEigen(X_WO.R() * X_O_Xi_[i].p());
          out.grasp_wrenches[i] = shiftWrench(r_grasp_to_com, on_body);
        } else {
          out.end_effector_reactions[i] = on_body;  // already about the EE origin
        }
      }
    } else {
      // A Weld mobilizer's reactions (Simbody: Jain's F = P+ A+ + z+ across the joint), in
      // Ground and with the sign of applied forces. On the parent at F = ^O x_i: what EE i
      // exerts on the object about the grasp point, h_i. On the EE body at M = {X_i}: what the
      // object exerts on EE i about its origin. F and M coincide (X_FM = identity).
      const SimTK::MobilizedBody& ee = end_effectors_[i];
      out.grasp_wrenches[i] = fromSpatialVec(ee.findMobilizerReactionOnParentAtFInGround(s));
      out.end_effector_reactions[i] = fromSpatialVec(ee.findMobilizerReactionOnBodyAtMInGround(s));
    }
    out.impedance_wrenches[i] = impedanceWrench(i, s, input);
    out.end_effector_accelerations[i] = fromSpatialVec(end_effectors_[i].getBodyAcceleration(s));
  }
  out.constraint_errors = constraintErrors(s);
  out.constraint_error = std::max(out.constraint_errors.position, out.constraint_errors.velocity);
  out.weld_power = weldPower(s);
}

double ClosedChainSystem::totalEnergy(const SimTK::State& s) const {
  system_.realize(s, SimTK::Stage::Velocity);
  const CooperativeInput& input = inputsAt(s);
  double energy = matter_.calcKineticEnergy(s);
  const Vec3 p_o = toEigen(object_.getBodyTransform(s).p());
  energy -= model_.object.mass * model_.gravity.dot(p_o);  // gravity potential
  for (int i = 0; i < model_.numArms(); ++i) {
    const ArmParameters& arm = model_.arms[i];
    const Mat3& kappa = arm.rot_stiffness;
    const double kappa_iso = kappa(0, 0);
    if ((kappa - kappa_iso * Mat3::Identity()).cwiseAbs().maxCoeff() >
        1e-12 * std::max(1.0, std::abs(kappa_iso)))
      throw std::logic_error("reference total energy: arms[" + std::to_string(i) +
                             "].rot_stiffness is not isotropic, the rotational spring has no "
                             "potential");
    const SimTK::Transform& X_WX = end_effectors_[i].getBodyTransform(s);
    const Motion desired = rigidGraspMotion(input.desired, arm.grasp);
    const Vec3 dp = desired.pose.p - toEigen(X_WX.p());
    energy += 0.5 * dp.dot(arm.stiffness * dp);
    energy +=
        rotationalSpringPotential(kappa_iso, Quat(toEigen(X_WX.R().asMat33())), desired.pose.q);
  }
  return energy;
}

}  // namespace coop::reference_detail
