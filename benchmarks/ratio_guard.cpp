// The speed guard of the fast reduced model (a CTest, `ratio_guard`): each fast evaluation must
// be at least kMinimumRatio times as fast as its textbook transcription (coop/model/textbook.hpp),
// both timed interleaved in this one process (benchmarks/speed_ratio.hpp), so that the guard
// holds on a loaded or slow machine where an absolute time would not. Prints one line per case;
// exit 1 when a ratio is below the minimum, 77 (skipped) in a build without optimization.
#include <cstdio>

#include "speed_ratio.hpp"

namespace {

constexpr double kMinimumRatio = 2.5;
constexpr int kRounds = 201;  // rounds of interleaved batches; the median ratio is kept
constexpr int kBatch = 128;   // evaluations per batch

struct Case {
  coop::bench::Evaluation evaluation;
  int num_arms;
  bool anisotropic;
};

}  // namespace

int main() {
#if !defined(__OPTIMIZE__) || !defined(NDEBUG)
  std::printf("ratio_guard: skipped: not an optimized build without assertions\n");
  return 77;
#else
  using coop::bench::Evaluation;
  const Case cases[] = {{Evaluation::kForwardAcceleration, 3, true},
                        {Evaluation::kForwardAcceleration, 3, false},
                        {Evaluation::kMatrixFree, 3, true},
                        {Evaluation::kForwardDynamics, 3, true},
                        {Evaluation::kForwardAcceleration, 8, true}};
  bool ok = true;
  for (const Case& c : cases) {
    const coop::bench::SpeedRatio r =
        coop::bench::measureSpeedRatio(c.evaluation, c.num_arms, c.anisotropic, kRounds, kBatch);
    const bool pass = r.ratio >= kMinimumRatio;
    ok = ok && pass;
    std::printf("%-30s N = %d %-11s fast %8.1f ns, textbook %8.1f ns, ratio %5.2f (>= %.1f) %s\n",
                coop::bench::evaluationName(c.evaluation), c.num_arms,
                c.anisotropic ? "anisotropic" : "isotropic", r.fast_ns, r.textbook_ns, r.ratio,
                kMinimumRatio, pass ? "ok" : "FAILED");
  }
  return ok ? 0 : 1;
#endif
}
