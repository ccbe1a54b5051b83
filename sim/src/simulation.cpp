#include "coop/sim/simulation.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "coop/control/noise.hpp"
#include "coop/io/interrupt.hpp"
#include "coop/model/grasp.hpp"

namespace coop::sim {

using control::AxisSelection;
using control::RasterPhase;

void validate(const ClosedLoopScenario& s) {
  control::validate(s.controller, s.model.numArms());
  control::validate(s.environment);
  if (s.environment_type == ContactType::SpringDamper) control::validate(s.spring_damper);
  if (s.task_type == TaskType::Raster)
    control::validate(s.task);
  else if (s.task_type == TaskType::Waypoints)
    control::validate(s.waypoints);
  else
    control::validate(s.trajectory);
  if (s.controller_model && s.controller_model->numArms() != s.model.numArms())
    throw std::invalid_argument("controller_model.arms: not one entry per arm");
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

const char* taskTypeName(TaskType type) {
  switch (type) {
    case TaskType::Raster:
      return "raster";
    case TaskType::Waypoints:
      return "waypoints";
    case TaskType::Trajectory:
      return "trajectory";
  }
  return "?";
}

const char* contactTypeName(ContactType type) {
  switch (type) {
    case ContactType::Peeling:
      return "peeling";
    case ContactType::SpringDamper:
      return "spring_damper";
    case ContactType::None:
      return "none";
  }
  return "?";
}

std::unique_ptr<control::ContactModel> makeContactModel(const ClosedLoopScenario& s) {
  if (s.environment_type == ContactType::SpringDamper)
    return std::make_unique<control::SpringDamperContact>(s.environment.surface, s.spring_damper);
  if (s.environment_type == ContactType::None) return std::make_unique<control::NoContact>();
  return std::make_unique<control::PeelingEnvironment>(s.environment);
}

std::unique_ptr<control::TaskSupervisor> makeTaskSupervisor(const ClosedLoopScenario& s, double t0,
                                                            const Pose& tool0_C) {
  if (s.task_type == TaskType::Waypoints)
    return std::make_unique<control::WaypointTaskSupervisor>(s.waypoints, t0, tool0_C,
                                                             s.controller.hic.force_axis);
  if (s.task_type == TaskType::Trajectory)
    return std::make_unique<control::TrajectoryTaskSupervisor>(s.trajectory, t0);
  return std::make_unique<control::RasterTaskSupervisor>(s.task, tool0_C,
                                                         s.controller.hic.force_axis);
}

namespace {

/// Asks the kernel to back the 2 MiB-aligned part of the not yet touched buffer
/// [data, data + bytes) with transparent huge pages, so that recording a run first-touches it
/// in a few faults rather than one per 4 KiB page (docs/performance.md, "The recording").
/// Ignored where unsupported.
void adviseHugePages(const void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto first = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (first + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (first + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

/// The tool point's position and velocity (world) from the object state: Eq. 8-9 with the
/// tool's position, what a contact model needs at every derivative evaluation.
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

/// The plants' input function: the held controller output and disturbance, and `contact`
/// (a concrete ContactModel, captured by value so that its call inlines) at the tool point.
template <class Contact>
InputFunction bindInputs(const control::CentralizedController& controller,
                         const Vec6& held_disturbance, const CooperativeModel& model,
                         const Contact& contact) {
  return [&controller, &held_disturbance, &model, contact](double t, const ObjectState& state,
                                                           CooperativeInput& input) {
    controller.fillInput(t, input);
    input.object_disturbance = held_disturbance;
    for (Vec6& h : input.arm_disturbances) h.setZero();
    const ToolPoint tool = toolPoint(model, state);
    input.tool_wrench = contact.toolWrench(tool.p_Wt, tool.v_Wt);
  };
}

int axisBits(const control::AxisSelection& s) {
  int bits = 0;
  for (int j = 0; j < 6; ++j)
    if (s[static_cast<std::size_t>(j)]) bits |= 1 << j;
  return bits;
}

/// The metrics of RunMetrics as an observer: per leg (between two switch events) the force
/// error on the force axes and the position error on the translational position axes (in
/// {C}, judged from acceptance.force_window after the switch); for the raster also the depth
/// regulation of the plunge and the path's extents.
class MetricsObserver final : public ClosedLoopObserver {
 public:
  MetricsObserver(const ClosedLoopScenario& s, double y0_C, double dt)
      : s_(s), dt_(dt), depth_(s.task.depth), raster_(s.task_type == TaskType::Raster) {
    m_.depth_step = raster_ ? std::abs(depth_ - y0_C) : 0.0;
    direction_ = depth_ >= y0_C ? 1.0 : -1.0;
    band_ = s.acceptance.settling_band * m_.depth_step;
    plunge_done_ = !raster_;
  }

  void onStep(const StepView& v) override {
    const control::ToolReference& ref = v.task->reference();
    if (v.event) startLeg(v, ref.wrench);
    add(v, ref);
  }

  void addInternal(double commanded, double measured) {
    m_.max_internal_commanded = std::max(m_.max_internal_commanded, commanded);
    m_.max_internal_measured = std::max(m_.max_internal_measured, measured);
  }

  /// `task`: the run's supervisor, as of its last step (how the last leg ended).
  RunMetrics finish(const control::TaskSupervisor& task) {
    if (!m_.legs.empty()) m_.legs.back().ended_by = task.legEnd(m_.legs.back().index);
    finishLeg();
    if (!plunge_done_ || !raster_) m_.y_settling_time = -1.0;
    m_.rms_y_error = count_y_ ? std::sqrt(sum_y2_ / count_y_) : 0.0;
    m_.rms_orientation_error = count_e_ ? std::sqrt(sum_e2_ / count_e_) : 0.0;
    if (total_force_samples_) {
      m_.rms_force_error_x = std::sqrt(total_ex2_ / total_force_samples_);
      m_.rms_force_error_z = std::sqrt(total_ez2_ / total_force_samples_);
    }
    for (const LegMetrics& leg : m_.legs)
      m_.max_path_error = std::max(m_.max_path_error, leg.max_position_error);
    return m_;
  }

 private:
  void startLeg(const StepView& v, const Vec6& ref_C) {
    if (!m_.legs.empty()) m_.legs.back().ended_by = v.task->legEnd(m_.legs.back().index);
    finishLeg();
    LegMetrics leg;
    leg.index = v.task->legIndex();
    leg.phase = v.task->legName();
    leg.start = v.t;
    leg.reference_x = ref_C[0];
    leg.reference_z = ref_C[2];
    leg.reference = ref_C;
    leg.force_axes = v.task->forceAxes();
    m_.legs.push_back(leg);
    sum_ex2_ = sum_ez2_ = 0.0;
    z_sum_ = 0.0;
    z_count_ = 0;
    leg_last_outside_ = -1.0;
  }

  void add(const StepView& v, const control::ToolReference& ref) {
    ++m_.control_steps;
    const Vec3& p_C = v.tool_C.pose.p;
    const Vec6& h_e_C = v.h_e_C;
    const Vec6& ref_C = ref.wrench;
    const double t_rel = v.t - s_.simulation.start_time;
    const double ey = p_C.y() - depth_;
    if (raster_ && v.task->phaseCode() == static_cast<int>(control::RasterPhase::Plunge)) {
      if (std::abs(ey) > band_) last_outside_ = t_rel;
      m_.y_overshoot = std::max(m_.y_overshoot, direction_ * ey / std::max(m_.depth_step, 1e-300));
    } else {
      if (!plunge_done_ || first_step_) {
        if (!plunge_done_) {
          m_.y_settling_time = last_outside_ < 0.0 ? 0.0 : last_outside_ + dt_;
          if (last_outside_ >= t_rel - 1.5 * dt_) m_.y_settling_time = -1.0;  // never settled
        }
        plunge_done_ = true;
        m_.x_min = m_.x_max = p_C.x();
        m_.z_min = m_.z_max = p_C.z();
      }
      if (raster_) {
        sum_y2_ += ey * ey;
        ++count_y_;
      }
      m_.x_min = std::min(m_.x_min, p_C.x());
      m_.x_max = std::max(m_.x_max, p_C.x());
      m_.z_min = std::min(m_.z_min, p_C.z());
      m_.z_max = std::max(m_.z_max, p_C.z());
    }
    first_step_ = false;
    if (m_.y_settling_time >= 0.0 && t_rel >= m_.y_settling_time)
      m_.y_max_error_after_settling = std::max(m_.y_max_error_after_settling, std::abs(ey));
    const Vec3 e_rot = v.out->tool_error_C.tail<3>();
    sum_e2_ += e_rot.squaredNorm();
    ++count_e_;
    m_.max_constraint_error = std::max(m_.max_constraint_error, v.constraint_error);

    LegMetrics& leg = m_.legs.back();
    leg.end = v.t + dt_;
    z_sum_ += p_C.z();
    ++z_count_;
    leg.z_mean = z_sum_ / z_count_;
    double position_error = 0.0;
    for (int j = 0; j < 3; ++j)
      if (!leg.force_axes[static_cast<std::size_t>(j)])
        position_error = std::max(position_error, std::abs(p_C[j] - ref.pose.p[j]));
    leg.max_position_error = std::max(leg.max_position_error, position_error);  // whole leg
    for (int j = 0; j < 6; ++j)
      if (leg.force_axes[static_cast<std::size_t>(j)])
        m_.max_force_reference = std::max(m_.max_force_reference, std::abs(ref_C[j]));
    if (position_error > s_.acceptance.path_tolerance) leg_last_outside_ = v.t;
    leg.position_settling_time =
        leg_last_outside_ < 0.0 ? 0.0 : leg_last_outside_ + dt_ - leg.start;
    if (v.t >= leg.start + s_.acceptance.force_window - 1e-9) {
      const double ex = h_e_C[0] - ref_C[0];
      const double ez = h_e_C[2] - ref_C[2];
      ++leg.samples;
      leg.max_error_x = std::max(leg.max_error_x, std::abs(ex));
      leg.max_error_z = std::max(leg.max_error_z, std::abs(ez));
      for (int j = 0; j < 6; ++j)
        if (leg.force_axes[static_cast<std::size_t>(j)])
          leg.max_force_error = std::max(leg.max_force_error, std::abs(h_e_C[j] - ref_C[j]));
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

  const ClosedLoopScenario& s_;
  double dt_;
  double depth_;
  bool raster_;
  double direction_ = 1.0;
  double band_ = 0.0;
  double last_outside_ = -1.0, leg_last_outside_ = -1.0;
  bool plunge_done_ = false, first_step_ = true;
  double sum_y2_ = 0.0, sum_e2_ = 0.0, sum_ex2_ = 0.0, sum_ez2_ = 0.0;
  double total_ex2_ = 0.0, total_ez2_ = 0.0;
  long count_y_ = 0, count_e_ = 0, total_force_samples_ = 0;
  double z_sum_ = 0.0;
  long z_count_ = 0;
  RunMetrics m_;
};

/// The trajectory rows (at the output rate) and RunOptions::on_step as an observer; the
/// internal wrenches (commanded, and of the plant's grasp wrenches) on output rows.
class RecordingObserver final : public ClosedLoopObserver {
 public:
  RecordingObserver(const ClosedLoopScenario& s, Plant& plant, const ClosedLoop& loop,
                    const RunOptions& options, MetricsObserver& metrics, RunResult& result)
      : s_(s),
        plant_(plant),
        loop_(loop),
        options_(options),
        metrics_(metrics),
        result_(result),
        n_(s.model.numArms()),
        decimation_(std::max(1L, std::lround(s.controller.rate / s.simulation.output_rate))),
        X_WC_(s.controller.constraint_frame),
        grasp_wrenches_(static_cast<std::size_t>(n_), Vec6::Zero()),
        stacked_(VecX::Zero(6 * n_)),
        scratch_(VecX::Zero(6 * n_)),
        p_oi_(static_cast<std::size_t>(n_), Vec3::Zero()) {
    const auto rows = static_cast<std::size_t>(loop.steps() / decimation_ + 2);
    result_.samples.reserve(rows);
    result_.num_arms = n_;
    result_.arm_samples.reserve(rows * static_cast<std::size_t>(n_));
    adviseHugePages(result_.samples.data(), result_.samples.capacity() * sizeof(TrajectorySample));
    adviseHugePages(result_.arm_samples.data(), result_.arm_samples.capacity() * sizeof(ArmSample));
  }

  void onStep(const StepView& v) override {
    const bool output_row = v.k % decimation_ == 0;
    if (!output_row && !options_.on_step) return;
    const control::ToolReference& reference = v.task->reference();
    TrajectorySample row;
    row.t = v.t;
    row.tool_position = v.p_Wt;
    row.tool_orientation_error_C = v.out->tool_error_C.tail<3>();
    row.tool_wrench = v.h_e;
    row.measured_wrench = v.h_e_measured;
    row.object = v.state->pose;
    row.constraint_error = v.constraint_error;
    row.object_wrench_commanded = v.out->object_wrench_target;
    row.phase = v.task->phaseCode();
    row.leg = v.task->legIndex();
    row.reference_wrench = rotateSpatial(X_WC_.rotation(), reference.wrench);
    row.reference_position = X_WC_ * reference.pose.p;
    row.tool_position_C = v.tool_C.pose.p;
    row.tool_twist_C = v.tool_C.twist;
    row.tool_wrench_C = v.h_e_C;
    row.measured_wrench_C = unrotateSpatial(X_WC_.rotation(), v.h_e_measured);
    row.reference_wrench_C = reference.wrench;
    row.reference_position_C = reference.pose.p;
    row.reference_velocity_C = reference.twist.head<3>();
    row.force_axes = axisBits(v.task->forceAxes());
    if (output_row) {
      row.internal_commanded = internalWrenchNorm(loop_.controller().graspPoints(),
                                                  v.out->arm_wrenches_stacked, scratch_);
      plant_.graspWrenches(grasp_wrenches_);
      for (int i = 0; i < n_; ++i) {
        const auto u = static_cast<std::size_t>(i);
        stacked_.segment<6>(6 * i) = grasp_wrenches_[u];
        p_oi_[u] = v.state->pose.q * s_.model.arms[i].grasp.p;
        result_.arm_samples.push_back({v.out->arm_wrenches[u], grasp_wrenches_[u],
                                       composePose(v.state->pose, s_.model.arms[u].grasp)});
      }
      row.internal_measured = internalWrenchNorm(p_oi_, stacked_, scratch_);
      metrics_.addInternal(row.internal_commanded, row.internal_measured);
      result_.samples.push_back(row);
    }
    if (options_.on_step) options_.on_step(row);
  }

 private:
  const ClosedLoopScenario& s_;
  Plant& plant_;
  const ClosedLoop& loop_;
  const RunOptions& options_;
  MetricsObserver& metrics_;
  RunResult& result_;
  int n_;
  long decimation_;
  RigidTransform X_WC_;  ///< the constraint frame {C}
  std::vector<Vec6> grasp_wrenches_;
  VecX stacked_, scratch_;
  std::vector<Vec3> p_oi_;
};

}  // namespace

struct ClosedLoop::Noise {
  control::BandLimitedWhiteNoise sensor, object;
};

ClosedLoop::ClosedLoop(const ClosedLoopScenario& s, Plant& plant, const RunOptions& options)
    : s_(s),
      plant_(plant),
      noise_(options.noise && s.noise.enabled),
      controller_(s.controllerModel(), s.controller),
      contact_(makeContactModel(s)),
      X_WC_(s.controller.constraint_frame),
      t0_(s.simulation.start_time),
      dt_(controller_.period()),
      state_(s.simulation.initial_state) {
  validate(s);
  const double duration = options.duration > 0.0 ? options.duration : s.simulation.duration;
  steps_ = std::lround(duration / dt_);
  noise_sources_ = std::make_unique<Noise>(Noise{
      control::BandLimitedWhiteNoise(s.noise.sensor_power, s.noise.sample_time, options.seed, 1),
      control::BandLimitedWhiteNoise(s.noise.disturbance_power, s.noise.sample_time, options.seed,
                                     2)});
  // The same input function for both plants; the contact model's concrete type captured.
  const CooperativeModel& model = s.model;
  if (const auto* peeling = dynamic_cast<const control::PeelingEnvironment*>(contact_.get()))
    plant.setInputFunction(bindInputs(controller_, held_disturbance_, model, *peeling));
  else if (const auto* spring = dynamic_cast<const control::SpringDamperContact*>(contact_.get()))
    plant.setInputFunction(bindInputs(controller_, held_disturbance_, model, *spring));
  else
    plant.setInputFunction(bindInputs(controller_, held_disturbance_, model, control::NoContact()));
  const ToolPoint tool = toolPoint(model, state_);
  const Pose tool_W{tool.p_Wt, state_.pose.q * model.object.tool.q};
  Pose tool0_C;
  tool0_C.p = control::pointInFrame(X_WC_, tool_W.p);
  tool0_C.q = s.controller.constraint_frame.q.conjugate() * tool_W.q;
  task_ = makeTaskSupervisor(s, t0_, tool0_C);
  try {
    plant_.initialize(t0_, state_);
  } catch (const std::exception& e) {
    failure_ = std::string("the plant could not start: ") + e.what();
    stopped_ = true;
  }
}

ClosedLoop::~ClosedLoop() = default;

bool ClosedLoop::step() {
  if (stopped_) return false;
  const long k = k_;
  const double t = t0_ + static_cast<double>(k) * dt_;
  if (k > 0) {  // the plant from t_{k-1} to t_k under the held inputs
    try {
      plant_.advanceTo(t);
    } catch (const std::exception& e) {
      failure_ = std::string("the plant diverged: ") + e.what();
      stopped_ = true;
      return false;
    }
    state_ = plant_.objectState();
    if (!state_.pose.p.allFinite() || !state_.twist.allFinite() ||
        !state_.pose.q.coeffs().allFinite()) {
      failure_ = "the plant diverged: non-finite state at t = " + std::to_string(t) + " s";
      stopped_ = true;
      return false;
    }
    if (const int signal = io::interruptSignal(); signal != 0) {
      failure_ = "interrupted by " + io::signalName(signal) + " at t = " + std::to_string(t) + " s";
      stopped_ = true;
      return false;
    }
    constraint_error_ = plant_.constraintError();
    if (!(constraint_error_ <= s_.simulation.constraint_tolerance)) {
      failure_ = "the plant diverged: weld constraint error " + std::to_string(constraint_error_) +
                 " above the tolerance " + std::to_string(s_.simulation.constraint_tolerance) +
                 " at t = " + std::to_string(t) + " s";
      stopped_ = true;
      return false;
    }
  }
  // Sense: the tool kinematics once (plant model), the contact wrench and the sensor.
  StepView v;
  v.k = k;
  v.t = t;
  v.state = &state_;
  const CooperativeModel& model = s_.model;
  const Vec3 p_ot = state_.pose.q * model.object.tool.p;
  v.p_Wt = state_.pose.p + p_ot;
  v.v_Wt = state_.twist.head<3>() + state_.twist.tail<3>().cross(p_ot);
  const Mat3& R_WC = X_WC_.rotation();
  v.tool_C.pose.p = control::pointInFrame(X_WC_, v.p_Wt);
  v.tool_C.pose.q = X_WC_.quaternion().conjugate() * (state_.pose.q * model.object.tool.q);
  v.tool_C.twist << R_WC.transpose() * v.v_Wt, R_WC.transpose() * state_.twist.angular();
  v.h_e = contact_->toolWrench(v.p_Wt, v.v_Wt);
  v.h_e_measured = v.h_e;
  if (noise_) v.h_e_measured += noise_sources_->sensor.at(t - t0_);
  v.h_e_C = unrotateSpatial(R_WC, v.h_e);
  // Supervise and control; the held inputs of the period [t_k, t_k+1) written once.
  v.event = task_->update(t, v.tool_C) || k == 0;
  if (v.event) controller_.setForceAxes(task_->forceAxes());
  v.task = task_.get();
  v.out = &controller_.step(t, state_, v.h_e_measured, task_->reference());
  held_disturbance_ = noise_ ? noise_sources_->object.at(t - t0_) : Vec6::Zero();
  v.constraint_error = constraint_error_;
  for (ClosedLoopObserver* o : observers_) o->onStep(v);
  t_ = t;
  if (k == steps_) {
    complete_ = true;
    stopped_ = true;
    return false;
  }
  ++k_;
  return true;
}

RunResult runClosedLoop(const ClosedLoopScenario& s, Plant& plant, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  result.plant = plant.kind();
  result.seed = options.seed;
  result.noise = options.noise && s.noise.enabled;
  result.duration = options.duration > 0.0 ? options.duration : s.simulation.duration;

  ClosedLoop loop(s, plant, options);
  const ObjectState& x0 = s.simulation.initial_state;
  const double y0_C =
      control::pointInFrame(s.controller.constraint_frame, toolPoint(s.model, x0).p_Wt).y();
  MetricsObserver metrics(s, y0_C, loop.period());
  RecordingObserver recorder(s, plant, loop, options, metrics, result);
  loop.addObserver(metrics);
  loop.addObserver(recorder);

  auto last_progress = wall_start;
  long k = 0;
  while (loop.step()) {
    if (options.progress && (k & 255) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(100)) {
        last_progress = now;
        options.progress(loop.time() - s.simulation.start_time, result.duration);
      }
    }
    ++k;
  }
  result.complete = loop.complete();
  result.failure = loop.failure();
  result.end_time = loop.time();
  result.metrics = metrics.finish(loop.task());
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

std::vector<std::string> sanityWarnings(const ClosedLoopScenario& s) {
  std::vector<std::string> w;
  const CooperativeModel& model = s.model;
  const ObjectState& x0 = s.simulation.initial_state;
  const Pose& x_WC = s.controller.constraint_frame;
  const Vec3 p_C = control::pointInFrame(x_WC, toolPoint(model, x0).p_Wt);
  const Quat q_C = x_WC.q.conjugate() * (x0.pose.q * model.object.tool.q);
  auto number = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  if (s.environment_type != ContactType::None && p_C.y() < -1e-9)
    w.push_back(
        "simulation.initial_state: the tool starts outside the material side of {C} (^C y = " +
        number(p_C.y()) + " m < 0): no contact until the task moves it there");
  auto angleDeg = [](const Quat& a, const Quat& b) {
    return 180.0 / M_PI * 2.0 * std::acos(std::min(1.0, std::abs(a.dot(b))));
  };
  static const char* axis[6] = {"x", "y", "z", "rx", "ry", "rz"};
  AxisSelection axes = s.controller.hic.force_axis;
  std::array<bool, 6> has_reference{};
  if (s.task_type == TaskType::Raster) {
    const double a = angleDeg(s.task.orientation, q_C);
    if (a > 30.0)
      w.push_back("task.rpy_deg: " + number(a) +
                  " degrees from the tool's initial orientation in {C}");
    has_reference[0] = has_reference[2] = true;
  } else if (s.task_type == TaskType::Trajectory) {
    const control::TrajectoryRow& first = s.trajectory.rows.front();
    const double a = angleDeg(first.orientation, q_C);
    if (a > 30.0)
      w.push_back(s.trajectory_file + ": row 0: orientation " + number(a) +
                  " degrees from the tool's initial orientation in {C}");
    axes = AxisSelection{};  // the rows' selections replace controller.hic.force_axes
    const std::vector<control::TrajectoryRow>& rows = s.trajectory.rows;
    for (std::size_t k = 0; k < rows.size(); ++k)  // the wrench is linear to the next row's
      for (std::size_t j = 0; j < 6; ++j) {
        const int i = static_cast<int>(j);
        axes[j] = axes[j] || rows[k].force_axes[j];
        if (rows[k].force_axes[j] &&
            (rows[k].wrench[i] != 0.0 || (k + 1 < rows.size() && rows[k + 1].wrench[i] != 0.0)))
          has_reference[j] = true;
      }
  } else {
    std::array<bool, 6> selected = axes;
    for (std::size_t k = 0; k < s.waypoints.segments.size(); ++k) {
      const control::WaypointSegment& g = s.waypoints.segments[k];
      if (k == 0 && g.sets_orientation) {
        const double a = angleDeg(g.orientation, q_C);
        if (a > 30.0)
          w.push_back("task.segments[0]: orientation " + number(a) +
                      " degrees from the tool's initial orientation in {C}");
      }
      if (g.sets_force_axes) selected = g.force_axes;
      for (std::size_t j = 0; j < 6; ++j) {
        axes[j] = axes[j] || selected[j];
        if (selected[j] && g.wrench[static_cast<int>(j)] != 0.0) has_reference[j] = true;
      }
    }
  }
  for (std::size_t j = 0; j < 6; ++j)
    if (axes[j] && !has_reference[j])
      w.push_back(std::string("force axis ") + axis[j] +
                  " of {C} has a zero force reference throughout the task");
  return w;
}

namespace {

/// The checks of a waypoint or trajectory task: position settling after each switch, force
/// error after each switch (where a force axis is selected), path error, all in {C}.
std::vector<AcceptanceCheck> waypointChecks(const ClosedLoopScenario& s, const RunResult& r) {
  const AcceptanceParameters& a = s.acceptance;
  const RunMetrics& m = r.metrics;
  std::vector<AcceptanceCheck> checks;
  auto add = [&](std::string name, double value, double limit, bool pass, std::string what) {
    checks.push_back({std::move(name), value, limit, pass, std::move(what)});
  };
  double worst_settling = 0.0, worst_force = 0.0;
  const double force_scale = m.max_force_reference;
  bool any_force_axis = false;
  for (const LegMetrics& leg : m.legs) {
    worst_settling = std::max(worst_settling, leg.position_settling_time);
    for (int j = 0; j < 6; ++j)
      if (leg.force_axes[static_cast<std::size_t>(j)]) any_force_axis = true;
    if (leg.samples > 0) worst_force = std::max(worst_force, leg.max_force_error);
  }
  add("position_settling_time", worst_settling, a.settling_time,
      !m.legs.empty() && worst_settling <= a.settling_time,
      "longest time after a switch until the ^C position error on the position axes stays "
      "within the path tolerance [s]");
  if (any_force_axis) {
    const double limit = a.force_tolerance * force_scale;
    add("force_error_after_switch", worst_force, limit, worst_force < limit,
        "max |h_e - h_t^d| in {C} on the force axes from the window after each switch to the "
        "next [N | N m]; limit: force_tolerance times the largest force reference");
  }
  add("path_error", m.max_path_error, a.path_tolerance, m.max_path_error <= a.path_tolerance,
      "max |p - p^d| in {C} on the translational position axes over the run [m]");
  return checks;
}

}  // namespace

std::vector<AcceptanceCheck> acceptanceChecks(const ClosedLoopScenario& s, const RunResult& r) {
  if (s.task_type != TaskType::Raster) return waypointChecks(s, r);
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
