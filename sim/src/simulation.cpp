#include "coop/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "coop/control/noise.hpp"
#include "coop/io/interrupt.hpp"
#include "coop/model/grasp.hpp"

namespace coop::sim {

using control::RasterPhase;

void validate(const ClosedLoopScenario& s) {
  control::validate(s.controller, s.model.numArms());
  control::validate(s.environment);
  control::validate(s.task);
  const SimulationParameters& p = s.simulation;
  if (!std::isfinite(p.duration) || p.duration <= 0.0)
    throw std::invalid_argument("simulation.duration: must be positive");
  if (!std::isfinite(p.output_rate) || p.output_rate <= 0.0)
    throw std::invalid_argument("simulation.output_rate: must be positive");
  if (p.output_rate > s.controller.rate)
    throw std::invalid_argument("simulation.output_rate: must not exceed controller.rate");
  if (!(p.constraint_tolerance > 0.0))
    throw std::invalid_argument("simulation.constraint_tolerance: must be positive");
  if (!(s.noise.sample_time > 0.0))
    throw std::invalid_argument("noise.sample_time: must be positive");
}

namespace {

/// Tool motion (world) from the object state: Eq. 45 and 50 with the tool frame.
Motion toolMotion(const CooperativeModel& model, const ObjectState& s) {
  Motion object;
  object.pose = s.pose;
  object.twist = s.twist;
  return rigidGraspMotion(object, model.object.tool);
}

/// The tool point's position and velocity (world) from the object state: Eq. 8-9 with the
/// tool's position, what the environment (Eq. 36) needs at every derivative evaluation.
struct ToolPoint {
  Vec3 p_Wt, v_Wt;
};
ToolPoint toolPoint(const CooperativeModel& model, const ObjectState& s) {
  const Vec3 p_ot = s.pose.q * model.object.tool.p;
  return {s.pose.p + p_ot, s.twist.head<3>() + s.twist.tail<3>().cross(p_ot)};
}

double internalWrenchNorm(const std::vector<Vec3>& p_oi, const VecX& h_stacked, VecX& scratch) {
  applyInternalWrenchProjector(p_oi, h_stacked, scratch);
  return scratch.norm();
}

class MetricsAccumulator {
 public:
  MetricsAccumulator(const ClosedLoopScenario& s, double y0_C, double dt)
      : s_(s), dt_(dt), depth_(s.task.depth) {
    m_.depth_step = std::abs(depth_ - y0_C);
    direction_ = depth_ >= y0_C ? 1.0 : -1.0;
    band_ = s.acceptance.settling_band * m_.depth_step;
  }

  void startLeg(const TrajectorySample& row, const Vec6& ref_C, RasterPhase phase) {
    finishLeg();
    LegMetrics leg;
    leg.index = row.leg;
    leg.phase = control::phaseName(phase);
    leg.start = row.t;
    leg.reference_x = ref_C[0];
    leg.reference_z = ref_C[2];
    m_.legs.push_back(leg);
    sum_ex2_ = sum_ez2_ = 0.0;
    z_sum_ = 0.0;
    z_count_ = 0;
  }

