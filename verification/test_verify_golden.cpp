// The golden-trajectory regression (verification/lib golden.hpp): the files round-trip every
// digit, the comparison sees a change just above tolerance, and the tolerance sits between the
// reference plant's integration error (what a compiler change can move) and a physical change.
// The comparison of the committed fixtures/golden is the CTest test golden_compare (the CLI).
#include <catch2/catch.hpp>
#include <filesystem>
#include <iostream>

#include "coop/verification/golden.hpp"

using namespace coop::verification;

namespace {

const GoldenCase& goldenCase(const std::vector<GoldenCase>& cases, const std::string& name) {
  for (const GoldenCase& c : cases)
    if (c.name == name) return c;
  FAIL("no golden case " << name);
  throw std::logic_error("unreachable");
}

/// The largest column difference as a fraction of its tolerance.
double worstFraction(const std::vector<GoldenColumnDifference>& differences) {
  double worst = 0.0;
  for (const GoldenColumnDifference& d : differences) {
    INFO(d.column << ": " << d.max_difference << " (tolerance " << d.tolerance << ")");
    worst = std::max(worst, d.max_difference / d.tolerance);
  }
  return worst;
}

}  // namespace

TEST_CASE("golden: written files read back to every digit; a change above tolerance is seen",
          "[verify][golden]") {
  const std::string dir = (std::filesystem::temp_directory_path() / "coop-golden-test").string();
  const std::vector<GoldenCase> cases = generateGoldenCases(dir);
  REQUIRE(cases.size() == 4);
  const GoldenCase& c = goldenCase(cases, "random_n1_smooth");
  const GoldenTrajectory g = simulateGoldenCase(c, dir);
  REQUIRE(g.rows.size() == 101);  // 2 s at 50 Hz

  std::filesystem::remove_all(dir);
  GoldenSet written;
  putGoldenCase(written, c, g);
  writeGoldenSet(dir, written);
  const GoldenSet set = readGoldenSet(dir);
  REQUIRE(set.trajectories.size() == 1);
  CHECK(set.trajectories[0].rows == g.rows);  // %.17g round-trips
  // The stored definition (model with every digit) reproduces the trajectory exactly.
  CHECK(worstFraction(compareGoldenTrajectories(set.trajectories[0],
                                                simulateGoldenCase(set.cases[0], dir))) == 0.0);

  // One value moved by twice its tolerance fails the comparison, at that column and time.
  GoldenTrajectory moved = g;
  moved.rows[50][2] += 2.0 * g.columns[2].tolerance;
  const auto differences = compareGoldenTrajectories(set.trajectories[0], moved);
  CHECK_FALSE(differences[2].passed());
  CHECK(differences[2].at_time == Approx(1.0));
  CHECK(differences[1].passed());
  // A shorter fresh run compares the rows it has; a missing column fails every column.
  GoldenTrajectory shorter = g;
  shorter.rows.resize(40);
  CHECK(worstFraction(compareGoldenTrajectories(set.trajectories[0], shorter)) == 0.0);
  GoldenTrajectory missing = g;
  missing.columns.pop_back();
  CHECK_FALSE(compareGoldenTrajectories(set.trajectories[0], missing)[0].passed());
  std::filesystem::remove_all(dir);
}

TEST_CASE("golden: the tolerance is above the integration error, below a physical change",
          "[verify][golden][reference]") {
  const std::vector<GoldenCase> cases = generateGoldenCases(".");
  const GoldenCase& c = goldenCase(cases, "random_n2_smooth");
  const GoldenTrajectory g = simulateGoldenCase(c, ".");

  // The reference at a 100x tighter accuracy: what a different step sequence (a compiler or
  // flag change) can move is of this order; the tolerance must leave a wide margin.
  GoldenCase tighter = c;
  tighter.definition["accuracy"] = 1e-12;
  const double integration =
      worstFraction(compareGoldenTrajectories(g, simulateGoldenCase(tighter, ".")));
  // A relative change of 1e-6 of the object's mass must be seen.
  GoldenCase heavier = c;
  heavier.definition["model"]["object"]["mass"] =
      c.definition["model"]["object"]["mass"].get<double>() * (1.0 + 1e-6);
  const double physical =
      worstFraction(compareGoldenTrajectories(g, simulateGoldenCase(heavier, ".")));
  std::cout << "[golden] worst difference as a fraction of the tolerance: accuracy 1e-10 vs 1e-12 "
            << integration << ", object mass x (1 + 1e-6) " << physical << "\n";
  CHECK(integration < 0.1);
  CHECK(physical > 1.0);
}
