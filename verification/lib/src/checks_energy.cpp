// Section 4.2 along trajectories: energy conservation without damping and input, the storage
// function of Eq. 27 against the passivity inequality of Eq. 31-32, the true energy as a
// storage function that holds, and Theorem 1 (regulation).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "check_util.hpp"
#include "coop/model/cooperative.hpp"
#include "coop/model/grasp.hpp"
#include "coop/reference/reference_simulator.hpp"
#include "coop/verification/checks.hpp"
#include "coop/verification/user_system.hpp"
#include "random_system.hpp"
#include "reference_reduced_integrator.hpp"
#include "reference_systems.hpp"
#include "systems.hpp"

namespace coop::verification {

using detail::sci;
using detail::Worst;

namespace {

// ---------------------------------------------------------------------------------------
// Energies, written body by body (independent of H, K and Eq. 27)

/// Kinetic energy of the object and the welded EE bodies (Eq. 8-9 for the EE twists).
double kineticEnergy(const CooperativeModel& model, const ObjectState& x) {
  const Mat3 R = x.pose.q.toRotationMatrix();
  const Vec3 v = x.twist.head<3>(), w = x.twist.tail<3>();
  double T = 0.5 * model.object.mass * v.squaredNorm() +
             0.5 * w.dot(R * model.object.inertia * R.transpose() * w);
  for (const ArmParameters& arm : model.arms) {
    const Vec3 v_i = v + w.cross(R * arm.grasp.p);
    const Mat3 R_i = R * arm.grasp.q.toRotationMatrix();
    T += 0.5 * arm.mass * v_i.squaredNorm() + 0.5 * w.dot(R_i * arm.inertia * R_i.transpose() * w);
  }
  return T;
}

/// Potential of the arm springs about the desired EE poses that the rigid grasp gives from the
/// desired object pose (Eq. 24): sum 1/2 dp^T k_i dp + 4 kappa_i (1 - |eta_e|) (design §2).
/// Needs isotropic kappa_i.
double springPotential(const CooperativeModel& model, const ObjectState& x, const Pose& desired) {
  double U = 0.0;
  for (const ArmParameters& arm : model.arms) {
    const Pose actual = composePose(x.pose, arm.grasp), target = composePose(desired, arm.grasp);
    const Vec3 dp = actual.p - target.p;
    U += 0.5 * dp.dot(arm.stiffness * dp) +
         rotationalSpringPotential(arm.rot_stiffness(0, 0), actual.q, target.q);
  }
  return U;
}

/// Gravity potential of the object (the EE bodies are not under gravity, design §3).
double gravityPotential(const CooperativeModel& model, const ObjectState& x) {
  return -model.object.mass * model.gravity.dot(x.pose.p);
}

double totalEnergy(const CooperativeModel& model, const ObjectState& x, const Pose& desired) {
  return kineticEnergy(model, x) + springPotential(model, x, desired) + gravityPotential(model, x);
}

/// The state reached from x after time tau along the path with twist x.twist and acceleration
/// acc (second order): enough for a central difference of a function of the state.
ObjectState alongPath(const ObjectState& x, const Vec6& acc, double tau) {
  ObjectState s;
  s.pose.p = x.pose.p + tau * x.twist.head<3>() + 0.5 * tau * tau * acc.head<3>();
  s.pose.q = integrateQuaternion(x.pose.q, x.twist.tail<3>() + 0.5 * tau * acc.tail<3>(), tau);
  s.twist = x.twist + tau * acc;
  return s;
}

/// d/dt f(state) along (twist, acc), fourth-order central difference.
template <class F>
double timeDerivative(const F& f, const ObjectState& x, const Vec6& acc, double tau = 1e-3) {
  return (f(alongPath(x, acc, -2 * tau)) - 8.0 * f(alongPath(x, acc, -tau)) +
          8.0 * f(alongPath(x, acc, tau)) - f(alongPath(x, acc, 2 * tau))) /
         (12.0 * tau);
}

// ---------------------------------------------------------------------------------------
// Plants

enum class PlantKind { Reference, Reduced };

const char* plantName(PlantKind k) {
  return k == PlantKind::Reference ? "Simbody reference" : "reduced model (RK4)";
}

/// A trajectory of either plant, sampled: state and object acceleration.
class TrajectoryPlant {
 public:
  TrajectoryPlant(PlantKind kind, const CooperativeModel& model, const InputFunction& inputs,
                  const ObjectState& x0, double reduced_step, double reference_accuracy)
      : kind_(kind) {
    if (kind == PlantKind::Reference) {
      ReferenceIntegratorOptions options;
      options.accuracy = reference_accuracy;
      options.constraint_tolerance = 1e-12;
      reference_ = std::make_unique<ReferenceSimulator>(model, options);
      reference_->setInputFunction(inputs);
      reference_->initialize(0.0, x0);
    } else {
      reduced_ = std::make_unique<ReducedRk4>(model, inputs, reduced_step);
      reduced_->initialize(0.0, x0);
    }
  }
  void advanceTo(double t) {
    if (reference_)
      reference_->advanceTo(t);
    else
      reduced_->advanceTo(t);
  }
  ObjectState state() const {
    return reference_ ? reference_->getObjectState() : reduced_->state();
  }
  Vec6 acceleration() {
    return reference_ ? reference_->evaluate().acceleration : reduced_->acceleration();
  }
  /// The reference's own total energy (NaN for the reduced plant).
  double referenceEnergy() const {
    return reference_ ? reference_->getTotalEnergy() : std::nan("");
  }
  double constraintError() const { return reference_ ? reference_->getConstraintError() : 0.0; }
  PlantKind kind() const { return kind_; }