  void add(const TrajectorySample& row, const Vec3& p_C, const Vec6& h_e_C, const Vec6& ref_C,
           RasterPhase phase) {
    ++m_.control_steps;
    const double t_rel = row.t - s_.simulation.start_time;
    const double ey = p_C.y() - depth_;
    if (phase == RasterPhase::Plunge) {
      if (std::abs(ey) > band_) last_outside_ = t_rel;
      m_.y_overshoot = std::max(m_.y_overshoot, direction_ * ey / std::max(m_.depth_step, 1e-300));
    } else {
      if (!plunge_done_) {
        plunge_done_ = true;
        m_.y_settling_time = last_outside_ < 0.0 ? 0.0 : last_outside_ + dt_;
        if (last_outside_ >= t_rel - 1.5 * dt_) m_.y_settling_time = -1.0;  // never settled
        m_.x_min = m_.x_max = p_C.x();
        m_.z_min = m_.z_max = p_C.z();
      }
      sum_y2_ += ey * ey;
      ++count_y_;
      m_.x_min = std::min(m_.x_min, p_C.x());
      m_.x_max = std::max(m_.x_max, p_C.x());
      m_.z_min = std::min(m_.z_min, p_C.z());
      m_.z_max = std::max(m_.z_max, p_C.z());
    }
    if (m_.y_settling_time >= 0.0 && t_rel >= m_.y_settling_time)
      m_.y_max_error_after_settling = std::max(m_.y_max_error_after_settling, std::abs(ey));
    sum_e2_ += row.tool_orientation_error_C.squaredNorm();
    ++count_e_;
    m_.max_constraint_error = std::max(m_.max_constraint_error, row.constraint_error);

    LegMetrics& leg = m_.legs.back();
    leg.end = row.t + dt_;
    z_sum_ += p_C.z();
    ++z_count_;
    leg.z_mean = z_sum_ / z_count_;
    if (row.t >= leg.start + s_.acceptance.force_window - 1e-9) {
      const double ex = h_e_C[0] - ref_C[0];
      const double ez = h_e_C[2] - ref_C[2];
      ++leg.samples;
      leg.max_error_x = std::max(leg.max_error_x, std::abs(ex));
      leg.max_error_z = std::max(leg.max_error_z, std::abs(ez));
      sum_ex2_ += ex * ex;
      sum_ez2_ += ez * ez;
      total_ex2_ += ex * ex;
      total_ez2_ += ez * ez;
      ++total_force_samples_;
    }
  }

  /// The RMS force errors of the current leg (its window's sums).
  void finishLeg() {
    if (m_.legs.empty() || m_.legs.back().samples == 0) return;
    LegMetrics& leg = m_.legs.back();
    leg.rms_error_x = std::sqrt(sum_ex2_ / leg.samples);
    leg.rms_error_z = std::sqrt(sum_ez2_ / leg.samples);
  }

  void addInternal(double commanded, double measured) {
    m_.max_internal_commanded = std::max(m_.max_internal_commanded, commanded);
    m_.max_internal_measured = std::max(m_.max_internal_measured, measured);
  }

  RunMetrics finish() {
    finishLeg();
    if (!plunge_done_) m_.y_settling_time = -1.0;
    m_.rms_y_error = count_y_ ? std::sqrt(sum_y2_ / count_y_) : 0.0;
    m_.rms_orientation_error = count_e_ ? std::sqrt(sum_e2_ / count_e_) : 0.0;
    if (total_force_samples_) {
      m_.rms_force_error_x = std::sqrt(total_ex2_ / total_force_samples_);
      m_.rms_force_error_z = std::sqrt(total_ez2_ / total_force_samples_);
    }
    return m_;
  }

