// Speed ratios measured in one process: the fast reduced model against its textbook
// transcription (coop/model/textbook.hpp), timed interleaved so that both see the same machine
// state. Each round times a batch of fast evaluations, then a batch of textbook evaluations, on
// the same cycle of random states; the ratio of a round is textbook time / fast time, and the
// reported ratio is the median over the rounds (a round that another process disturbed moves
// the median little). Used by the benchmark binary (BM_SpeedRatio) and by the CTest guard
// (ratio_guard.cpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "coop/model/cooperative.hpp"
#include "coop/model/textbook.hpp"
#include "random_system.hpp"

namespace coop::bench {

/// Keeps the compiler from discarding a result (like benchmark::DoNotOptimize).
template <class T>
inline void keep(const T& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

/// Which fast evaluation is compared, and with which textbook one.
enum class Evaluation { kForwardAcceleration, kMatrixFree, kForwardDynamics };

inline const char* evaluationName(Evaluation e) {
  switch (e) {
    case Evaluation::kForwardAcceleration:
      return "forwardAcceleration";
    case Evaluation::kMatrixFree:
      return "forwardAccelerationMatrixFree";
    case Evaluation::kForwardDynamics:
      return "forwardDynamics";
  }
  return "?";
}

/// Evaluations cycle through this many random states (a power of two).
constexpr int kStates = 16;

/// A random model with N arms (parameters of the kind given) and kStates random states and
/// inputs, seeded by N: what the benchmarks and the speed ratios evaluate.
struct EvaluationCases {
  CooperativeModel model;
  std::vector<ObjectState> states;
  std::vector<CooperativeInput> inputs;
};
inline EvaluationCases makeEvaluationCases(int num_arms, bool anisotropic) {
  verification::Rng rng(1000 + num_arms);
  EvaluationCases cases{verification::randomModel(rng, num_arms, anisotropic), {}, {}};
  for (int k = 0; k < kStates; ++k) {
    cases.states.push_back(verification::randomState(rng));
    cases.inputs.push_back(verification::randomInput(rng, cases.states.back(), num_arms));
  }
  return cases;
}

struct SpeedRatio {
  double fast_ns = 0.0;      ///< median time of one fast evaluation over the rounds
  double textbook_ns = 0.0;  ///< median time of one textbook evaluation over the rounds
  double ratio = 0.0;        ///< median over the rounds of textbook time / fast time
};

/// Times `evaluation` against its textbook counterpart at N arms (random parameters of the
/// kind given, seeded by N) for `rounds` rounds of `batch` evaluations each.
inline SpeedRatio measureSpeedRatio(Evaluation evaluation, int num_arms, bool anisotropic,
                                    int rounds, int batch) {
  using Clock = std::chrono::steady_clock;
  const EvaluationCases cases = makeEvaluationCases(num_arms, anisotropic);
  const CooperativeModel& model = cases.model;
  const std::vector<ObjectState>& states = cases.states;
  const std::vector<CooperativeInput>& inputs = cases.inputs;
  CooperativeData data(model);
  const auto fast = [&](int k) {
    switch (evaluation) {
      case Evaluation::kForwardAcceleration:
        keep(forwardAcceleration(model, data, states[k], inputs[k]));
        break;
      case Evaluation::kMatrixFree:
        keep(forwardAccelerationMatrixFree(model, data, states[k], inputs[k]));
        break;
      case Evaluation::kForwardDynamics:
        keep(forwardDynamics(model, data, states[k], inputs[k]));
        keep(data.arms);
        break;
    }
  };
  const auto textbook = [&](int k) {
    if (evaluation == Evaluation::kForwardDynamics) {
      keep(textbook::forwardDynamics(model, states[k], inputs[k]));
    } else {
      keep(textbook::forwardAcceleration(model, states[k], inputs[k]));
    }
  };
  const auto time = [&](const auto& evaluate) {
    const auto start = Clock::now();
    for (int j = 0; j < batch; ++j) evaluate(j & (kStates - 1));
    return std::chrono::duration<double, std::nano>(Clock::now() - start).count() / batch;
  };
  std::vector<double> fast_ns, textbook_ns, ratios;
  for (int r = 0; r < rounds; ++r) {
    fast_ns.push_back(time(fast));
    textbook_ns.push_back(time(textbook));
    ratios.push_back(textbook_ns.back() / fast_ns.back());
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return {median(fast_ns), median(textbook_ns), median(ratios)};
}

}  // namespace coop::bench
