// Task supervisor for the paper's peeling raster (design §7, Fig. 6), in the constraint frame
// {C}: for 0 <= t < plunge_duration the tool plunges to the depth with zero tangential force
// references; then force legs -X until ^C x_t <= x_min, -Z until z_step lower, +X until
// ^C x_t >= x_max, -Z z_step, repeated. The inactive tangential axis has reference 0.
// Beside it the waypoint supervisor (segments with a quintic time law and optional end
// conditions on the tool position) and the interface the closed loop drives every task through
// (TaskSupervisor); the trajectory task (time-stamped rows) is in trajectory_task.hpp.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "coop/control/hybrid_impedance.hpp"

namespace coop::control {

/// Force-axis selection S of Eq. 4 over the axes [x, y, z, rx, ry, rz] of {C}.
using AxisSelection = std::array<bool, 6>;

/// How a leg of a task ended (TaskSupervisor::legEnd).
enum class LegEnd {
  Running,   ///< the current leg, still running
  Duration,  ///< its time ran out (a waypoint segment's duration, the raster's plunge, a
             ///< trajectory's rows)
  Condition  ///< its end condition held (a waypoint segment's `until`, a raster leg's limit)
};

/// "running" / "duration" / "condition" (summary.json's `ended_by`).
const char* legEndName(LegEnd end);

/// A task supervisor: the per-axis references of the tool in {C} (pose, velocity and
/// acceleration feed-forward, wrench) and the force-axis selection, advanced once per control
/// period with the tool's motion in {C}. A switch event (a new leg or segment: the force
/// references or the selection may change) is what update() returns true for.
class TaskSupervisor {
 public:
  virtual ~TaskSupervisor() = default;
  /// Advance to time t with the tool's pose and twist in {C}. True at a switch event.
  virtual bool update(double t, const Motion& tool_C) = 0;
  /// The tool's current reference in {C} (pose, twist and acceleration feed-forward for the
  /// position axes, ^C h_t^d for the force axes), as of the last update().
  virtual const ToolReference& reference() const = 0;
  /// The current force-axis selection S of Eq. 4, as of the last update().
  virtual const AxisSelection& forceAxes() const = 0;
  /// 0 for the first leg / segment, then 1, 2, ... at each event.
  virtual int legIndex() const = 0;
  /// The current leg's name (raster phase name, or "segment k").
  virtual std::string legName() const = 0;
  /// An integer for the trajectory's phase column (raster phase, or segment index).
  virtual int phaseCode() const = 0;
  /// How leg k (0 <= k <= legIndex()) ended, as of the last update(). This default: the legs
  /// before the current one by their duration, the current one running.
  virtual LegEnd legEnd(int k) const { return k < legIndex() ? LegEnd::Duration : LegEnd::Running; }
};

/// The peeling raster's parameters (the scenario's `task` section, type raster), in {C}.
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

/// The raster's phases; the values are the trajectory's phase column.
enum class RasterPhase {
  Plunge = 0,             ///< to the depth, zero tangential force references
  MinusX = 1,             ///< force leg -X until ^C x_t <= x_min
  MinusZAfterMinusX = 2,  ///< force leg -Z by z_step, then +X
  PlusX = 3,              ///< force leg +X until ^C x_t >= x_max
  MinusZAfterPlusX = 4    ///< force leg -Z by z_step, then -X
};

/// Short name of a phase: plunge, -x, -z, +x, -z.
const char* phaseName(RasterPhase phase);

/// The peeling raster of this header's comment: the phase advances on time (the plunge) and on
/// the measured tool position in {C} (the legs); the position references are ^C y_t^d = depth,
/// ^C q_t^d = orientation and the initial tool x and z.
class RasterTaskSupervisor final : public TaskSupervisor {
 public:
  /// `initial_tool_C`: tool pose in {C} at the start; its x and z are the position references
  /// of the (force-controlled) tangential axes. `force_axes`: the controller's selection (the
  /// raster keeps it).
  RasterTaskSupervisor(const RasterTaskParameters& parameters, const Pose& initial_tool_C,
                       const AxisSelection& force_axes = AxisSelection{});

  /// Advance the phase for the measured tool position in {C} at time t. Returns true when the
  /// phase changed (a force-reference switch).
  bool update(double t, const Vec3& p_Ct);
  bool update(double t, const Motion& tool_C) override { return update(t, tool_C.pose.p); }

  const ToolReference& reference() const override { return reference_; }
  const AxisSelection& forceAxes() const override { return force_axes_; }
  /// The current phase.
  RasterPhase phase() const { return phase_; }
  /// 0 for the plunge, then 1, 2, ... for each leg.
  int legIndex() const override { return leg_index_; }
  std::string legName() const override { return phaseName(phase_); }
  int phaseCode() const override { return static_cast<int>(phase_); }
  /// The plunge ends by its duration, every leg after it at its position limit.
  LegEnd legEnd(int k) const override {
    return k >= leg_index_ ? LegEnd::Running : k == 0 ? LegEnd::Duration : LegEnd::Condition;
  }

 private:
  void enter(RasterPhase phase, const Vec3& p_Ct);