 private:
  const ClosedLoopScenario& s_;
  double dt_;
  double depth_;
  double direction_ = 1.0;
  double band_ = 0.0;
  double last_outside_ = -1.0;
  bool plunge_done_ = false;
  double sum_y2_ = 0.0, sum_e2_ = 0.0, sum_ex2_ = 0.0, sum_ez2_ = 0.0;
  double total_ex2_ = 0.0, total_ez2_ = 0.0;
  long count_y_ = 0, count_e_ = 0, total_force_samples_ = 0;
  double z_sum_ = 0.0;
  long z_count_ = 0;
  RunMetrics m_;
};

}  // namespace

RunResult runClosedLoop(const ClosedLoopScenario& s, Plant& plant, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  validate(s);
  RunResult result;
  result.plant = plant.kind();
  result.seed = options.seed;
  result.noise = options.noise && s.noise.enabled;
  result.duration = options.duration > 0.0 ? options.duration : s.simulation.duration;

  const CooperativeModel& model = s.model;
  const int n = model.numArms();
  control::CentralizedController controller(model, s.controller);
  const double dt = controller.period();
  const double t0 = s.simulation.start_time;
  const long steps = std::lround(result.duration / dt);
  const long decimation = std::max(1L, std::lround(s.controller.rate / s.simulation.output_rate));
  const Pose& x_WC = s.controller.constraint_frame;
  const Mat3 R_WC = x_WC.q.toRotationMatrix();

  control::BandLimitedWhiteNoise sensor_noise(s.noise.sensor_power, s.noise.sample_time,
                                              options.seed, 1);
  control::BandLimitedWhiteNoise object_noise(s.noise.disturbance_power, s.noise.sample_time,
                                              options.seed, 2);

  // The held disturbance and the continuous environment, fed with the held controller output
  // to the plant through one input function (the same for both plants).
  Vec6 held_disturbance = Vec6::Zero();
  const control::PeelingEnvironment environment(s.environment);
  plant.setInputFunction([&controller, &held_disturbance, &model, environment](
                             double t, const ObjectState& state, CooperativeInput& input) {
    controller.fillInput(t, input);
    input.object_disturbance = held_disturbance;
    for (Vec6& h : input.arm_disturbances) h.setZero();
    const ToolPoint tool = toolPoint(model, state);
    environment.toolWrench(tool.p_Wt, tool.v_Wt, input.tool_wrench);
  });

  ObjectState state = s.simulation.initial_state;
  const Motion tool0_C = control::motionInFrame(x_WC, toolMotion(model, state));
  control::RasterTaskSupervisor supervisor(s.task, tool0_C.pose);
  MetricsAccumulator metrics(s, tool0_C.pose.p.y(), dt);

  std::vector<Vec6> grasp_wrenches(n, Vec6::Zero());
  VecX stacked = VecX::Zero(6 * n), scratch = VecX::Zero(6 * n);
  std::vector<Vec3> p_oi(n, Vec3::Zero());
  result.samples.reserve(static_cast<std::size_t>(steps / decimation + 2));
  auto last_progress = wall_start;

  double constraint_error = 0.0;  // of `state` (0 at the start)
  for (long k = 0; k <= steps; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    const ToolPoint tool_W = toolPoint(model, state);
    const Vec3 p_C = control::pointInFrame(x_WC, R_WC, tool_W.p_Wt);  // the tool's ^C position
    Vec6 h_e;
    environment.toolWrench(tool_W.p_Wt, tool_W.v_Wt, h_e);
    Vec6 h_e_measured = h_e;
    if (result.noise) h_e_measured += sensor_noise.at(t - t0);
    const bool switched = supervisor.update(t, p_C);
    const control::ToolReference& reference = supervisor.reference();
    const control::ControllerOutput& out = controller.step(t, state, h_e_measured, reference);
    held_disturbance = result.noise ? object_noise.at(t - t0) : Vec6::Zero();
    if (k == 0) {
      try {
        plant.initialize(t, state);
      } catch (const std::exception& e) {
        result.failure = std::string("the plant could not start: ") + e.what();
        break;
      }
    }

    TrajectorySample row;
    row.t = t;
    row.tool_position = tool_W.p_Wt;
    row.tool_orientation_error_C = out.tool_error_C.tail<3>();
    row.tool_wrench = h_e;
    row.measured_wrench = h_e_measured;
    row.object = state.pose;
    row.constraint_error = constraint_error;
    row.phase = static_cast<int>(supervisor.phase());
    row.leg = supervisor.legIndex();
    const Vec6 h_e_C = unrotateSpatial(R_WC, h_e);
    if (k == 0 || switched) metrics.startLeg(row, reference.wrench, supervisor.phase());
    metrics.add(row, p_C, h_e_C, reference.wrench, supervisor.phase());
    const bool output_row = k % decimation == 0;
    if (output_row || options.on_step) {  // the reference in {W}: only rows that are kept
      row.reference_wrench = rotateSpatial(R_WC, reference.wrench);
      row.reference_position = x_WC.p + R_WC * reference.pose.p;
    }
    if (output_row) {
      row.internal_commanded =
          internalWrenchNorm(controller.graspPoints(), out.arm_wrenches_stacked, scratch);
      plant.graspWrenches(grasp_wrenches);
      for (int i = 0; i < n; ++i) {
        stacked.segment<6>(6 * i) = grasp_wrenches[i];
        p_oi[i] = state.pose.q * model.arms[i].grasp.p;
      }
      row.internal_measured = internalWrenchNorm(p_oi, stacked, scratch);
      metrics.addInternal(row.internal_commanded, row.internal_measured);
      result.samples.push_back(row);
    }
    if (options.on_step) options.on_step(row);
    result.end_time = t;
    if (k == steps) {
      result.complete = true;
      break;
    }

    try {
      plant.advanceTo(t0 + static_cast<double>(k + 1) * dt);
    } catch (const std::exception& e) {
      result.failure = std::string("the plant diverged: ") + e.what();
      break;
    }
    state = plant.objectState();
    if (!state.pose.p.allFinite() || !state.twist.allFinite() ||
        !state.pose.q.coeffs().allFinite()) {
      result.failure =
          "the plant diverged: non-finite state at t = " + std::to_string(t0 + (k + 1) * dt) + " s";
      break;
    }
    if (const int signal = io::interruptSignal(); signal != 0) {
      result.failure = "interrupted by " + io::signalName(signal) +
                       " at t = " + std::to_string(t0 + (k + 1) * dt) + " s";
      break;
    }
    constraint_error = plant.constraintError();
    if (!(constraint_error <= s.simulation.constraint_tolerance)) {
      result.failure = "the plant diverged: weld constraint error " +
                       std::to_string(constraint_error) + " above the tolerance " +
                       std::to_string(s.simulation.constraint_tolerance) +
                       " at t = " + std::to_string(t0 + (k + 1) * dt) + " s";
      break;
    }
    if (options.progress && (k & 255) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(100)) {
        last_progress = now;
        options.progress(t - t0, result.duration);
      }
    }
  }
  result.metrics = metrics.finish();
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

std::vector<AcceptanceCheck> acceptanceChecks(const ClosedLoopScenario& s, const RunResult& r) {
  const AcceptanceParameters& a = s.acceptance;
  const RunMetrics& m = r.metrics;
  std::vector<AcceptanceCheck> checks;
  auto add = [&](std::string name, double value, double limit, bool pass, std::string what) {
    checks.push_back({std::move(name), value, limit, pass, std::move(what)});
  };
  add("y_settling_time", m.y_settling_time, a.settling_time,
      m.y_settling_time >= 0.0 && m.y_settling_time <= a.settling_time,
      "time for the tool's Y to enter and stay in the band around the depth target [s]");
  add("y_overshoot", m.y_overshoot, a.overshoot, m.y_overshoot <= a.overshoot,
      "overshoot of Y past the depth target, fraction of the depth step");
  double worst_force = 0.0;
  for (const LegMetrics& leg : m.legs)
    if (leg.samples > 0) worst_force = std::max({worst_force, leg.max_error_x, leg.max_error_z});
  const double force_limit = a.force_tolerance * s.task.force;
  add("force_error_after_switch", worst_force, force_limit, worst_force < force_limit,
      "max |h_e - h_t^d| on X and Z from the window after each switch to the next [N]");
  const double tol = a.path_tolerance;
  const bool raster_started = m.legs.size() > 1;
  add("path_x_min", m.x_min, s.task.x_min,
      raster_started && std::abs(m.x_min - s.task.x_min) <= tol,
      "smallest ^C x of the tool after the plunge [m] (within the path tolerance)");
  // x_max is judged only once a +X leg has ended (the first leg starts at x_max itself).
  add("path_x_max", m.x_max, s.task.x_max,
      raster_started && std::abs(m.x_max - s.task.x_max) <= tol,
      "largest ^C x of the tool after the plunge [m] (within the path tolerance)");
  double worst_step = 0.0;
  int passes = 0;
  double previous_z = 0.0;
  for (const LegMetrics& leg : m.legs) {
    if (leg.phase != "-x" && leg.phase != "+x") continue;
    // Only X passes that ended (the run's last leg may be cut short).
    if (passes > 0)
      worst_step = std::max(worst_step, std::abs((previous_z - leg.z_mean) - s.task.z_step));
    previous_z = leg.z_mean;
    ++passes;
  }
  add("path_z_step", worst_step, tol, passes >= 2 && worst_step <= tol,
      "largest deviation of the Z step between consecutive X passes from task.z_step [m]");
  return checks;
}

}  // namespace coop::sim
