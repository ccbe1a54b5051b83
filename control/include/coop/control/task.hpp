// Task supervisor for the paper's peeling raster (DESIGN §7, Fig. 6), in the constraint frame
// {C}: for 0 <= t < plunge_duration the tool plunges to the depth with zero tangential force
// references; then force legs -X until ^C x_t <= x_min, -Z until z_step lower, +X until
// ^C x_t >= x_max, -Z z_step, repeated. The inactive tangential axis has reference 0.
#pragma once

#include <string>

#include "coop/control/hybrid_impedance.hpp"

namespace coop::control {

struct RasterTaskParameters {
  double plunge_duration = 2.0;         ///< [s]
  double depth = 0.01;                  ///< ^C y_t^d [m] (1 cm into the material)
  Quat orientation = Quat::Identity();  ///< ^C q_t^d
  double force = 20.0;                  ///< |F| [N], the tangential force reference of a leg
  double x_min = -2.0;                  ///< ^C x where a -X leg ends [m]
  double x_max = 0.0;                   ///< ^C x where a +X leg ends [m]
  double z_step = 0.2;                  ///< how far a -Z leg goes [m]
};

/// Throws std::invalid_argument naming the key for bad parameters.
void validate(const RasterTaskParameters& parameters);

enum class RasterPhase {
  Plunge = 0,
  MinusX = 1,
  MinusZAfterMinusX = 2,
  PlusX = 3,
  MinusZAfterPlusX = 4
};

/// Short name of a phase: plunge, -x, -z, +x, -z.
const char* phaseName(RasterPhase phase);

class RasterTaskSupervisor {
 public:
  /// `initial_tool_C`: tool pose in {C} at the start; its x and z are the position references
  /// of the (force-controlled) tangential axes.
  RasterTaskSupervisor(const RasterTaskParameters& parameters, const Pose& initial_tool_C);

  /// Advance the phase for the measured tool position in {C} at time t. Returns true when the
  /// phase changed (a force-reference switch).
  bool update(double t, const Vec3& p_Ct);

  const ToolReference& reference() const { return reference_; }
  RasterPhase phase() const { return phase_; }
  /// 0 for the plunge, then 1, 2, ... for each leg.
  int legIndex() const { return leg_index_; }

 private:
  void enter(RasterPhase phase, const Vec3& p_Ct);

  RasterTaskParameters parameters_;
  ToolReference reference_;
  RasterPhase phase_ = RasterPhase::Plunge;
  int leg_index_ = 0;
  double z_leg_start_ = 0.0;
};

}  // namespace coop::control