  RasterTaskParameters parameters_;
  ToolReference reference_;
  AxisSelection force_axes_;
  RasterPhase phase_ = RasterPhase::Plunge;
  int leg_index_ = 0;
  double z_leg_start_ = 0.0;
};

/// An end condition of a waypoint segment on the tool position ^C p_t, checked once per control
/// period (the segment's duration is then a timeout):
///  - Above / Below: ^C p_t[axis] > value / < value (axis 0, 1, 2 = x, y, z of {C}; e.g. y
///    above 0 on a floor: in contact);
///  - Within: |^C p_t - the segment's position target| <= value.
struct SegmentEndCondition {
  /// None: no condition; Above, Below: on one coordinate; Within: a distance to the target.
  enum class Kind { None, Above, Below, Within };
  Kind kind = Kind::None;  ///< which condition
  int axis = 1;            ///< 0, 1, 2: x, y, z of {C} (Above, Below)
  double value = 0.0;      ///< [m]: the threshold (Above, Below) or the distance (Within, > 0)
};

/// Whether `condition` holds for the tool at ^C p_t with the segment's target ^C p_t^d.
bool holds(const SegmentEndCondition& condition, const Vec3& p_Ct, const Vec3& target_C);

/// One segment of a waypoint task, in {C}: over `duration` the position axes move from the
/// previous segment's end pose (the tool's initial pose for the first) to `position` and
/// `orientation` (each kept from the previous end when not set) with the quintic time law of
/// quinticTimeLaw; `wrench` is ^C h_t^d on the force axes over the whole segment;
/// `force_axes` (when set) replaces the selection from the segment's start on (it stays for
/// later segments that set none). With an end condition `until`, the segment ends at the first
/// control period at which it holds, or after `duration` (a timeout), whichever comes first;
/// ended by its condition, the next segment starts from the reference pose of that moment.
struct WaypointSegment {
  double duration = 1.0;         ///< [s] > 0
  bool sets_position = true;     ///< false: `position` is the previous segment's end position
  bool sets_orientation = true;  ///< false: `orientation` is the previous segment's end one
  Vec3 position = Vec3::Zero();  ///< ^C p_t^d at the segment's end [m]
  Quat orientation = Quat::Identity();  ///< ^C q_t^d at the segment's end
  Vec6 wrench = Vec6::Zero();           ///< ^C h_t^d [N, N m]
  bool sets_force_axes = false;         ///< true: `force_axes` replaces the selection at the start
  AxisSelection force_axes{};           ///< S of Eq. 4 from this segment on (when sets_force_axes)
  SegmentEndCondition until;            ///< Kind::None: the segment lasts `duration`
};

/// The waypoint task's parameters (the scenario's `task` section, type waypoints).
struct WaypointTaskParameters {
  std::vector<WaypointSegment> segments;  ///< run in order; at least one
};

/// Throws std::invalid_argument naming the key (task.segments[k].duration ...).
void validate(const WaypointTaskParameters& parameters);

/// The quintic (minimum-jerk) time law s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on tau in
/// [0, 1] (clamped outside) and its first two derivatives with respect to tau: zero velocity
/// and acceleration at both ends. Returns {s, ds/dtau, d2s/dtau2}.
std::array<double, 3> quinticTimeLaw(double tau);

/// The waypoint task: segment k starts when segment k-1 ends (the first at t0) and ends after
/// its duration, or earlier when its end condition holds (checked once per control period, in
/// update); after the last it holds the last reference pose and wrench. Position:
/// p0 + s (p1 - p0); orientation: exp(s theta u) q0 with theta u the rotation vector of
/// q1 q0^-1 ({C} components); velocity and acceleration feed-forward the exact derivatives of
/// both. Every segment start after the first is an event.
class WaypointTaskSupervisor final : public TaskSupervisor {
 public:
  /// Starts segment 0 at time t0 [s] from the tool pose `initial_tool_C` in {C}, with the
  /// selection `initial_force_axes` until a segment sets one. Copies the parameters.
  /// @throws std::invalid_argument as validate(parameters).
  WaypointTaskSupervisor(const WaypointTaskParameters& parameters, double t0,
                         const Pose& initial_tool_C, const AxisSelection& initial_force_axes);

  bool update(double t, const Motion& tool_C) override;
  const ToolReference& reference() const override { return reference_; }
  const AxisSelection& forceAxes() const override { return force_axes_; }
  int legIndex() const override { return segment_; }
  std::string legName() const override { return "segment " + std::to_string(segment_); }
  int phaseCode() const override { return segment_; }
  /// When the current segment started [s].
  double segmentStart() const { return start_time_; }
  /// Whether segment k ended by its end condition (false: by its duration, or not yet ended).
  bool endedByCondition(int k) const {
    return ended_by_condition_[static_cast<std::size_t>(k)] != 0;
  }
  /// By its condition, by its duration (the last segment too, once its time is over, while
  /// its end is held), or running.
  LegEnd legEnd(int k) const override;

 private:
  /// Starts `segment` at t from `start` (unset targets resolved from it).
  void enter(int segment, double t, const Pose& start);
  void interpolate(double t);

  WaypointTaskParameters parameters_;
  double start_time_ = 0.0;   ///< of the current segment
  Pose start_pose_, target_;  ///< of the current segment (targets resolved)
  ToolReference reference_;
  AxisSelection force_axes_;
  int segment_ = 0;
  bool held_ = false;  ///< the last segment ended by its condition: its pose is held
  double time_ = 0.0;  ///< of the last update
  std::vector<char> ended_by_condition_;
};

}  // namespace coop::control
