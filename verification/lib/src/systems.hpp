// The systems the model checks draw their samples from (not installed): the built-in random
// families (N = 1..8, isotropic and anisotropic) or the user's system of the CheckContext.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "coop/verification/check.hpp"
#include "coop/verification/user_system.hpp"
#include "random_system.hpp"

namespace coop::verification::detail {

/// A pair of models: `truth` for the independent solvers, `tested` for the reduced-model code.
struct ModelPair {
  CooperativeModel truth;
  CooperativeModel tested;
};

struct SystemFamily {
  std::string label;  ///< "N=3 anisotropic", or the scenario's file name
  /// How many of the random families it stands for (its samples are multiplied by it).
  int weight = 1;
  bool anisotropic = true;  ///< the user's system counts as anisotropic
  std::function<ModelPair(Rng&)> models;
  std::function<ObjectState(Rng&)> state;
  std::function<CooperativeInput(Rng&, const ObjectState&)> input;
};

/// With context.system: that system alone (weight 16: as many samples as the 16 random
/// families), states spread over its workspace around its start (UserSystem). Without: N =
/// 1..8, isotropic and anisotropic, randomModel (physical: randomPhysicalModel), randomState,
/// randomInput, in that order of draws.
std::vector<SystemFamily> systemFamilies(const CheckContext& context, bool physical);

/// A check that does not apply to the context's system: passed, marked not applicable, the
/// reason as its first note.
CheckResult notApplicable(const std::string& name, const std::string& title,
                          const std::string& reason);

}  // namespace coop::verification::detail
