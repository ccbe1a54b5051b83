// The peeling environment (Eq. 36 as design §6 reads it), the band-limited white noise and the
// raster supervisor.
#include <catch2/catch.hpp>
#include <cmath>

#include "coop/control/environment.hpp"
#include "coop/control/noise.hpp"
#include "coop/control/task.hpp"

using namespace coop;
using namespace coop::control;

namespace {
PeelingEnvironmentParameters paperWall() {
  PeelingEnvironmentParameters p;
  p.surface.p = Vec3(0, 2, 0);
  p.force_coefficient = 2.0e4;
  p.torque_coefficient = 2.0e3;
  return p;
}
}  // namespace

TEST_CASE("Environment: depth of cut and machining wrench", "[control][environment]") {
  PeelingEnvironmentParameters p = paperWall();
  Pose tool;
  tool.p = Vec3(-0.5, 2.01, 0.3);
  Vec6 twist = Vec6::Zero();
  twist.head<3>() = Vec3(-0.1, 0.05, 0.0);  // the normal velocity does not cut
  CHECK(depthOfCut(p, tool.p) == Approx(0.01));
  const Vec6 h_e = peelingToolWrench(p, tool, twist);
  // On the tool: -A_f d_m v_tan = +20 N along x; h_e is the opposite (the tool drags the
  // material along -x).
  CHECK(h_e[0] == Approx(-20.0));
  CHECK(h_e[1] == Approx(0.0).margin(1e-15));
  CHECK(h_e[2] == Approx(0.0).margin(1e-15));
  // Torque on the tool -A_tau d_m |v_tan| e_y = -2 N m; h_e carries +2.
  CHECK(h_e[4] == Approx(2.0));
  CHECK(h_e[3] == Approx(0.0).margin(1e-15));
  // Power: the tool does positive work on the material (passive environment).
  CHECK(h_e.head<3>().dot(twist.head<3>()) > 0.0);
  // Optional normal thrust pushes the tool out of the material.
  p.normal_coefficient = 1000.0;
  CHECK(peelingToolWrench(p, tool, twist)[1] == Approx(1000.0 * 0.01 * 0.1));
  // Out of the material: nothing.
  tool.p.y() = 1.999;
  CHECK(peelingToolWrench(p, tool, twist).norm() == 0.0);
}

TEST_CASE("Environment: a rotated surface frame", "[control][environment]") {
  PeelingEnvironmentParameters p = paperWall();
  p.surface.q = quatFromRpyDeg(Vec3(0, 0, 90));  // ^C y is world -x
  Pose tool;
  tool.p = p.surface.p + p.surface.q * Vec3(0.2, 0.02, 0.0);
  Vec6 twist = Vec6::Zero();
  twist.head<3>() = p.surface.q * Vec3(0.0, 0.0, 0.1);  // along ^C z
  CHECK(depthOfCut(p, tool.p) == Approx(0.02));
  const Vec6 h_e = peelingToolWrench(p, tool, twist);
  const Vec3 f_C = p.surface.q.conjugate() * h_e.head<3>();
  CHECK(f_C.z() == Approx(2.0e4 * 0.02 * 0.1));
  CHECK((p.surface.q.conjugate() * h_e.tail<3>()).y() == Approx(2.0e3 * 0.02 * 0.1));
}

TEST_CASE("Noise: held for Ts, variance power/Ts, seeded", "[control][noise]") {
  const Vec6 power = (Vec6() << 0.2, 0.2, 0.2, 1.0, 1.0, 0.0).finished();
  const double Ts = 0.1;
  BandLimitedWhiteNoise a(power, Ts, 42, 1), b(power, Ts, 42, 1), c(power, Ts, 43, 1),
      d(power, Ts, 42, 2);
  // Held: constant within [k Ts, (k+1) Ts), including at t = k Ts computed as k' dt.
  const Vec6 first = a.at(0.0);
  CHECK((a.at(0.05) - first).norm() == 0.0);
  CHECK((a.at(0.0999) - first).norm() == 0.0);
  const Vec6 second = a.at(100 * 0.001);
  CHECK((second - first).norm() > 0.0);
  // Same seed and stream, same sequence; another seed or stream, another one.
  CHECK((b.at(0.0) - first).norm() == 0.0);
  CHECK((b.at(0.1) - second).norm() == 0.0);
  CHECK((c.at(0.0) - first).norm() > 0.0);
  CHECK((d.at(0.0) - first).norm() > 0.0);
  // Statistics over many samples: mean 0, variance power / Ts (5 sigma bounds).
  BandLimitedWhiteNoise e(power, Ts, 7, 1);
  const int n = 40000;
  Vec6 sum = Vec6::Zero(), sum2 = Vec6::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec6 v = e.at(k * Ts + 0.5 * Ts);
    sum += v;
    sum2 += v.cwiseProduct(v);
  }
  for (int j = 0; j < 6; ++j) {
    const double var = power[j] / Ts;
    INFO("channel " << j);
    CHECK(std::abs(sum[j] / n) <= 5.0 * std::sqrt(var / n) + 1e-15);
    CHECK(sum2[j] / n == Approx(var).epsilon(5.0 * std::sqrt(2.0 / n)).margin(1e-15));
  }
}

TEST_CASE("Raster supervisor: plunge, -X, -Z, +X, -Z, ...", "[control][task]") {
  RasterTaskParameters p;
  Pose start;  // tool at the origin of {C}
  RasterTaskSupervisor s(p, start);
  CHECK(s.phase() == RasterPhase::Plunge);
  CHECK(s.reference().pose.p.y() == Approx(0.01));
  CHECK(s.reference().wrench.norm() == 0.0);
  CHECK_FALSE(s.update(1.999, Vec3::Zero()));
  CHECK(s.update(2.0, Vec3::Zero()));
  CHECK(s.phase() == RasterPhase::MinusX);
  CHECK(s.reference().wrench[0] == -20.0);
  CHECK(s.reference().wrench[2] == 0.0);
  CHECK_FALSE(s.update(3.0, Vec3(-1.999, 0.01, 0)));
  CHECK(s.update(3.1, Vec3(-2.0, 0.01, 0.001)));
  CHECK(s.phase() == RasterPhase::MinusZAfterMinusX);
  CHECK(s.reference().wrench[0] == 0.0);
  CHECK(s.reference().wrench[2] == -20.0);
  CHECK_FALSE(s.update(4.0, Vec3(-2.0, 0.01, -0.198)));  // 0.2 below the leg's start z
  CHECK(s.update(4.1, Vec3(-2.0, 0.01, -0.1991)));
  CHECK(s.phase() == RasterPhase::PlusX);
  CHECK(s.reference().wrench[0] == 20.0);
  CHECK(s.update(5.0, Vec3(0.0, 0.01, -0.2)));
  CHECK(s.phase() == RasterPhase::MinusZAfterPlusX);
  CHECK(s.update(6.0, Vec3(0.0, 0.01, -0.4)));
  CHECK(s.phase() == RasterPhase::MinusX);
  CHECK(s.legIndex() == 5);
}
