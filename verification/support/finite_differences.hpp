// Finite-difference truths for the verification suite and `coop verify` (one implementation for
// both): motions along a constant twist and the time derivative of H along them.
#pragma once

#include "coop/model/cooperative.hpp"

namespace coop::verification {

/// Object state moved along its own twist for time t: p + v t, exp(w t) q (exact rotation).
ObjectState movedAlongTwist(const ObjectState& s0, double t);

/// Hdot (Eq. 14) along the motion of `state`'s twist by a fourth-order central difference with
/// step h [s].
Mat6 inertiaRate(const CooperativeModel& model, const ObjectState& state,
                 const CooperativeInput& input, double h);

}  // namespace coop::verification
