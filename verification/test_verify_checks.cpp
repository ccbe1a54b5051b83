// The checks of `coop verify` (verification/lib), asserted by the suite so that the report and
// the suite cannot disagree: each test runs the same library function the report runs (quick
// sample sizes) and requires its verdict, plus what the check's printed-equation rows claim.
#include <catch2/catch.hpp>
#include <iostream>

#include "coop/sim/scenario_sections.hpp"
#include "coop/verification/check.hpp"
#include "coop/verification/checks.hpp"

using namespace coop::verification;

namespace {

CheckContext quickContext() {
  CheckContext c;
  c.quick = true;
  c.seed = 20240615;
  return c;
}

void show(const CheckResult& r) {
  std::cout << "[" << r.name << "] " << (r.passed ? "PASS" : "FAIL") << " worst " << r.worst_error
            << " (tolerance " << r.tolerance << ", " << r.samples << " samples) at " << r.worst_at
            << "\n";
  for (const ResultRow& row : r.rows)
    std::cout << "    " << row.quantity << ": " << row.value << "\n";
  for (const std::string& n : r.notes) std::cout << "    note: " << n << "\n";
}

const PrintedEquationResult& row(const CheckResult& r, const std::string& equation) {
  for (const PrintedEquationResult& p : r.printed_equations)
    if (p.equation == equation) return p;
  FAIL("no printed-equation row for " << equation << " in " << r.name);
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("verify: reduced model vs Newton-Euler", "[verify]") {
  const CheckResult r = checkReducedVsNewtonEuler(quickContext());
  show(r);
  CHECK(r.samples >= 128);
  CHECK(r.worst_error <= 1e-10);
  CHECK(r.passed);
  // The printed C misses w x J_i w of anisotropic J_i: a visible acceleration error.
  CHECK(row(r, "Eq. 15").printed_error > 1e-3);
}

TEST_CASE("verify: reduced model vs Simbody reference", "[verify]") {
  const CheckResult r = checkReducedVsReference(quickContext());
  show(r);
  CHECK(r.samples >= 64);
  CHECK(r.passed);
}

TEST_CASE("verify: Eq. 15 skew-symmetry and quadratic identity", "[verify]") {
  const CheckResult r = checkCoriolisSkewSymmetry(quickContext());
  show(r);
  CHECK(r.passed);
  const PrintedEquationResult& p = row(r, "Eq. 15");
  CHECK(p.holding_error <= 1e-8);
  CHECK(p.printed_error > 1e-3);  // Hdot - 2C is not skew for the printed C
}

TEST_CASE("verify: Appendix B against finite differences", "[verify]") {
  const CheckResult r = checkAppendixB(quickContext());
  show(r);
  CHECK(r.passed);
  const PrintedEquationResult& p = row(r, "Eq. 47");
  CHECK(p.holding_error <= 1e-7);
  CHECK(p.printed_error > 1e-2);
}

TEST_CASE("verify: Eq. 6 tool Jacobian", "[verify]") {
  const CheckResult r = checkToolJacobian(quickContext());
  show(r);
  CHECK(r.passed);
  CHECK(row(r, "Eq. 6").printed_error > 1e-3);
}

TEST_CASE("verify: grasp matrix properties", "[verify]") {
  const CheckResult r = checkGraspMatrix(quickContext());
  show(r);
  CHECK(r.passed);
}

TEST_CASE("verify: energy conservation without damping and input", "[verify][energy]") {
  const CheckResult r = checkEnergyConservation(quickContext());
  show(r);
  CHECK(r.worst_error <= 1e-8);
  CHECK(r.passed);
}

TEST_CASE("verify: passivity (Eq. 27-32) and the storage function that holds", "[verify][energy]") {
  const CheckResult r = checkPassivity(quickContext());
  show(r);
  CHECK(r.passed);
  const PrintedEquationResult& p = row(r, "Eq. 27");
  CHECK(p.holding_error <= 1e-6);
  // The finding the report states: Eq. 27's V breaks the inequality along these trajectories.
  CHECK(p.printed_error > 1e-2);
}

TEST_CASE("verify: Theorem 1 regulation", "[verify][energy]") {
  const CheckResult r = checkTheorem1Regulation(quickContext());
  show(r);
  CHECK(r.passed);
}

TEST_CASE("verify: a check that throws becomes a failed result, the registry filters",
          "[verify][framework]") {
  CheckRegistry registry;
  registry.add({"throws", "a check that throws",
                [](const CheckContext&) -> CheckResult { throw std::runtime_error("boom"); }});
  registry.add({"passes", "a check that passes", [](const CheckContext&) {
                  CheckResult r;
                  r.tolerance = 1.0;
                  r.worst_error = 0.5;
                  r.judge();
                  return r;
                }});
  const std::vector<CheckResult> results = runChecks(registry, quickContext());
  REQUIRE(results.size() == 2);
  CHECK_FALSE(results[0].passed);
  CHECK(results[0].name == "throws");
  REQUIRE_FALSE(results[0].notes.empty());
  CHECK(results[0].notes[0].find("boom") != std::string::npos);
  CHECK(results[1].passed);
  CHECK(registry.filtered({"pass"}).checks().size() == 1);
  CHECK(builtinChecks().checks().size() >= 9);
}

TEST_CASE("verify: judge fails NaN and errors above tolerance", "[verify][framework]") {
  CheckResult r;
  r.tolerance = 1e-6;
  r.worst_error = 2e-6;
  r.judge();
  CHECK_FALSE(r.passed);
  r.worst_error = std::nan("");
  r.judge();
  CHECK_FALSE(r.passed);
  r.worst_error = 1e-6;
  r.judge();
  CHECK(r.passed);
}

// ---------------------------------------------------------------------------------------
// The closed loop (checks_closed_loop.cpp)

TEST_CASE("verify: closed loop, reduced vs reference plant", "[verify][sim]") {
  const CheckResult r = checkClosedLoopPlants(quickContext());
  show(r);
  CHECK(r.passed);
  CHECK(r.samples == 4001);  // 4 s at the 1 kHz control rate, both ends
  // Not vacuous: the plants differ by rounding, not by nothing (identical results would mean
  // the same plant ran twice).
  CHECK(r.worst_error > 0.0);
  CHECK(r.worst_error < 1.0);
  CHECK(r.figures.size() == 2);
}

TEST_CASE("verify: the paper's claims of design §7 and Fig. 7-14", "[verify][sim]") {
  const CheckResult r = checkPaperClaims(quickContext());
  show(r);
  CHECK(r.passed);
  CHECK(r.samples == 6);  // settling, overshoot, force error, x_min, x_max, z step
  REQUIRE(r.figures.size() == 8);
  for (const Figure& f : r.figures) CHECK(f.svg.find("<svg") != std::string::npos);

  // A wrong controller fails: an underdamped Y axis (D_t = 2 instead of the critical 8)
  // overshoots and settles late.
  coop::sim::ClosedLoopScenario wrong = coop::sim::loadClosedLoopScenario(paperScenarioPath());
  wrong.controller.hic.damping(1) = 2.0;
  const CheckResult bad = checkPaperClaimsOn(wrong, 10.0, true);
  show(bad);
  CHECK_FALSE(bad.passed);
  CHECK(bad.worst_at.find("y_overshoot") != std::string::npos);
}

TEST_CASE("verify: closed loop with noise is reported, not judged", "[verify][sim]") {
  const CheckResult r = checkClosedLoopNoise(quickContext());
  show(r);
  CHECK(r.informational);
  CHECK(r.passed);
  // The known finding: the specified sensor noise drives Y to centimetres RMS, beyond the 1 cm
  // depth (noise off, the Y error after settling is micrometres).
  CHECK(r.worst_error > 0.01);
}

TEST_CASE("verify: checks run in parallel give the serial run's results, in registry order",
          "[verify][framework]") {
  const CheckRegistry registry =
      builtinChecks().filtered({"reduced_vs_newton_euler", "reduced_vs_reference",
                                "coriolis_skew_symmetry", "appendix_b", "tool_jacobian"});
  REQUIRE(registry.checks().size() == 5);
  CheckRunOptions serial;
  serial.jobs = 1;
  serial.progress = coop::io::ProgressMode::Quiet;
  CheckRunOptions parallel = serial;
  parallel.jobs = 3;
  const std::vector<CheckResult> a = runChecks(registry, quickContext(), serial);
  const std::vector<CheckResult> b = runChecks(registry, quickContext(), parallel);
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO(a[k].name);
    CHECK(a[k].name == registry.checks()[k].name);
    CHECK(b[k].name == a[k].name);
    CHECK(b[k].worst_error == a[k].worst_error);  // bit for bit
    CHECK(b[k].worst_at == a[k].worst_at);
    CHECK(b[k].samples == a[k].samples);
    CHECK(b[k].passed == a[k].passed);
    REQUIRE(b[k].rows.size() == a[k].rows.size());
    for (std::size_t i = 0; i < a[k].rows.size(); ++i)
      CHECK(b[k].rows[i].value == a[k].rows[i].value);
  }
}
