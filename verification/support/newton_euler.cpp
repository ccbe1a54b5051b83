#include "newton_euler.hpp"

#include <Eigen/LU>

#include "coop/model/grasp.hpp"

namespace coop::verification {

PlantState weldedPlantState(const CooperativeModel& model, const ObjectState& object) {
  PlantState plant;
  plant.object.pose = object.pose;
  plant.object.twist = object.twist;
  const Mat3 R_WO = object.pose.q.toRotationMatrix();
  const Vec3 v_o = object.twist.head<3>();
  const Vec3 w_o = object.twist.tail<3>();
  for (const ArmParameters& arm : model.arms) {
    const Vec3 r_i = R_WO * arm.grasp.p;
    BodyState ee;
    ee.pose.p = object.pose.p + r_i;            // Eq. 8
    ee.pose.q = object.pose.q * arm.grasp.q;    // Eq. 8
    ee.twist.head<3>() = v_o + w_o.cross(r_i);  // Eq. 9
    ee.twist.tail<3>() = w_o;                   // Eq. 9
    plant.end_effectors.push_back(ee);
  }
  return plant;
}

NewtonEulerSolution solveNewtonEuler(const CooperativeModel& model, const PlantState& state,
                                     const CooperativeInput& input) {
  const int n = model.numArms();
  const int unknowns = 6 + 12 * n;
  const int ee_col = 6;            // first column of EE i's acceleration: ee_col + 6 i
  const int weld_col = 6 + 6 * n;  // first column of weld wrench i: weld_col + 6 i
  const int ee_row = 6;
  const int weld_row = 6 + 6 * n;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(unknowns, unknowns);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(unknowns);
  const Mat3 I3 = Mat3::Identity();

  // Object about its COM: gravity, -h_e at the tool point, the disturbance h~_o.
  const Mat3 R_WO = state.object.pose.q.toRotationMatrix();
  const Mat3 J_o_world = R_WO * model.object.inertia * R_WO.transpose();
  const Vec3 w_o = state.object.twist.tail<3>();
  const Vec3 r_t = R_WO * model.object.tool.p;
  const Vec3 f_e = input.tool_wrench.head<3>();
  const Vec3 tau_e = input.tool_wrench.tail<3>();
  K.block<3, 3>(0, 0) = model.object.mass * I3;
  K.block<3, 3>(3, 3) = J_o_world;
  b.head<3>() = model.object.mass * model.gravity - f_e + input.object_disturbance.head<3>();
  b.segment<3>(3) =
      -w_o.cross(J_o_world * w_o) - (tau_e + r_t.cross(f_e)) + input.object_disturbance.tail<3>();

  NewtonEulerSolution solution;
  for (int i = 0; i < n; ++i) {
    const ArmParameters& arm = model.arms[i];
    const BodyState& ee = state.end_effectors[i];
    const Vec3 r_i = R_WO * arm.grasp.p;  // object-fixed grasp point relative to the COM

    // Object rows: + f_i, + tau_i + r_i x f_i.
    K.block<3, 3>(0, weld_col + 6 * i) = -I3;
    K.block<3, 3>(3, weld_col + 6 * i) = -skew(r_i);
    K.block<3, 3>(3, weld_col + 6 * i + 3) = -I3;

    // EE body i: F_i of Eq. 7 from its own pose and twist.
    const Motion desired = rigidGraspMotion(input.desired, arm.grasp);
    const Mat3 R_WX = ee.pose.q.toRotationMatrix();
    const Mat3 J_i_world = R_WX * arm.inertia * R_WX.transpose();
    const Vec3 v_i = ee.twist.head<3>();
    const Vec3 w_i = ee.twist.tail<3>();
    Vec6 F;
    F.head<3>() = arm.mass * desired.acceleration.head<3>() +
                  arm.damping * (desired.twist.head<3>() - v_i) +
                  arm.stiffness * (desired.pose.p - ee.pose.p);
    F.tail<3>() = J_i_world * desired.acceleration.tail<3>() +
                  arm.rot_damping * (desired.twist.tail<3>() - w_i) -
                  arm.rot_stiffness * orientationError(ee.pose.q, desired.pose.q);
    F += input.arm_wrenches[i] + input.arm_disturbances[i];
    solution.impedance_forces.push_back(F);

    const int row = ee_row + 6 * i;
    K.block<3, 3>(row, ee_col + 6 * i) = arm.mass * I3;
    K.block<3, 3>(row + 3, ee_col + 6 * i + 3) = J_i_world;
    K.block<3, 3>(row, weld_col + 6 * i) = I3;          // -h_i acts on the EE
    K.block<3, 3>(row + 3, weld_col + 6 * i + 3) = I3;  // (about the EE origin)
    b.segment<3>(row) = F.head<3>();
    b.segment<3>(row + 3) = F.tail<3>() - w_i.cross(J_i_world * w_i);

    // Weld i at acceleration level: the EE origin moves with the object point r_i and the
    // EE turns with the object.
    const int wrow = weld_row + 6 * i;
    K.block<3, 3>(wrow, ee_col + 6 * i) = I3;
    K.block<3, 3>(wrow, 0) = -I3;
    K.block<3, 3>(wrow, 3) = skew(r_i);  // -alpha_o x r_i = r_i x alpha_o
    b.segment<3>(wrow) = w_o.cross(w_o.cross(r_i));
    K.block<3, 3>(wrow + 3, ee_col + 6 * i + 3) = I3;
    K.block<3, 3>(wrow + 3, 3) = -I3;
  }

  const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  Eigen::VectorXd z = lu.solve(b);
  z += lu.solve(b - K * z);  // one step of iterative refinement
  solution.relative_residual = (K * z - b).norm() / b.norm();
  solution.object_acceleration = z.head<6>();
  for (int i = 0; i < n; ++i) {
    solution.end_effector_accelerations.push_back(z.segment<6>(ee_col + 6 * i));
    solution.grasp_wrenches.push_back(z.segment<6>(weld_col + 6 * i));
  }
  return solution;
}

}  // namespace coop::verification
