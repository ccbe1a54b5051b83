// The fast reduced model (coop/model/cooperative.hpp) against its textbook transcription
// (coop/model/textbook.hpp): forwardAcceleration, forwardAccelerationMatrixFree and
// forwardDynamics, and every term they form (H, C, D, K, the input wrenches, F_i, the grasp
// wrenches), equal to 1e-12 relative for N = 1..8 arms, isotropic, anisotropic and mixed
// parameters. The textbook itself is held to the Newton-Euler solve of the plant (independent of
// both).
#include <algorithm>
#include <catch2/catch.hpp>
#include <iostream>
#include <string>

#include "coop/model/cooperative.hpp"
#include "coop/model/textbook.hpp"
#include "newton_euler.hpp"
#include "random_system.hpp"

using namespace coop;
using namespace coop::verification;

namespace {

constexpr unsigned kSeed = 20261216u;
constexpr int kStatesPerCase = 20;
constexpr double kTolerance = 1e-12;

template <class A, class B>
double relativeError(const A& value, const B& reference) {
  return (value - reference).norm() / reference.norm();
}

/// Records the worst relative error of each named quantity and checks it against kTolerance.
struct Comparison {
  std::vector<std::pair<std::string, double>> worst;
  template <class A, class B>
  void operator()(const std::string& what, const A& fast, const B& textbook) {
    const double error = relativeError(fast, textbook);
    INFO(what << ": relative error " << error);
    CHECK(error <= kTolerance);
    auto it =
        std::find_if(worst.begin(), worst.end(), [&](const auto& w) { return w.first == what; });
    if (it == worst.end()) {
      worst.emplace_back(what, error);
    } else {
      it->second = std::max(it->second, error);
    }
  }
};

}  // namespace

TEST_CASE("Fast model equals the textbook Eq. 13-21 and 38", "[model][textbook]") {
  const int n = GENERATE(range(1, 9));
  // 0: every parameter a multiple of I; 1: none; 2: mixed, the even arms' parameters multiples
  // of I (the fast model then takes both its scalar and its matrix paths in one evaluation).
  const int parameters = GENERATE(0, 1, 2);
  const bool anisotropic = parameters != 0;
  const char* kind = parameters == 0 ? "isotropic" : parameters == 1 ? "anisotropic" : "mixed";
  Rng rng(kSeed + 3 * n + parameters);
  Comparison compare;
  double worst_ne = 0.0;
  for (int k = 0; k < kStatesPerCase; ++k) {
    CooperativeModel model = randomModel(rng, n, anisotropic);
    if (parameters == 2) {
      for (int i = 0; i < n; i += 2) {
        ArmParameters& arm = model.arms[i];
        for (Mat3* m :
             {&arm.inertia, &arm.damping, &arm.stiffness, &arm.rot_damping, &arm.rot_stiffness})
          *m = m->trace() / 3.0 * Mat3::Identity();
      }
      if (n > 1) REQUIRE_FALSE(ScalarOrMatrix3(model.arms[1].damping).isScalar());
      REQUIRE(ScalarOrMatrix3(model.arms[0].damping).isScalar());
    }
    const ObjectState state = randomState(rng);
    const CooperativeInput input = randomInput(rng, state, n);
    INFO("N = " << n << ", " << kind << ", sample " << k);
    const textbook::Equation13Terms t = textbook::equation13Terms(model, state, input);
    const textbook::Dynamics dyn = textbook::forwardDynamics(model, state, input);

    CooperativeData lean(model);
    compare("forwardAcceleration", forwardAcceleration(model, lean, state, input),
            dyn.acceleration);
    compare("H", lean.H, t.H);
    compare("C", lean.C, t.C);
    compare("D", lean.D, t.D);
    compare("K", lean.K, t.K);
    compare("h_x^d", lean.h_xd, t.h_xd);
    compare("h_r", lean.h_r, t.h_r);
    compare("h_o^d", lean.h_od, t.h_od);
    compare("h~_x", lean.h_x_tilde, t.h_x_tilde);
    compare("h_g", lean.h_g, t.h_g);
    compare("J_e^T h_e", lean.tool_wrench_on_com, t.tool_wrench_on_com);
    compare("x_o - x_o^d", lean.pose_error, t.pose_error);
    computeCoriolisMatrixAsPrinted(model, lean, state);
    compare("C as printed", lean.C_as_printed, textbook::coriolisMatrixAsPrinted(model, state));

    CooperativeData free(model);
    compare("forwardAccelerationMatrixFree",
            forwardAccelerationMatrixFree(model, free, state, input), dyn.acceleration);

    CooperativeData full(model);
    compare("forwardDynamics", forwardDynamics(model, full, state, input), dyn.acceleration);
    std::vector<Vec3> p_oi;
    for (int i = 0; i < n; ++i) {
      const std::string arm = " (arm " + std::to_string(i) + ")";
      compare("h_i" + arm, full.arms[i].grasp_wrench, dyn.grasp_wrenches[i]);
      compare("F_i" + arm, full.arms[i].impedance_force, dyn.impedance_forces[i]);
      p_oi.push_back(full.arms[i].p_oi);
    }
    compare("G", MatX(graspMatrix(p_oi)), textbook::graspMatrix(model, state));

    // The textbook against the plant's Newton-Euler solve (shares nothing with either).
    const NewtonEulerSolution ne = solveNewtonEuler(model, weldedPlantState(model, state), input);
    const double ne_error = relativeError(dyn.acceleration, ne.object_acceleration);
    CHECK(ne_error <= 1e-10);
    worst_ne = std::max(worst_ne, ne_error);
    for (int i = 0; i < n; ++i)
      CHECK(relativeError(dyn.grasp_wrenches[i], ne.grasp_wrenches[i]) <= 1e-10);
  }
  double worst = 0.0;
  std::string worst_what;
  for (const auto& w : compare.worst) {
    if (w.second >= worst) worst = w.second, worst_what = w.first;
  }
  std::cout << "[textbook] N = " << n << ", " << kind << ": max relative error fast vs textbook "
            << worst << " (" << worst_what << "), textbook vs Newton-Euler " << worst_ne << " ("
            << kStatesPerCase << " states)\n";
}
