// The closed loop of Fig. 4 (design §5-7) in `coop verify`: the reduced and the reference
// plants against each other, the paper's claims (Fig. 7-14) judged by the simulation's own
// summary (sim::acceptanceChecks), and the RMS errors with noise on. Every run goes through
// sim::runClosedLoop, the one closed loop of the project; the figures of Fig. 7-14 are the SVGs
// `coop simulate` writes (sim::writeFigures), inlined.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "check_util.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/sim/simulation.hpp"
#include "coop/verification/checks.hpp"
#include "coop/verification/data_directory.hpp"
#include "coop/verification/user_system.hpp"
#include "systems.hpp"

namespace coop::verification {

using detail::sci;

namespace fs = std::filesystem;

std::string paperScenarioPath() {
  return fixturePath("paper_peeling.yaml");
}

namespace {

/// Every control step of one closed-loop run and its result.
struct RecordedRun {
  sim::RunResult result;
  std::vector<sim::TrajectorySample> steps;
};

/// The checked scenario: the context's user system, else the paper's.
struct CheckedScenario {
  sim::ClosedLoopScenario scenario;
  std::string path;
  std::string label;
  CooperativeModel reduced_model;  ///< the reduced plant's model (UserSystem::model_under_test)
};

CheckedScenario checkedScenario(const CheckContext& context) {
  if (context.system)
    return {context.system->scenario, context.system->path, context.system->label,
            context.system->model_under_test};
  const sim::ClosedLoopScenario paper = sim::loadClosedLoopScenario(paperScenarioPath());
  return {paper, paperScenarioPath(), "the paper's scenario", paper.model};
}

RecordedRun runPaperScenario(const sim::ClosedLoopScenario& scenario, sim::PlantKind kind,
                             double duration, bool noise,
                             const CooperativeModel* reduced_model = nullptr) {
  const CooperativeModel& model =
      kind == sim::PlantKind::Reduced && reduced_model ? *reduced_model : scenario.model;
  auto plant =
      sim::makePlant(kind, model, scenario.simulation.reduced, scenario.simulation.reference);
  RecordedRun run;
  sim::RunOptions options;
  options.duration = duration;
  options.noise = noise;
  options.seed = scenario.noise.seed;
  options.on_step = [&run](const sim::TrajectorySample& row) { run.steps.push_back(row); };
  run.result = sim::runClosedLoop(scenario, *plant, options);
  return run;
}

std::string seconds(double t) {
  std::ostringstream s;
  s << t << " s";
  return s.str();
}

/// The rows that describe what the run did along its task: the legs between switch events and,
/// for the raster, its extents in {C}; for the other tasks the largest position error.
void addTaskRows(CheckResult& r, const sim::ClosedLoopScenario& scenario,
                 const sim::RunMetrics& m) {
  r.addRow("legs (between switch events)", std::to_string(m.legs.size()));
  if (scenario.task_type == sim::TaskType::Raster)
    r.addRow("raster extents ^C x, z", "x in [" + sci(m.x_min) + ", " + sci(m.x_max) + "], z in [" +
                                           sci(m.z_min) + ", " + sci(m.z_max) + "] m");
  else
    r.addRow("max ^C position error on the position axes", sci(m.max_path_error) + " m");
}

/// The SVGs that `coop simulate` writes for `result` (sim::writeFigures: Fig. 7-14 for the
/// raster, the task figures in {C} otherwise), as pre-rendered report figures. A gnuplot failure
/// becomes a note, not a failed check.
void addRunFigures(CheckResult& r, const sim::ClosedLoopScenario& scenario,
                   const std::string& scenario_path, const sim::RunResult& result,
                   const std::string& id_suffix) {
  char pattern[] = "/tmp/coop-verify-fig-XXXXXX";
  const char* tmp = mkdtemp(pattern);
  if (tmp == nullptr) throw std::runtime_error("cannot create a temporary directory in /tmp");
  const fs::path dir(tmp);
  try {
    sim::writeTrajectoryCsv((dir / "trajectory.csv").string(), scenario, result,
                            sim::RunDescription{scenario_path});
    sim::writeFigures(dir.string(), "trajectory.csv", scenario, result);
    for (const sim::FigureSpec& spec : sim::figuresFor(scenario)) {
      std::ifstream in(dir / spec.file, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      Figure figure;
      const std::string paper =
          spec.number > 0 ? "Fig. " + std::to_string(spec.number) : std::string();
      figure.id = spec.id + id_suffix;
      figure.title = paper.empty() ? spec.caption : paper + ": " + spec.caption;
      figure.caption = (paper.empty() ? spec.caption : paper + " of the paper: " + spec.caption) +
                       " (" + sim::plantName(result.plant) + " plant, noise " +
                       (result.noise ? "on" : "off") + ", as `coop simulate` draws it).";
      figure.svg = text.str();
      if (figure.svg.empty()) throw std::runtime_error("gnuplot wrote no " + spec.file);
      r.figures.push_back(std::move(figure));
    }
  } catch (const std::exception& e) {
    r.notes.push_back(std::string("figures not drawn: ") + e.what());
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace

CheckResult checkClosedLoopPlants(const CheckContext& context) {
  CheckResult r;
  r.name = "closed_loop_plants";
  r.title = "Closed loop (Fig. 4) on the reduced plant (Eq. 13) vs the Simbody reference plant";
  const double position_tolerance = 1e-6, force_tolerance = 1e-4;
  const CheckedScenario checked = checkedScenario(context);
  const sim::ClosedLoopScenario& scenario = checked.scenario;
  r.compared = checked.label +
               ", noise off, controller at its rate: the tool position ^C p_t and the "
               "tool wrench ^C h_e in the task frame {C} at every control step, reduced plant "
               "vs reference plant";
  r.metric =
      "max over steps of max(|d ^C p_t|_inf / 1e-6 m, |d ^C h_e|_inf / 1e-4 N): each "
      "difference in {C} as a fraction of its tolerance";
  r.unit = "fraction of tolerance";
  r.tolerance = 1.0;
  // Full: 30 s (the reference plant runs the 200 s scenario in about 4 minutes, too long for
  // the full report's budget); it covers the plunge, the first -X leg's start and its switch.
  const double duration = std::min(context.quick ? 4.0 : 30.0, scenario.simulation.duration);
  const RecordedRun reduced =
      runPaperScenario(scenario, sim::PlantKind::Reduced, duration, false, &checked.reduced_model);
  const RecordedRun reference =
      runPaperScenario(scenario, sim::PlantKind::Reference, duration, false);
  if (!reduced.result.complete) r.notes.push_back("reduced run: " + reduced.result.failure);
  if (!reference.result.complete) r.notes.push_back("reference run: " + reference.result.failure);
  const std::size_t n = std::min(reduced.steps.size(), reference.steps.size());
  double worst_position = 0.0, worst_force = 0.0, worst_position_at = 0.0, worst_force_at = 0.0;
  FigureSeries position_trace{"|d ^C p_t|_inf [m]", {}, {}},
      force_trace{"|d ^C h_e|_inf [N]", {}, {}};
  for (std::size_t k = 0; k < n; ++k) {
    const sim::TrajectorySample &a = reduced.steps[k], &b = reference.steps[k];
    const double dp = (a.tool_position_C - b.tool_position_C).cwiseAbs().maxCoeff();
    const double df = (a.tool_wrench_C - b.tool_wrench_C).cwiseAbs().maxCoeff();
    if (dp > worst_position || !std::isfinite(dp)) worst_position = dp, worst_position_at = a.t;
    if (df > worst_force || !std::isfinite(df)) worst_force = df, worst_force_at = a.t;
    position_trace.x.push_back(a.t);
    position_trace.y.push_back(dp);
    force_trace.x.push_back(a.t);
    force_trace.y.push_back(df);
  }
  r.samples = static_cast<long>(n);
  const bool complete = reduced.result.complete && reference.result.complete &&
                        reduced.steps.size() == reference.steps.size();
  r.worst_error = complete
                      ? std::max(worst_position / position_tolerance, worst_force / force_tolerance)
                      : std::numeric_limits<double>::infinity();
  r.worst_at = worst_position / position_tolerance >= worst_force / force_tolerance
                   ? "tool position, t = " + seconds(worst_position_at)
                   : "h_e, t = " + seconds(worst_force_at);
  r.addRow("simulated time", seconds(duration) + (context.quick ? " (quick)" : ""));
  r.addRow("max tool position difference in {C}",
           sci(worst_position) + " m at t = " + seconds(worst_position_at) + " (tolerance 1e-6 m)");
  r.addRow("max h_e difference in {C}",
           sci(worst_force) + " N at t = " + seconds(worst_force_at) + " (tolerance 1e-4 N)");
  r.addRow("reference weld error (max)", sci(reference.result.metrics.max_constraint_error));
  r.addRow("tool ^C x at the end (reduced / reference)",
           sci(reduced.steps.empty() ? 0.0 : reduced.steps.back().tool_position_C.x()) + " / " +
               sci(reference.steps.empty() ? 0.0 : reference.steps.back().tool_position_C.x()) +
               " m");
  r.addRow("wall time (reduced / reference)",
           seconds(reduced.result.wall_seconds) + " / " + seconds(reference.result.wall_seconds));
  if (!context.quick)
    r.notes.push_back(
        "The full run compares the first 30 s (not the scenario's 200 s): the reference plant "
        "takes about 4 minutes for 200 s, beyond the full report's 10-minute budget with the "
        "other checks.");
  for (auto [id, title, series] :
       {std::make_tuple("position", "Plant difference: tool position in {C}", &position_trace),
        std::make_tuple("force", "Plant difference: tool wrench h_e in {C}", &force_trace)}) {
    Figure f;
    f.id = std::string("difference-") + id;
    f.title = title;
    f.x_label = "t [s]";
    f.y_label = series->label;
    f.log_y = true;
    f.series = {thinned(*series)};
    f.caption = std::string("Reduced minus reference plant, closed loop, noise off (") + title +
                "; max over the components).";
    r.figures.push_back(std::move(f));
  }
  r.judge();
  return r;
}

CheckResult checkPaperClaims(const CheckContext& context) {
  const CheckedScenario checked = checkedScenario(context);
  // Quick: 50 s, the first -X pass (2-22 s), the Z step and the +X pass back (to about 44 s),
  // so that every claim can be judged (20 s would end inside the first pass).
  const double duration = std::min(context.quick ? 50.0 : checked.scenario.simulation.duration,
                                   checked.scenario.simulation.duration);
  CheckResult r = checkPaperClaimsOn(checked.scenario, duration, context.quick);
  if (context.system) {
    r.name = "acceptance";
    r.title = "The scenario's acceptance claims on the reduced plant, noise off";
  }
  return r;
}

CheckResult checkPaperClaimsOn(const sim::ClosedLoopScenario& scenario, double duration,
                               bool quick) {
  CheckResult r;
  r.name = "paper_claims";
  r.title = "design §7: the paper's claims (Fig. 7-14) on the reduced plant, noise off";
  const RecordedRun run = runPaperScenario(scenario, sim::PlantKind::Reduced, duration, false);
  const std::vector<sim::AcceptanceCheck> claims = sim::acceptanceChecks(scenario, run.result);
  r.compared =
      "the reduced plant's closed loop on the scenario against the claims of design §7, "
      "as `coop simulate` judges them in summary.json (sim::acceptanceChecks)";
  r.metric = "number of claims that fail (of " + std::to_string(claims.size()) +
             "), an incomplete run counting as all failed";
  r.unit = "failed claims";
  r.tolerance = 0.0;
  int failed = 0;
  for (const sim::AcceptanceCheck& c : claims) {
    if (!c.pass) {
      ++failed;
      r.worst_at += (r.worst_at.empty() ? "" : ", ") + c.name;
    }
    r.addRow(c.name, sci(c.value) + " (limit " + sci(c.limit) + "): " + (c.pass ? "PASS" : "FAIL") +
                         " - " + c.description);
  }
  r.samples = static_cast<long>(claims.size());
  r.worst_error = run.result.complete ? failed : static_cast<double>(claims.size());
  if (!run.result.complete) r.notes.push_back("run incomplete: " + run.result.failure);
  const sim::RunMetrics& m = run.result.metrics;
  r.addRow("simulated time", seconds(duration) + (quick ? " (quick)" : ""));
  addTaskRows(r, scenario, m);
  r.addRow("max internal wrench commanded (Eq. 23)", sci(m.max_internal_commanded));
  r.addRow("wall time", seconds(run.result.wall_seconds));
  addRunFigures(r, scenario, "(the checked scenario)", run.result, "");
  r.judge();
  return r;
}

CheckResult checkClosedLoopNoise(const CheckContext& context) {
  CheckResult r;
  r.name = "closed_loop_noise";
  r.title = "Closed loop with noise on (design §6-7): RMS errors (informational)";
  r.informational = true;
  const CheckedScenario checked = checkedScenario(context);
  const sim::ClosedLoopScenario& scenario = checked.scenario;
  if (context.system && !scenario.noise.enabled)
    return detail::notApplicable(r.name, r.title, "the scenario has noise off (noise.enabled)");
  const double duration =
      std::min(context.quick ? 50.0 : scenario.simulation.duration, scenario.simulation.duration);
  const RecordedRun run =
      runPaperScenario(scenario, sim::PlantKind::Reduced, duration, true, &checked.reduced_model);
  const sim::RunMetrics& m = run.result.metrics;
  r.compared = "the reduced plant's closed loop on " + checked.label +
               " with the sensor noise and object disturbance of the scenario (seed " +
               std::to_string(scenario.noise.seed) + ") against the task's references";
  const bool raster = scenario.task_type == sim::TaskType::Raster;
  r.metric = raster ? "RMS of the tool's Y error after the plunge [m] (reported, not judged)"
                    : "max ^C position error of the tool on the position axes [m] (reported, "
                      "not judged)";
  r.unit = raster ? "m (RMS Y error, not judged)" : "m (max position error, not judged)";
  r.tolerance = std::numeric_limits<double>::infinity();
  r.worst_error = raster ? m.rms_y_error : m.max_path_error;
  r.samples = m.control_steps;
  r.addRow("simulated time", seconds(duration) + (context.quick ? " (quick)" : ""));
  if (raster) {
    r.addRow("RMS Y error after the plunge",
             sci(m.rms_y_error) + " m (depth target " + sci(scenario.task.depth) + " m)");
    r.addRow("RMS force error X / Z (judged windows)",
             sci(m.rms_force_error_x) + " / " + sci(m.rms_force_error_z) +
                 " N (|F| = " + sci(scenario.task.force) + " N)");
  }
  r.addRow("RMS orientation error", sci(m.rms_orientation_error) + " rad");
  addTaskRows(r, scenario, m);
  if (raster && m.rms_y_error > scenario.task.depth)
    r.notes.push_back(
        "Finding: with the specified noise powers the sensor noise drives the Y axis to an RMS "
        "error of " +
        sci(m.rms_y_error) + " m, more than the " + sci(scenario.task.depth) +
        " m depth: the tool leaves the material and the raster breaks up (see Fig. 13-14 "
        "below). The paper's claims are judged with noise off (paper_claims).");
  if (!run.result.complete) r.notes.push_back("run incomplete: " + run.result.failure);
  addRunFigures(r, scenario, checked.path, run.result, "-noise");
  r.judge();
  r.passed = run.result.complete && std::isfinite(r.worst_error);
  return r;
}

}  // namespace coop::verification