 private:
  PlantKind kind_;
  std::unique_ptr<ReferenceSimulator> reference_;
  std::unique_ptr<ReducedRk4> reduced_;
};

/// Isotropic springs and rot. springs (same random magnitudes), optional zero damping.
CooperativeModel withIsotropicSprings(const CooperativeModel& m, bool zero_damping) {
  std::vector<ArmParameters> arms = m.arms;
  for (ArmParameters& a : arms) {
    a.stiffness = a.stiffness.trace() / 3.0 * Mat3::Identity();
    a.rot_stiffness = a.rot_stiffness.trace() / 3.0 * Mat3::Identity();
    if (zero_damping) {
      a.damping.setZero();
      a.rot_damping.setZero();
    }
  }
  return makeCooperativeModel(m.object, arms, m.gravity);
}

struct TrajectoryCase {
  std::string name;
  CooperativeModel model;
  ObjectState x0;
  Pose desired;
};

/// The paper's model and random physical models with isotropic springs (with the context's
/// user system: that system alone, from its start); the start is displaced from the desired pose
/// by up to 0.3 m and 0.5 rad and moving.
std::vector<TrajectoryCase> energyCases(Rng& rng, bool zero_damping, const CheckContext& context) {
  const bool quick = context.quick;
  std::vector<TrajectoryCase> cases;
  auto displaced = [&](TrajectoryCase c) {
    c.desired = c.x0.pose;
    c.x0.pose.p += randomVec3(rng, 0.3);
    const Vec3 r = randomVec3(rng, 0.3);
    c.x0.pose.q = (Quat(Eigen::AngleAxisd(r.norm(), r.normalized())) * c.x0.pose.q).normalized();
    c.x0.twist = randomVec6(rng, 0.5);
    return c;
  };
  if (context.system) {
    cases.push_back(displaced({context.system->label + " (isotropic springs of the same trace)",
                               withIsotropicSprings(context.system->model_under_test, zero_damping),
                               context.system->scenario.simulation.initial_state, Pose()}));
    return cases;
  }
  cases.push_back(displaced(
      {"paper N=3", withIsotropicSprings(paperModel(), zero_damping), paperStartState(), Pose()}));
  const std::vector<std::pair<int, bool>> randoms =
      quick ? std::vector<std::pair<int, bool>>{{2, true}}
            : std::vector<std::pair<int, bool>>{{1, false}, {2, true}, {4, true}, {8, false}};
  for (const auto& [n, aniso] : randoms) {
    TrajectoryCase c{detail::caseName(n, aniso),
                     withIsotropicSprings(randomPhysicalModel(rng, n, aniso), zero_damping),
                     randomState(rng), Pose()};
    c.x0.twist.setZero();
    cases.push_back(displaced(c));
  }
  return cases;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// (a) energy conservation

CheckResult checkEnergyConservation(const CheckContext& context) {
  CheckResult r;
  r.name = "energy_conservation";
  r.title =
      "Section 4.2 (a): with D_i = 0, no external input (h_i^d = h_e = 0, no "
      "disturbance, constant x_o^d) and isotropic springs, the total energy is conserved";
  r.compared =
      "E = kinetic (object + EE bodies) + sum_i 1/2 k_i |p_i - p_i^d|^2 + 4 kappa_i (1 - "
      "|eta_e,i|) - m_o g . p_o, computed body by body from the object state, along "
      "Simbody reference trajectories (RK-Merson, accuracy 1e-10, welds projected) and "
      "reduced-model trajectories (RK4, step 1e-3 s)";
  r.metric =
      "max_t |E(t) - E(0)| / E_flow, E_flow = max_t T + max_t U_spring + max_t |U_g(t) - "
      "U_g(0)| (the energy exchanged between the forms; independent of the gravity datum)";
  r.unit = "fraction of E_flow";
  r.tolerance = 1e-8;
  Rng rng(context.seedFor(r.name));
  const double duration = context.quick ? 3.0 : 20.0;
  const double sample = 0.01;
  const std::vector<TrajectoryCase> cases = energyCases(rng, true, context);
  Worst worst;
  Worst reference_energy_mismatch, kinetic_vs_H;
  Figure drift;
  drift.id = "drift";
  drift.title = "Energy drift without damping or input, (E(t) - E(0)) / E_flow";
  drift.x_label = "t [s]";
  drift.y_label = "relative drift";
  for (const PlantKind kind : {PlantKind::Reference, PlantKind::Reduced}) {
    for (const TrajectoryCase& c : cases) {
      const Pose desired = c.desired;
      const int n = c.model.numArms();
      const InputFunction inputs = [desired, n](double, const ObjectState&, CooperativeInput& in) {
        in = CooperativeInput(n);
        in.desired.pose = desired;
      };
      TrajectoryPlant plant(kind, c.model, inputs, c.x0, 1e-3, 1e-10);
      CooperativeData data(c.model);
      CooperativeInput input(n);
      input.desired.pose = desired;
      const double E0 = totalEnergy(c.model, c.x0, desired);
      const double Ug0 = gravityPotential(c.model, c.x0);
      double max_T = 0, max_U = 0, max_G = 0, max_dE = 0, t_max = 0;
      FigureSeries s;
      s.label = std::string(plantName(kind)) + ", " + c.name;
      std::vector<double> dE;
      const long steps = std::lround(duration / sample);
      for (long k = 0; k <= steps; ++k) {
        const double t = k * sample;
        plant.advanceTo(t);
        const ObjectState x = plant.state();
        const double T = kineticEnergy(c.model, x), U = springPotential(c.model, x, desired);
        if (k % 10 == 0) {  // the body-by-body kinetic energy is 1/2 xd^T H xd (Eq. 14)
          computeArmKinematics(c.model, data, x, input);
          computeInertiaMatrix(c.model, data);
          kinetic_vs_H.update(
              std::abs(T - 0.5 * x.twist.dot(data.H * x.twist)) / std::max(T, 1e-300),
              c.name + ", t = " + sci(t));
        }
        const double G = gravityPotential(c.model, x);
        max_T = std::max(max_T, T);
        max_U = std::max(max_U, U);
        max_G = std::max(max_G, std::abs(G - Ug0));
        const double d = T + U + G - E0;
        if (std::abs(d) > max_dE) {
          max_dE = std::abs(d);
          t_max = t;
        }
        if (kind == PlantKind::Reference && k % 10 == 0) {
          const double e_ref = plant.referenceEnergy();
          reference_energy_mismatch.update(
              std::abs(e_ref - (T + U + G)) / std::max(1.0, std::abs(e_ref)),
              c.name + ", t = " + sci(t));
        }
        s.x.push_back(t);
        dE.push_back(d);
        ++r.samples;
      }
      const double flow = max_T + max_U + max_G;
      for (double& d : dE) d /= flow;
      s.y = dE;
      drift.series.push_back(thinned(s, 600));
      const double rel = max_dE / flow;
      worst.update(rel,
                   std::string(plantName(kind)) + ", " + c.name + ", t = " + sci(t_max) + " s");
      r.addRow(std::string(plantName(kind)) + ", " + c.name, "max |E - E0| / E_flow = " + sci(rel) +
                                                                 " (E_flow = " + sci(flow) +
                                                                 " J, " + sci(duration) + " s)");
    }
  }
  r.worst_error = worst.value;
  r.worst_at = worst.where;
  r.addRow("|E (this check) - ReferenceSimulator::getTotalEnergy| / max(1, |E|), worst",
           sci(reference_energy_mismatch.value));
  r.addRow("|T (body by body) - 1/2 xd^T H xd| / T, worst (H of Eq. 14)", sci(kinetic_vs_H.value));
  r.figures.push_back(drift);
  r.judge();
  return r;
}

// ---------------------------------------------------------------------------------------
// (b) passivity

namespace {

/// Regulation with a passive environment: constant x_o^d, zero desired twist/acceleration;
/// h_o^t = h_g + a smooth wrench, distributed by G^+ (Eq. 23) at the current state; smooth
/// disturbances h~_o, h~_i; the tool wrench a damper on the tool point's twist,
/// h_e = [c_f v_t; c_tau w] (so xd^T J_e^T h_e = V_t^T h_e >= 0).
InputFunction passiveInputs(const CooperativeModel& model, const Pose& desired, Rng& rng) {
  struct P {
    Pose desired;
    Vec6 amp, omega, dist_amp;
    std::vector<Vec6> arm_dist;
    double c_f, c_tau;
    CooperativeModel model;
    std::vector<Vec3> p_oi;
    VecX h;
  };
  auto p = std::make_shared<P>();
  p->desired = desired;
  p->amp = randomVec6(rng, 5.0);
  for (int k = 0; k < 6; ++k) p->omega[k] = uniform(rng, 0.5, 3.0);
  p->dist_amp = randomVec6(rng, 1.0);
  for (int i = 0; i < model.numArms(); ++i) p->arm_dist.push_back(randomVec6(rng, 0.5));
  p->c_f = uniform(rng, 5.0, 30.0);
  p->c_tau = uniform(rng, 1.0, 10.0);
  p->model = model;
  p->p_oi.resize(model.numArms());
  p->h.resize(6 * model.numArms());
  return [p](double t, const ObjectState& x, CooperativeInput& in) {
    in.desired = Motion();
    in.desired.pose = p->desired;
    Vec6 h_ot = Vec6::Zero();
    h_ot.head<3>() = -p->model.object.mass * p->model.gravity;  // h_g
    for (int k = 0; k < 6; ++k) h_ot[k] += p->amp[k] * std::sin(p->omega[k] * t);
    for (int i = 0; i < p->model.numArms(); ++i) p->p_oi[i] = x.pose.q * p->model.arms[i].grasp.p;
    applyGraspPseudoInverse(p->p_oi, h_ot, p->h);  // Eq. 23
    const double s = std::sin(1.3 * t), c = std::cos(0.7 * t);
    for (int i = 0; i < p->model.numArms(); ++i) {
      in.arm_wrenches[i] = p->h.segment<6>(6 * i);
      in.arm_disturbances[i] = s * p->arm_dist[i];
    }
    in.object_disturbance = c * p->dist_amp;
    const Vec3 r_t = x.pose.q * p->model.object.tool.p;
    const Vec3 w = x.twist.tail<3>();
    in.tool_wrench.head<3>() = p->c_f * (x.twist.head<3>() + w.cross(r_t));
    in.tool_wrench.tail<3>() = p->c_tau * w;
  };
}

}  // namespace

CheckResult checkPassivity(const CheckContext& context) {
  CheckResult r;
  r.name = "passivity";
  r.title =
      "Section 4.2 (b), Eq. 27-32: the storage function against dV/dt <= y^T u - y^T D y "
      "(y = xd_o, u = h_o^t + h~_x) along damped trajectories with a passive environment";
  r.compared =
      "dV/dt of Eq. 27 (computeStorageFunction: non-symmetric K of Eq. 17, orientation "
      "error e) and dE/dt of the true energy E (kinetic + spring + gravity), both by "
      "central differences along the Simbody reference trajectory, vs y^T u - y^T D y "
      "(and, for E, the exact balance y^T u - y^T D y - y^T J_e^T h_e)";
  r.metric =
      "worst over samples of |dE/dt - (y^T u - y^T D y - y^T J_e^T h_e)| / P and of the "
      "violation max(0, dE/dt - y^T u + y^T D y) / P, P = |y^T u| + y^T D y + |y^T J_e^T "
      "h_e| (the storage function that holds; Eq. 27's violation is reported, not judged)";
  r.unit = "fraction of the power P";
  r.tolerance = 1e-6;
  Rng rng(context.seedFor(r.name));
  const double duration = context.quick ? 4.0 : 20.0;
  const double sample = 0.02;
  std::vector<TrajectoryCase> cases = energyCases(rng, false, context);
  if (!context.system) {
    // The paper's case with every grasp at the COM: K of Eq. 17 is then symmetric and h_r = 0,
    // so what is left of V's failure is its quadratic orientation potential 1/2 kappa |e|^2.
    TrajectoryCase com = cases.front();
    std::vector<ArmParameters> arms = com.model.arms;
    for (ArmParameters& a : arms) a.grasp.p.setZero();
    com.model = makeCooperativeModel(com.model.object, arms, com.model.gravity);
    com.name = "paper, grasps at the COM (K symmetric, h_r = 0)";
    cases.push_back(com);
  }
  Worst e_residual, e_violation, v_violation, v_residual;
  double com_residual = 0.0;
  double v_violation_watts = 0.0;
  std::string v_where;
  long v_violated_samples = 0;
  Figure margin;
  margin.id = "margin";
  margin.title = "Passivity margin (y^T u - y^T D y - dS/dt) / P for S = V (Eq. 27) and S = E";
  margin.x_label = "t [s]";
  margin.y_label = "relative margin (>= 0 holds)";
  for (const TrajectoryCase& c : cases) {
    const InputFunction inputs = passiveInputs(c.model, c.desired, rng);
    TrajectoryPlant plant(PlantKind::Reference, c.model, inputs, c.x0, 1e-3, 1e-10);
    CooperativeData data(c.model), work(c.model);
    CooperativeInput input(c.model.numArms());
    FigureSeries sv{"V of Eq. 27, " + c.name, {}, {}}, se{"true energy E, " + c.name, {}, {}};
    Worst case_violation, case_residual;
    long case_violated = 0, case_samples = 0;
    const long steps = std::lround(duration / sample);
    for (long k = 1; k <= steps; ++k) {
      const double t = k * sample;
      plant.advanceTo(t);
      const ObjectState x = plant.state();
      const Vec6 acc = plant.acceleration();
      inputs(t, x, input);
      computeReducedModel(c.model, data, x, input);
      const Vec6& y = x.twist;
      const double P_u = y.dot(data.h_od + data.h_x_tilde);  // u = h_o^t + h~_x
      const double P_D = y.dot(data.D * y);
      const double P_e = y.dot(data.tool_wrench_on_com);  // y^T J_e^T h_e >= 0 (passive)
      const double P = std::abs(P_u) + P_D + std::abs(P_e) + 1e-12;
      const auto V = [&](const ObjectState& s) {
        computeReducedModel(c.model, work, s, input);
        return computeStorageFunction(c.model, work, s);
      };
      const auto E = [&](const ObjectState& s) { return totalEnergy(c.model, s, c.desired); };
      const double dV = timeDerivative(V, x, acc), dE = timeDerivative(E, x, acc);
      const std::string at = c.name + ", t = " + sci(t) + " s";
      e_residual.update(std::abs(dE - (P_u - P_D - P_e)) / P, at);
      e_violation.update(std::max(0.0, dE - (P_u - P_D)) / P, at);
      v_residual.update(std::abs(dV - (P_u - P_D - P_e)) / P, at);
      case_residual.update(std::abs(dV - (P_u - P_D - P_e)) / P, at);
      const double v_margin = P_u - P_D - dV;
      if (v_margin < 0) ++v_violated_samples, ++case_violated;
      ++case_samples;
      case_violation.update(std::max(0.0, -v_margin / P), at);
      if (-v_margin / P > v_violation.value) {
        v_violation_watts = -v_margin;
        v_where = at + ": dV/dt = " + sci(dV) + " W, y^T u - y^T D y = " + sci(P_u - P_D) + " W";
      }
      v_violation.update(std::max(0.0, -v_margin / P), at);
      sv.x.push_back(t);
      sv.y.push_back(v_margin / P);
      se.x.push_back(t);
      se.y.push_back((P_u - P_D - dE) / P);
      ++r.samples;
    }
    r.addRow(
        "V (Eq. 27), " + c.name,
        "worst relative violation " + sci(case_violation.value) +
            (case_violation.where.empty() ? std::string() : " (" + case_violation.where + ")") +
            ", " + std::to_string(case_violated) + " of " + std::to_string(case_samples) +
            " samples violate; worst Eq. 29 balance residual " + sci(case_residual.value));
    if (!context.system && &c == &cases.back()) com_residual = case_residual.value;
    if (&c == &cases.front() || &c == &cases.back() || (cases.size() > 1 && &c == &cases[1])) {
      margin.series.push_back(thinned(sv, 800));
      margin.series.push_back(thinned(se, 800));
    }
  }
  r.worst_error = std::max(e_residual.value, e_violation.value);
  r.worst_at = e_residual.value >= e_violation.value ? e_residual.where : e_violation.where;
  r.addRow("E: worst |dE/dt - (y^T u - y^T D y - y^T J_e^T h_e)| / P",
           sci(e_residual.value) + " (" + e_residual.where + ")");
  r.addRow("E: worst violation of dE/dt <= y^T u - y^T D y, relative to P", sci(e_violation.value));
  r.addRow("V (Eq. 27): worst violation of dV/dt <= y^T u - y^T D y, relative to P",
           sci(v_violation.value) + " = " + sci(v_violation_watts) + " W at " + v_where);
  r.addRow("V (Eq. 27): samples that violate the inequality",
           std::to_string(v_violated_samples) + " of " + std::to_string(r.samples));
  r.addRow("V (Eq. 27): worst |dV/dt - (y^T u - y^T D y - y^T J_e^T h_e)| / P (Eq. 29 balance)",
           sci(v_residual.value) + " (" + v_residual.where + ")");
  r.notes.push_back(
      "Eq. 27's V uses 1/2 (x_o - x_o^d)^T K (x_o - x_o^d) with the non-symmetric, "
      "configuration-dependent K of Eq. 17 and leaves out h_r (Eq. 19), which is not zero when "
      "the object is rotated away from x_o^d; its derivative is then not the spring power, and "
      "Eq. 29 does not hold. With every grasp at the COM (K symmetric, h_r = 0) one cause is "
      "left: V's rotational term 1/2 kappa |e|^2 = 2 kappa (1 - eta_e^2) has the rate kappa "
      "|eta_e| w . e, not the spring power kappa w . e (it is not the potential 4 kappa (1 - "
      "|eta_e|) of the torque -kappa e), so Eq. 29 is off by (1 - |eta_e|) kappa w . e, a "
      "relative " +
      sci(com_residual) +
      " on that trajectory, where the environment's dissipation happens to cover it. The "
      "storage function that holds is the true energy E = "
      "1/2 xd^T H "
      "xd + sum_i [1/2 k_i |p_i - p_i^d|^2 + 4 kappa_i (1 - |eta_e,i|)] - m_o g . p_o, with "
      "dE/dt = -xd^T D xd + xd^T (h_o^t + h~_x) - xd^T J_e^T h_e exactly, so Lemma 1 holds "
      "with E in place of V.");
  r.figures.push_back(margin);
  PrintedEquationResult p;
  p.equation = "Eq. 27";
  p.spot =
      "storage function for the passivity inequality of Eq. 31-32 (K of Eq. 17 not "
      "symmetric)";
  p.printed_form = "V = 1/2 xd^T H xd + 1/2 (x_o - x_o^d)^T K (x_o - x_o^d) + x_o^T h_g";
  p.holding_form =
      "E = 1/2 xd^T H xd + sum_i [1/2 k_i |p_i - p_i^d|^2 + 4 kappa_i (1 - "
      "|eta_e,i|)] - m_o g . p_o";
  p.printed_error = v_violation.value;
  p.holding_error = e_violation.value;
  p.samples = r.samples;
  p.metric =
      "max violation of dS/dt <= y^T u - y^T D y relative to P = |y^T u| + y^T D y + "
      "|y^T J_e^T h_e|, along Simbody trajectories with a damper environment";
  r.printed_equations.push_back(p);
  r.judge();
  return r;
}

// ---------------------------------------------------------------------------------------
// (c) Theorem 1

namespace {

/// Jacobian of the regulated closed loop at the equilibrium x_o = x_o^d, xd_o = 0, in the
/// coordinates z = [dp; dtheta; v; w] (q = exp(dtheta) q_d), by central differences.
Eigen::Matrix<double, 12, 12> linearizedDynamics(const CooperativeModel& model,
                                                 const InputFunction& inputs, const Pose& desired,
                                                 double* equilibrium_acceleration) {
  CooperativeData data(model);
  CooperativeInput input(model.numArms());
  auto f = [&](const Eigen::Matrix<double, 12, 1>& z) {
    ObjectState x;
    x.pose.p = desired.p + z.segment<3>(0);
    x.pose.q = integrateQuaternion(desired.q, z.segment<3>(3), 1.0);
    x.twist = z.tail<6>();
    inputs(0.0, x, input);
    const Vec6 acc = forwardDynamics(model, data, x, input);
    Eigen::Matrix<double, 12, 1> dz;
    dz << x.twist, acc;
    return dz;
  };
  const Eigen::Matrix<double, 12, 1> zero = Eigen::Matrix<double, 12, 1>::Zero();
  *equilibrium_acceleration = f(zero).tail<6>().norm();
  Eigen::Matrix<double, 12, 12> A;
  const double h = 1e-6;
  for (int j = 0; j < 12; ++j) {
    Eigen::Matrix<double, 12, 1> dz = zero;
    dz[j] = h;
    A.col(j) = (f(dz) - f(-dz)) / (2 * h);
  }
  return A;
}

}  // namespace

/// Why Theorem 1 does not apply to the scenario's task, or "" when it does: Theorem 1 is the
/// free-motion regulation of the object impedance to a constant x_o^d, so it applies to a task
/// that never selects a force axis (a waypoint task in position control, whose last segment's
/// end is held); a raster or a task with force axes is hybrid force/position tracking.
std::string theorem1NotApplicable(const sim::ClosedLoopScenario& scenario) {
  if (scenario.task_type == sim::TaskType::Raster)
    return "the scenario's task is the force-controlled raster (a tracking task), not a "
           "regulation to a constant x_o^d";
  if (scenario.task_type != sim::TaskType::Waypoints)
    return std::string("the scenario's task (") + sim::taskTypeName(scenario.task_type) +
           ") is not a waypoint task in position control";
  bool force = false;
  for (bool axis : scenario.controller.hic.force_axis) force = force || axis;
  for (const control::WaypointSegment& segment : scenario.waypoints.segments)
    if (segment.sets_force_axes)
      for (bool axis : segment.force_axes) force = force || axis;
  if (force)
    return "the scenario's task selects a force axis (hybrid force/position control), not the "
           "free-motion regulation of Theorem 1";
  return "";
}

CheckResult checkTheorem1Regulation(const CheckContext& context) {
  if (context.system) {
    const std::string reason = theorem1NotApplicable(context.system->scenario);
    if (!reason.empty())
      return detail::notApplicable("theorem1_regulation", "Theorem 1: regulation", reason);
  }
  CheckResult r;
  r.name = "theorem1_regulation";
  r.title =
      "Theorem 1 (Section 4.2.2): without uncertainty the object converges to a constant "
      "x_o^d (regulation, gravity compensated by h_o^t = h_g through G^+)";
  r.compared =
      "pose error |x_o - x_o^d| = sqrt(|p_o - p_o^d|^2 + angle^2) along reduced-model "
      "trajectories (RK4, step 1e-3 s) vs the slowest eigenvalue of the closed loop "
      "linearized at x_o^d";
  r.metric =
      "worst over cases of |fitted rate - predicted rate| / predicted rate; the fitted "
      "rate is the least-squares slope of -ln|x_o - x_o^d| while it falls from 1e-2 to 1e-9 of "
      "its start";
  r.unit = "relative error";
  r.tolerance = 0.05;
  Rng rng(context.seedFor(r.name));
  std::vector<TrajectoryCase> cases = energyCases(rng, false, context);
  Worst rate_error, final_ratio, energy_increase;
  bool all_stable = true;
  Figure decay;
  decay.id = "decay";
  decay.title = "Regulation error |x_o - x_o^d| (Theorem 1)";
  decay.x_label = "t [s]";
  decay.y_label = "|x_o - x_o^d|";
  decay.log_y = true;
  for (TrajectoryCase& c : cases) {
    c.x0.twist = randomVec6(rng, 0.3);
    const Pose desired = c.desired;
    const CooperativeModel& model = c.model;
    auto p_oi = std::make_shared<std::vector<Vec3>>(model.numArms());
    auto h = std::make_shared<VecX>(6 * model.numArms());
    const InputFunction inputs = [desired, &model, p_oi, h](double, const ObjectState& x,
                                                            CooperativeInput& in) {
      in.desired = Motion();
      in.desired.pose = desired;
      Vec6 h_g = Vec6::Zero();
      h_g.head<3>() = -model.object.mass * model.gravity;
      for (int i = 0; i < model.numArms(); ++i) (*p_oi)[i] = x.pose.q * model.arms[i].grasp.p;
      applyGraspPseudoInverse(*p_oi, h_g, *h);  // Eq. 23 with h_o^t = h_g
      for (int i = 0; i < model.numArms(); ++i) in.arm_wrenches[i] = h->segment<6>(6 * i);
    };
    double eq_acc = 0.0;
    const Eigen::Matrix<double, 12, 12> A = linearizedDynamics(model, inputs, desired, &eq_acc);
    const Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> eig(A, false);
    double slowest = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 12; ++k) slowest = std::max(slowest, eig.eigenvalues()[k].real());
    const double predicted = -slowest;
    all_stable = all_stable && predicted > 0.0;
    // Long enough for the slowest mode to fall by e^-22 (about 3e-10), 20 s to 600 s.
    const double duration = predicted > 0.0 ? std::clamp(22.0 / predicted, 20.0, 600.0) : 60.0;
    const double sample = duration / 2400.0;

    const auto error = [&](const ObjectState& x) {
      return std::sqrt((x.pose.p - desired.p).squaredNorm() +
                       std::pow(detail::rotationAngle(x.pose.q, desired.q), 2));
    };
    // Without gravity's share (compensated), E' = T + U_spring decreases: dE'/dt = -xd^T D xd.
    const auto storage = [&](const ObjectState& x) {
      return kineticEnergy(model, x) + springPotential(model, x, desired);
    };
    // The reduced model for every case; the full run repeats the paper's case on the reference.
    std::vector<PlantKind> kinds = {PlantKind::Reduced};
    if (!context.quick && c.name == "paper N=3") kinds.push_back(PlantKind::Reference);
    for (const PlantKind kind : kinds) {
      const std::string label = std::string(plantName(kind)) + ", " + c.name;
      TrajectoryPlant plant(kind, model, inputs, c.x0, 1e-3, 1e-10);
      FigureSeries s{label, {}, {}};
      const double e0 = error(c.x0);
      double previous = storage(c.x0), first = previous;
      const long steps = std::lround(duration / sample);
      double e_final = e0;
      for (long k = 0; k <= steps; ++k) {
        const double t = k * sample;
        plant.advanceTo(t);
        const ObjectState x = plant.state();
        const double e = error(x);
        e_final = e;
        s.x.push_back(t);
        s.y.push_back(e);
        const double S = storage(x);
        energy_increase.update(std::max(0.0, S - previous) / first, label + ", t = " + sci(t));
        previous = S;
        ++r.samples;
      }
      // The asymptotic rate: least squares of ln e over the samples after e first fell below
      // 1e-2 e(0), down to 1e-9 e(0) (below, rounding and the integrator set the floor).
      double st = 0, stt = 0, sl = 0, stl = 0;
      int fitted = 0;
      bool started = false;
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        started = started || s.y[k] < 1e-2 * e0;
        if (!started || s.y[k] < 1e-9 * e0) continue;
        const double t = s.x[k], l = std::log(s.y[k]);
        st += t;
        stt += t * t;
        sl += l;
        stl += t * l;
        ++fitted;
      }
      const double slope =
          fitted >= 20 ? (fitted * stl - st * sl) / (fitted * stt - st * st) : std::nan("");
      const double rate = -slope;
      const double rel = std::abs(rate - predicted) / predicted;
      rate_error.update(rel, label);
      final_ratio.update(e_final / e0, label);
      decay.series.push_back(thinned(s, 600));
      r.addRow(label, "|e(0)| = " + sci(e0) + ", |e(" + sci(duration) + " s)| = " + sci(e_final) +
                          "; fitted rate " + sci(rate) + " 1/s, predicted (slowest eigenvalue) " +
                          sci(predicted) + " 1/s; |acc| at x_o^d " + sci(eq_acc));
    }
  }
  r.worst_error = all_stable ? rate_error.value : std::numeric_limits<double>::infinity();
  r.worst_at = rate_error.where;
  r.addRow("largest |e(T)| / |e(0)|", sci(final_ratio.value) + " (" + final_ratio.where + ")");
  r.addRow(
      "largest increase of T + U_spring between samples, relative to its start "
      "(should be 0: dE'/dt = -xd^T D xd)",
      sci(energy_increase.value));
  if (!all_stable) r.notes.push_back("a linearized closed loop has an eigenvalue with Re >= 0");
  r.figures.push_back(decay);
  r.judge();
  // Theorem 1's claim itself: convergence, and the Lyapunov function T + U_spring never grows.
  if (!(final_ratio.value <= 1e-3)) {
    r.passed = false;
    r.notes.push_back("FAIL: the error did not fall below 1e-3 of its start within the run");
  }
  if (!(energy_increase.value <= 1e-9)) {
    r.passed = false;
    r.notes.push_back("FAIL: T + U_spring increased although dE'/dt = -xd^T D xd <= 0");
  }
  return r;
}

// ---------------------------------------------------------------------------------------

}  // namespace coop::verification
