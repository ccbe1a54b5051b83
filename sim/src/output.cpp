#include "coop/sim/output.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "coop/control/task.hpp"
#include "coop/io/interrupt.hpp"
#include "coop/io/process.hpp"
#include "coop/io/text.hpp"

namespace coop::sim {

namespace fs = std::filesystem;

namespace {

struct Column {
  const char* name;
  const char* unit;
};

// Column order of trajectory.csv (the figures refer to these by name).
const std::vector<Column>& columns() {
  static const std::vector<Column> c = {{"t", "s"},
                                        {"tool_x", "m"},
                                        {"tool_y", "m"},
                                        {"tool_z", "m"},
                                        {"tool_fx", "N"},
                                        {"tool_fy", "N"},
                                        {"tool_fz", "N"},
                                        {"tool_tx", "N m"},
                                        {"tool_ty", "N m"},
                                        {"tool_tz", "N m"},
                                        {"ref_fx", "N"},
                                        {"ref_fy", "N"},
                                        {"ref_fz", "N"},
                                        {"meas_fx", "N"},
                                        {"meas_fy", "N"},
                                        {"meas_fz", "N"},
                                        {"meas_tx", "N m"},
                                        {"meas_ty", "N m"},
                                        {"meas_tz", "N m"},
                                        {"ref_y", "m"},
                                        {"err_y", "m"},
                                        {"tool_ex", "rad"},
                                        {"tool_ey", "rad"},
                                        {"tool_ez", "rad"},
                                        {"object_x", "m"},
                                        {"object_y", "m"},
                                        {"object_z", "m"},
                                        {"object_qw", "1"},
                                        {"object_qx", "1"},
                                        {"object_qy", "1"},
                                        {"object_qz", "1"},
                                        {"internal_cmd", "N|N m"},
                                        {"internal_meas", "N|N m"},
                                        {"constraint_err", "m|rad"},
                                        {"phase", "-"},
                                        {"leg", "-"},
                                        {"tool_x_C", "m"},
                                        {"tool_y_C", "m"},
                                        {"tool_z_C", "m"},
                                        {"tool_vx_C", "m/s"},
                                        {"tool_vy_C", "m/s"},
                                        {"tool_vz_C", "m/s"},
                                        {"tool_wx_C", "rad/s"},
                                        {"tool_wy_C", "rad/s"},
                                        {"tool_wz_C", "rad/s"},
                                        {"tool_fx_C", "N"},
                                        {"tool_fy_C", "N"},
                                        {"tool_fz_C", "N"},
                                        {"tool_tx_C", "N m"},
                                        {"tool_ty_C", "N m"},
                                        {"tool_tz_C", "N m"},
                                        {"meas_fx_C", "N"},
                                        {"meas_fy_C", "N"},
                                        {"meas_fz_C", "N"},
                                        {"meas_tx_C", "N m"},
                                        {"meas_ty_C", "N m"},
                                        {"meas_tz_C", "N m"},
                                        {"ref_fx_C", "N"},
                                        {"ref_fy_C", "N"},
                                        {"ref_fz_C", "N"},
                                        {"ref_tx_C", "N m"},
                                        {"ref_ty_C", "N m"},
                                        {"ref_tz_C", "N m"},
                                        {"ref_x_C", "m"},
                                        {"ref_y_C", "m"},
                                        {"ref_z_C", "m"},
                                        {"ref_vx_C", "m/s"},
                                        {"ref_vy_C", "m/s"},
                                        {"ref_vz_C", "m/s"},
                                        {"err_x_C", "m"},
                                        {"err_y_C", "m"},
                                        {"err_z_C", "m"},
                                        {"force_axes", "bits"}};
  return c;
}

int columnIndex(const std::string& name) {  // 1-based, for gnuplot
  const auto& c = columns();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (name == c[i].name) return static_cast<int>(i) + 1;
  throw std::logic_error("no column " + name);
}

void appendNumber(std::string& line, double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", v == 0.0 ? 0.0 : v);  // no "-0"
  line += buffer;
}

/// The columns after columns(): h_o^t, then per arm (1-based) h_i^d, h_i and the EE pose,
/// all in {W}.
std::vector<std::pair<std::string, std::string>> appendedColumns(int num_arms) {
  static const char* wrench[6] = {"fx", "fy", "fz", "tx", "ty", "tz"};
  static const char* pose[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  std::vector<std::pair<std::string, std::string>> c;
  for (int j = 0; j < 6; ++j)
    c.emplace_back(std::string("object_cmd_") + wrench[j], j < 3 ? "N" : "N m");
  for (int i = 1; i <= num_arms; ++i) {
    const std::string arm = "arm" + std::to_string(i) + "_";
    for (const char* kind : {"hd_", "h_"})
      for (int j = 0; j < 6; ++j) c.emplace_back(arm + kind + wrench[j], j < 3 ? "N" : "N m");
    for (int j = 0; j < 7; ++j) c.emplace_back(arm + pose[j], j < 3 ? "m" : "1");
  }
  return c;
}

}  // namespace

std::size_t trajectoryCsvColumnCount(int num_arms) {
  return columns().size() + appendedColumns(num_arms).size();
}

void writeTrajectoryCsv(const std::string& path, const ClosedLoopScenario& scenario,
                        const RunResult& r, const RunDescription& d) {
  std::string text;
  text.reserve(r.samples.size() * 420 + 2048);
  text += "# coop simulate: scenario " + d.scenario_path + ", plant " + plantName(r.plant) +
          ", seed " + std::to_string(r.seed) + ", noise " + (r.noise ? "on" : "off") +
          "; control rate " + io::formatNumber(scenario.controller.rate) + " Hz, output rate " +
          io::formatNumber(scenario.simulation.output_rate) + " Hz\n";
  text +=
      "# tool_f*/tool_t*: true h_e (the tool on the environment, world, about the tool point);"
      " ref_f*: h_t^d; meas_*: the F/T sensor; tool_e*: tool orientation error in {C};"
      " internal_*: |(I - G^+ G) h| of the commanded h_i^d and of the plant's grasp wrenches;"
      " *_C: the same in the constraint frame {C} (tool pose, twist, wrenches, references,"
      " errors); force_axes: the selection S as bits (x 1, y 2, z 4, rx 8, ry 16, rz 32);"
      " object_cmd_*: the commanded object wrench h_o^t (about the COM); arm<i>_hd_*: h_i^d,"
      " arm<i>_h_*: the plant's h_i (about grasp point i), arm<i>_{x..qz}: the EE pose (world)\n";
  if (!r.complete) text += "# INCOMPLETE: " + r.failure + "\n";
  const int num_arms = scenario.model.numArms();
  const auto appended = appendedColumns(num_arms);
  text += "# units:";
  for (std::size_t i = 0; i < columns().size(); ++i)
    text += std::string(i ? "," : " ") + columns()[i].unit;
  for (const auto& c : appended) text += "," + c.second;
  text += "\n";
  for (std::size_t i = 0; i < columns().size(); ++i)
    text += std::string(i ? "," : "") + columns()[i].name;
  for (const auto& c : appended) text += "," + c.first;
  text += "\n";
  if (r.arm_samples.size() != r.samples.size() * static_cast<std::size_t>(num_arms) ||
      (!r.samples.empty() && r.num_arms != num_arms))
    throw std::logic_error("writeTrajectoryCsv: the result's per-arm samples do not match");
  std::size_t row = 0;
  std::string line;
  for (const TrajectorySample& s : r.samples) {
    line.clear();
    auto add = [&line](double v) {
      if (!line.empty()) line += ',';
      appendNumber(line, v);
    };
    add(s.t);
    for (int j = 0; j < 3; ++j) add(s.tool_position[j]);
    for (int j = 0; j < 6; ++j) add(s.tool_wrench[j]);
    for (int j = 0; j < 3; ++j) add(s.reference_wrench[j]);
    for (int j = 0; j < 6; ++j) add(s.measured_wrench[j]);
    add(s.reference_position.y());
    add(s.tool_position.y() - s.reference_position.y());
    for (int j = 0; j < 3; ++j) add(s.tool_orientation_error_C[j]);
    for (int j = 0; j < 3; ++j) add(s.object.p[j]);
    add(s.object.q.w());
    add(s.object.q.x());
    add(s.object.q.y());
    add(s.object.q.z());
    add(s.internal_commanded);
    add(s.internal_measured);
    add(s.constraint_error);
    add(s.phase);
    add(s.leg);
    for (int j = 0; j < 3; ++j) add(s.tool_position_C[j]);
    for (int j = 0; j < 6; ++j) add(s.tool_twist_C[j]);
    for (int j = 0; j < 6; ++j) add(s.tool_wrench_C[j]);
    for (int j = 0; j < 6; ++j) add(s.measured_wrench_C[j]);
    for (int j = 0; j < 6; ++j) add(s.reference_wrench_C[j]);
    for (int j = 0; j < 3; ++j) add(s.reference_position_C[j]);
    for (int j = 0; j < 3; ++j) add(s.reference_velocity_C[j]);
    for (int j = 0; j < 3; ++j) add(s.tool_position_C[j] - s.reference_position_C[j]);
    add(s.force_axes);
    for (int j = 0; j < 6; ++j) add(s.object_wrench_commanded[j]);
    for (int i = 0; i < num_arms; ++i) {
      const ArmSample& a = r.arm(row, i);
      for (int j = 0; j < 6; ++j) add(a.commanded_wrench[j]);
      for (int j = 0; j < 6; ++j) add(a.wrench[j]);
      for (int j = 0; j < 3; ++j) add(a.end_effector.p[j]);
      add(a.end_effector.q.w());
      add(a.end_effector.q.x());
      add(a.end_effector.q.y());
      add(a.end_effector.q.z());
    }
    ++row;
    text += line;
    text += '\n';
  }
  writeFileAtomically(path, text);
}

const std::vector<FigureSpec>& paperFigures() {
  static const std::vector<FigureSpec> f = {
      {7, "fig7", "figure07.svg", "Position regulation in the Y direction (zoomed)"},
      {8, "fig8", "figure08.svg", "Position regulation error in the Y direction"},
      {9, "fig9", "figure09.svg", "Force tracking in the X direction"},
      {10, "fig10", "figure10.svg", "Force tracking error in the X direction"},
      {11, "fig11", "figure11.svg", "Force tracking in the Z direction"},
      {12, "fig12", "figure12.svg", "Force tracking error in the Z direction"},
      {13, "fig13", "figure13.svg", "Resulting movement in the X and Z directions"},
      {14, "fig14", "figure14.svg", "Resulting movement in the X-Z plane"}};
  return f;
}

const std::vector<FigureSpec>& taskFigures() {
  static const std::vector<FigureSpec> f = {
      {0, "position_C", "task_position_C.svg",
       "Tool position in {C} and its reference on the position axes"},
      {0, "position_error_C", "task_position_error_C.svg",
       "Position error in {C} on the position axes"},
      {0, "force_C", "task_force_C.svg",
       "Tool force h_e in {C} and its reference on the force axes"},
      {0, "force_error_C", "task_force_error_C.svg",
       "Force error h_e - h_t^d in {C} on the force axes"},
      {0, "path_C", "task_path_C.svg", "Tool path in the surface plane (^C x, ^C z)"},
      {0, "orientation_error_C", "task_orientation_error_C.svg",
       "Tool orientation error e(q_t, q_t^d) in {C}"}};
  return f;
}

const std::vector<FigureSpec>& figuresFor(const ClosedLoopScenario& scenario) {
  return scenario.task_type == TaskType::Raster ? paperFigures() : taskFigures();
}

std::vector<std::string> allFigureFiles() {
  std::vector<std::string> files;
  for (const auto* set : {&paperFigures(), &taskFigures()})
    for (const FigureSpec& f : *set) files.push_back(f.file);
  return files;
}

namespace {

std::string col(const char* name) {
  return "$" + std::to_string(columnIndex(name));
}

/// The plot command of one figure (data file `csv`).
std::string plotCommands(int number, const std::string& csv, const ClosedLoopScenario& s) {
  std::ostringstream p;
  const std::string data = "'" + csv + "'";
  switch (number) {
    case 7: {
      const double zoom = std::max(5.0, 2.0 * s.acceptance.settling_time + 1.0);
      p << "set xlabel 't [s]'\nset ylabel '^C y [m]'\nset key bottom right\n"
        << "set xrange [" << s.simulation.start_time << ":" << s.simulation.start_time + zoom
        << "]\nplot " << data << " using 1:(" << col("tool_y_C")
        << ") with lines lw 2 title 'tool ^C y_t', '' using 1:(" << col("ref_y_C")
        << ") with lines dt 2 lw 2 title 'target y_t^d'\n";
      break;
    }
    case 8:
      p << "set xlabel 't [s]'\nset ylabel 'y_t - y_t^d [m]'\nplot " << data << " using 1:("
        << col("err_y_C") << ") with lines lw 1.5 title 'position error'\n";
      break;
    case 9:
    case 11: {
      const char* f = number == 9 ? "tool_fx_C" : "tool_fz_C";
      const char* r = number == 9 ? "ref_fx_C" : "ref_fz_C";
      const char* axis = number == 9 ? "X" : "Z";
      p << "set xlabel 't [s]'\nset ylabel 'force [N]'\nset key outside bottom center horizontal\n"
        << "plot " << data << " using 1:(" << col(f) << ") with lines lw 1.5 title 'h_e (" << axis
        << ")', '' using 1:(" << col(r) << ") with lines dt 2 lw 2 title 'h_t^d (" << axis
        << ")'\n";
      break;
    }
    case 10:
    case 12: {
      const char* f = number == 10 ? "tool_fx_C" : "tool_fz_C";
      const char* r = number == 10 ? "ref_fx_C" : "ref_fz_C";
      p << "set xlabel 't [s]'\nset ylabel 'h_e - h_t^d [N]'\nplot " << data << " using 1:("
        << col(f) << " - " << col(r) << ") with lines lw 1.5 title 'force error'\n";
      break;
    }
    case 13:
      p << "set xlabel 't [s]'\nset ylabel 'position [m]'\nset key outside bottom center "
           "horizontal\nplot "
        << data << " using 1:(" << col("tool_x_C")
        << ") with lines lw 2 title '^C x_t', '' using 1:(" << col("tool_z_C")
        << ") with lines lw 2 title '^C z_t'\n";
      break;
    case 14:
      p << "set xlabel '^C x [m]'\nset ylabel '^C z [m]'\nset size ratio -1\nplot " << data
        << " using (" << col("tool_x_C") << "):(" << col("tool_z_C")
        << ") with lines lw 2 title 'tool path', '' using (" << col("ref_x_C") << "):("
        << col("ref_z_C") << ") with lines dt 2 lw 1 title 'reference (position axes)'\n";
      break;
  }
  return p.str();
}

/// Which translational axes of {C} the run ever controlled in force (bits of force_axes) and
/// ever in position: a task figure draws an axis only where it has something to show.
struct AxesUsed {
  bool force[3] = {false, false, false};
  bool position[3] = {false, false, false};
};

AxesUsed axesUsed(const RunResult& r) {
  AxesUsed used;
  for (const TrajectorySample& s : r.samples)
    for (int j = 0; j < 3; ++j) {
      const bool force = (s.force_axes >> j) & 1;
      used.force[j] = used.force[j] || force;
      used.position[j] = used.position[j] || !force;
    }
  return used;
}

/// gnuplot expression: column `value` where axis j's selection bit equals `force`, else
/// undefined (1/0: gnuplot leaves the point out and breaks the line).
std::string masked(const std::string& value, int j, bool force) {
  return "((int(" + col("force_axes") + ") & " + std::to_string(1 << j) + ") " +
         (force ? "!=" : "==") + " 0 ? " + value + " : 1/0)";
}

/// The plot command of one task figure (data file `csv`), or a labelled empty plot when no
/// axis of the run applies.
std::string taskPlotCommands(const std::string& id, const std::string& csv, const AxesUsed& used) {
  static const char* axis[3] = {"x", "y", "z"};
  const std::string data = "'" + csv + "'";
  std::vector<std::string> curves;
  std::ostringstream p;
  p << "set xlabel 't [s]'\nset key outside bottom center horizontal\n";
  const auto name = [](const char* prefix, int j, const char* suffix) {
    return std::string(prefix) + axis[j] + suffix;
  };
  if (id == "position_C" || id == "position_error_C") {
    p << "set ylabel '" << (id == "position_C" ? "^C position [m]" : "p_t - p_t^d [m]") << "'\n";
    for (int j = 0; j < 3; ++j) {
      if (!used.position[j]) continue;
      if (id == "position_C") {
        curves.push_back(data + " using 1:(" + col(name("tool_", j, "_C").c_str()) +
                         ") with lines lw 2 title '^C " + axis[j] + "_t'");
        curves.push_back(data + " using 1:" + masked(col(name("ref_", j, "_C").c_str()), j, false) +
                         " with lines dt 2 lw 2 title '^C " + axis[j] + "_t^d'");
      } else {
        curves.push_back(data + " using 1:" + masked(col(name("err_", j, "_C").c_str()), j, false) +
                         " with lines lw 1.5 title '" + axis[j] + "'");
      }
    }
  } else if (id == "force_C" || id == "force_error_C") {
    p << "set ylabel '" << (id == "force_C" ? "force in {C} [N]" : "h_e - h_t^d [N]") << "'\n";
    for (int j = 0; j < 3; ++j) {
      const std::string f = col(name("tool_f", j, "_C").c_str());
      const std::string r = col(name("ref_f", j, "_C").c_str());
      if (id == "force_C") {  // the contact force on every axis, the reference where it is one
        curves.push_back(data + " using 1:(" + f + ") with lines lw 1.5 title 'h_e (" + axis[j] +
                         ")'");
        if (used.force[j])
          curves.push_back(data + " using 1:" + masked(r, j, true) +
                           " with lines dt 2 lw 2 title 'h_t^d (" + axis[j] + ")'");
      } else if (used.force[j]) {
        curves.push_back(data + " using 1:" + masked(f + " - " + r, j, true) +
                         " with lines lw 1.5 title '" + axis[j] + "'");
      }
    }
  } else if (id == "path_C") {
    p << "set xlabel '^C x [m]'\nset ylabel '^C z [m]'\nset size ratio -1\n";
    curves.push_back(data + " using (" + col("tool_x_C") + "):(" + col("tool_z_C") +
                     ") with lines lw 2 title 'tool path'");
    curves.push_back(data + " using (" + col("ref_x_C") + "):(" + col("ref_z_C") +
                     ") with lines dt 2 lw 1 title 'reference'");
  } else if (id == "orientation_error_C") {
    p << "set ylabel 'e(q_t, q_t^d) [rad]'\n";
    for (int j = 0; j < 3; ++j)
      curves.push_back(data + " using 1:(" + col(name("tool_e", j, "").c_str()) +
                       ") with lines lw 1.5 title 'e_" + axis[j] + "'");
  } else {
    throw std::logic_error("no task figure " + id);
  }
  if (curves.empty()) {  // e.g. no force axis in the whole run
    p << "unset key\nset label 1 'no " << (id.rfind("force", 0) == 0 ? "force" : "position")
      << " axis in this run' at graph 0.5, graph 0.5 center\nset xrange [0:1]\nset yrange "
         "[0:1]\nplot 1/0 notitle\n";
    return p.str();
  }
  p << "plot ";
  for (std::size_t k = 0; k < curves.size(); ++k) p << (k ? ", " : "") << curves[k];
  p << "\n";
  return p.str();
}

}  // namespace

std::vector<std::string> writeFigures(const std::string& directory, const std::string& csv_file,
                                      const ClosedLoopScenario& scenario, const RunResult& r) {
  if (csv_file.find_first_of("'/\\\n") != std::string::npos)
    throw std::invalid_argument("writeFigures: the CSV must be a plain file name in the directory");
  std::ostringstream script;
  script << "set datafile separator ','\nset encoding utf8\nset grid\n";
  const std::string suffix = std::string(" (") + plantName(r.plant) + " plant, noise " +
                             (r.noise ? "on" : "off") + (r.complete ? "" : ", INCOMPLETE") + ")";
  // gnuplot runs in `directory` and the script names only the fixed file names below: no
  // path (user text) reaches gnuplot's parser or a shell.
  std::vector<std::string> written;
  const AxesUsed used = axesUsed(r);
  for (const FigureSpec& f : figuresFor(scenario)) {
    script << "reset\nset datafile separator ','\nset grid\n"
           << "set terminal svg size 900,540 font 'sans,13' background '#ffffff'\n"
           << "set output '" << f.file << ".tmp'\n";
    if (f.number > 0)
      script << "set title \"Figure " << f.number << ". " << f.caption << suffix << "\"\n"
             << plotCommands(f.number, csv_file, scenario);
    else
      script << "set title \"" << f.caption << suffix << "\"\n"
             << taskPlotCommands(f.id, csv_file, used);
    script << "unset output\n";
    written.push_back((fs::path(directory) / f.file).string());
  }
  io::ProcessOptions gnuplot;
  gnuplot.input = script.str();
  gnuplot.working_directory = directory;
  const io::ProcessResult run = io::runProcess({"gnuplot"}, gnuplot);
  std::string messages = run.out + run.err;
  for (char& c : messages)
    if (c == '\n' || c == '\r') c = ' ';
  if (run.exit_code != 0)
    throw std::runtime_error(
        "gnuplot failed (" +
        (run.exit_code >= 0 ? "exit status " + std::to_string(run.exit_code)
                            : io::signalName(run.term_signal)) +
        (messages.empty() ? std::string(")") : "): " + messages.substr(0, 400)));
  std::vector<std::string> files;
  for (const std::string& out : written) {
    std::error_code ec;
    fs::rename(out + ".tmp", out, ec);
    if (ec) throw std::runtime_error("gnuplot did not write " + out);
    files.push_back(fs::path(out).filename().string());
  }
  return files;
}

namespace {

std::string axisNames(const control::AxisSelection& s) {
  static const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  std::string text;
  for (std::size_t j = 0; j < 6; ++j)
    if (s[j]) text += std::string(text.empty() ? "" : ",") + names[j];
  return text;
}

}  // namespace

nlohmann::ordered_json summaryJson(const ClosedLoopScenario& s, const RunResult& r,
                                   const RunDescription& d, const std::vector<std::string>& files,
                                   const std::string& figure_error) {
  using nlohmann::ordered_json;
  const RunMetrics& m = r.metrics;
  ordered_json j;
  j["scenario"] = d.scenario_path;
  j["plant"] = plantName(r.plant);
  j["seed"] = r.seed;
  j["noise"] = r.noise;
  j["complete"] = r.complete;
  j["failure"] = r.complete ? ordered_json(nullptr) : ordered_json(r.failure);
  j["duration_s"] = r.duration;
  j["end_time_s"] = r.end_time;
  j["control_rate_hz"] = s.controller.rate;
  j["output_rate_hz"] = s.simulation.output_rate;
  j["control_steps"] = m.control_steps;
  j["task"] = taskTypeName(s.task_type);
  j["environment"] = contactTypeName(s.environment_type);
  auto modelJson = [](const CooperativeModel& model) {
    ordered_json arms = ordered_json::array();
    for (const ArmParameters& a : model.arms)
      arms.push_back({{"name", a.name},
                      {"grasp_position_m", {a.grasp.p.x(), a.grasp.p.y(), a.grasp.p.z()}},
                      {"mass_kg", a.mass}});
    return ordered_json{
        {"object_mass_kg", model.object.mass},
        {"object_inertia_trace_kg_m2", model.object.inertia.trace()},
        {"tool_position_m",
         {model.object.tool.p.x(), model.object.tool.p.y(), model.object.tool.p.z()}},
        {"arms", arms}};
  };
  j["plant_model"] = modelJson(s.model);
  j["controller_model"] = modelJson(s.controllerModel());
  j["controller_model_given"] = s.controller_model.has_value();
  const double y_target =
      (s.controller.constraint_frame.p + s.controller.constraint_frame.q * Vec3(0, s.task.depth, 0))
          .y();
  j["y_regulation"] = {
      {"target_y_m", y_target},
      {"target_y_C_m", s.task.depth},
      {"depth_step_m", m.depth_step},
      {"band_fraction", s.acceptance.settling_band},
      {"settling_time_s",
       m.y_settling_time >= 0.0 ? ordered_json(m.y_settling_time) : ordered_json(nullptr)},
      {"overshoot_percent", 100.0 * m.y_overshoot},
      {"max_error_after_settling_m", m.y_max_error_after_settling}};
  ordered_json legs = ordered_json::array();
  for (const LegMetrics& l : m.legs)
    legs.push_back(
        {{"leg", l.index},
         {"phase", l.phase},
         {"start_s", l.start},
         {"end_s", l.end},
         {"ref_fx_N", l.reference_x},
         {"ref_fz_N", l.reference_z},
         {"judged_steps", l.samples},
         {"max_error_fx_N", l.max_error_x},
         {"max_error_fz_N", l.max_error_z},
         {"rms_error_fx_N", l.rms_error_x},
         {"rms_error_fz_N", l.rms_error_z},
         {"max_error_percent_of_F", 100.0 * std::max(l.max_error_x, l.max_error_z) / s.task.force},
         {"mean_z_m", l.z_mean},
         {"force_axes", axisNames(l.force_axes)},
         {"ref_C",
          {l.reference[0], l.reference[1], l.reference[2], l.reference[3], l.reference[4],
           l.reference[5]}},
         {"max_force_error_C", l.max_force_error},
         {"max_position_error_C_m", l.max_position_error},
         {"position_settling_time_s", l.position_settling_time},
         {"ended_by", control::legEndName(l.ended_by)}});
  j["force_tracking"] = {{"judged_from_s_after_switch", s.acceptance.force_window}, {"legs", legs}};
  ordered_json pass_z = ordered_json::array();
  for (const LegMetrics& l : m.legs)
    if (l.phase == "-x" || l.phase == "+x") pass_z.push_back(l.z_mean);
  j["path"] = {{"frame", "C"},       {"x_min_m", m.x_min}, {"x_max_m", m.x_max},
               {"z_min_m", m.z_min}, {"z_max_m", m.z_max}, {"x_pass_mean_z_m", pass_z}};
  j["rms"] = {{"y_error_m", m.rms_y_error},
              {"force_error_x_N", m.rms_force_error_x},
              {"force_error_z_N", m.rms_force_error_z},
              {"orientation_error_rad", m.rms_orientation_error}};
  j["internal_wrench"] = {{"max_commanded", m.max_internal_commanded},
                          {"max_measured", m.max_internal_measured}};
  j["max_constraint_error"] = m.max_constraint_error;
  j["max_path_error_C_m"] = m.max_path_error;
  ordered_json checks = ordered_json::array();
  bool all = true;
  for (const AcceptanceCheck& c : acceptanceChecks(s, r)) {
    checks.push_back({{"name", c.name},
                      {"value", c.value},
                      {"limit", c.limit},
                      {"pass", c.pass},
                      {"what", c.description}});
    all = all && c.pass;
  }
  j["acceptance"] = {{"applies", !r.noise}, {"passed", all && r.complete}, {"checks", checks}};
  j["files"] = files;
  if (!figure_error.empty()) j["figure_error"] = figure_error;
  j["wall_time_s"] = r.wall_seconds;
  j["real_time_factor"] =
      r.wall_seconds > 0.0 ? (r.end_time - s.simulation.start_time) / r.wall_seconds : 0.0;
  return j;
}

}  // namespace coop::sim
