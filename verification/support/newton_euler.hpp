// An independent solver of the plant of design §3: the object and N virtual end-effector
// bodies, each with its own Newton-Euler equation, joined by rigid grasps (welds) whose
// reaction wrenches are unknowns. It solves the dense KKT system
//
//   object:        m_o a_o                    - sum_i f_i                   = m_o g - f_e + f~_o
//                  J_o^W alpha_o              - sum_i (tau_i + r_i x f_i)
//                                   = -w_o x J_o^W w_o - (tau_e + r_t x f_e) + tau~_o
//   EE body i:     m_i a_i + f_i                                             = F_i,lin
//                  J_i^W alpha_i + tau_i                    = F_i,rot - w_i x J_i^W w_i
//   weld i:        a_i - a_o - alpha_o x r_i                                = w_o x (w_o x r_i)
//                  alpha_i - alpha_o                                         = 0
//
// for the object acceleration [a_o; alpha_o] (COM), each EE body's acceleration
// [a_i; alpha_i] (EE origin) and each weld wrench h_i = [f_i; tau_i] (EE i on the object, about
// the grasp point, world), with r_i = R_WO ^O p_oi, r_t = R_WO ^O p_t, and F_i the impedance
// force of Eq. 7 evaluated from EE i's own pose and twist:
//   F_i = [m_i a_i^d + d_i (v_i^d - v_i) + k_i (p_i^d - p_i);
//          J_i^W alpha_i^d + delta_i (w_i^d - w_i) - kappa_i e(q_i, q_i^d)] + h_i^d + h~_i.
//
// This code shares nothing with model/src/cooperative.cpp; from model/ it uses only the
// parameter and input types, `skew`, `orientationError` and `rigidGraspMotion` (for the
// desired EE motion that Eq. 24 prescribes). It allocates; it is a reference, not a plant.
#pragma once

#include <vector>

#include "coop/model/cooperative.hpp"

namespace coop::verification {

/// Pose of a body's reference frame and twist [v; w] of its origin (world components).
struct BodyState {
  Pose pose;
  Vec6 twist = Vec6::Zero();
};

/// The plant's full state: the object (COM frame {O}) and every EE body (frame {X_i}).
struct PlantState {
  BodyState object;
  std::vector<BodyState> end_effectors;
};

/// The EE states of the welded configuration (Eq. 8-9 written out: p_i = p_o + R_WO ^O p_oi,
/// q_i = q_o (x) ^O q_i, v_i = v_o + w_o x r_i, w_i = w_o).
PlantState weldedPlantState(const CooperativeModel& model, const ObjectState& object);

struct NewtonEulerSolution {
  Vec6 object_acceleration = Vec6::Zero();       ///< [a_COM; alpha_o] (world)
  std::vector<Vec6> end_effector_accelerations;  ///< [a of EE origin; alpha_i] (world)
  std::vector<Vec6> grasp_wrenches;              ///< h_i: EE i on the object, about grasp point
  std::vector<Vec6> impedance_forces;            ///< F_i of Eq. 7 (world, about the EE origin)
  double relative_residual = 0.0;                ///< ||K z - b|| / ||b|| of the KKT solve
};

/// Solves the KKT system above with a full-pivoting LU decomposition.
NewtonEulerSolution solveNewtonEuler(const CooperativeModel& model, const PlantState& state,
                                     const CooperativeInput& input);

}  // namespace coop::verification
