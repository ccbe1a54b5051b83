// sim/ in Python: `coop.simulate`, the closed loop of Fig. 4 on either plant, returning the
// trajectory as numpy arrays and the summary (summary.json's content) as a dict. No file is
// written.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <functional>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/scenario_sections.hpp"

namespace coop::python {

namespace {

/// One trajectory field: its name in the dict, its width (1: a 1-D array) and how to read it
/// from a sample into `out` (width entries).
struct TrajectoryField {
  const char* name;
  int width;
  std::function<void(const sim::TrajectorySample&, double* out)> read;
};

template <int Size>
void copyVector(const Eigen::Matrix<double, Size, 1>& v, double* out) {
  for (int j = 0; j < Size; ++j) out[j] = v[j];
}

/// The trajectory's fields, named as sim::TrajectorySample's members (a new member: one line).
const std::vector<TrajectoryField>& trajectoryFields() {
  using S = sim::TrajectorySample;
  static const std::vector<TrajectoryField> fields = {
      {"t", 1, [](const S& s, double* o) { o[0] = s.t; }},
      {"tool_position", 3, [](const S& s, double* o) { copyVector(s.tool_position, o); }},
      {"tool_orientation_error_C", 3,
       [](const S& s, double* o) { copyVector(s.tool_orientation_error_C, o); }},
      {"tool_wrench", 6, [](const S& s, double* o) { copyVector(s.tool_wrench, o); }},
      {"measured_wrench", 6, [](const S& s, double* o) { copyVector(s.measured_wrench, o); }},
      {"reference_wrench", 6, [](const S& s, double* o) { copyVector(s.reference_wrench, o); }},
      {"reference_position", 3, [](const S& s, double* o) { copyVector(s.reference_position, o); }},
      {"object_position", 3, [](const S& s, double* o) { copyVector(s.object.p, o); }},
      {"object_orientation", 4,
       [](const S& s, double* o) { copyVector(quatToWxyz(s.object.q), o); }},
      {"internal_commanded", 1, [](const S& s, double* o) { o[0] = s.internal_commanded; }},
      {"internal_measured", 1, [](const S& s, double* o) { o[0] = s.internal_measured; }},
      {"constraint_error", 1, [](const S& s, double* o) { o[0] = s.constraint_error; }},
      {"phase", 1, [](const S& s, double* o) { o[0] = s.phase; }},
      {"leg", 1, [](const S& s, double* o) { o[0] = s.leg; }},
  };
  return fields;
}

/// {field name: (n,) or (n, width) float64 array} over the samples.
py::dict trajectoryToDict(const std::vector<sim::TrajectorySample>& samples) {
  py::dict trajectory;
  const auto n = static_cast<py::ssize_t>(samples.size());
  for (const TrajectoryField& field : trajectoryFields()) {
    py::array_t<double> column =
        field.width == 1 ? py::array_t<double>(n)
                         : py::array_t<double>({n, static_cast<py::ssize_t>(field.width)});
    double* out = column.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) field.read(samples[i], out + i * field.width);
    trajectory[field.name] = column;
  }
  return trajectory;
}

py::tuple simulate(const std::string& path, const std::string& plant,
                   std::optional<double> duration, std::optional<bool> noise,
                   std::optional<long long> seed) {
  sim::PlantKind kind;
  if (plant == "reduced") {
    kind = sim::PlantKind::Reduced;
  } else if (plant == "reference") {
    kind = sim::PlantKind::Reference;
  } else {
    throw py::value_error("plant: expected 'reduced' or 'reference', got '" + plant + "'");
  }
  const sim::ClosedLoopScenario scenario = sim::loadClosedLoopScenario(path);
  sim::RunOptions run;
  run.duration = scenario.simulation.duration;
  if (duration) {
    run.duration = *duration;
    if (!std::isfinite(run.duration) || run.duration <= 0.0)
      throw py::value_error("duration: must be a positive number of seconds");
  }
  run.noise = noise.value_or(scenario.noise.enabled);
  run.seed = scenario.noise.seed;
  if (seed) {
    if (*seed < 0) throw py::value_error("seed: must be non-negative");
    run.seed = static_cast<std::uint64_t>(*seed);
  }
  sim::RunResult result;
  {
    py::gil_scoped_release release;
    auto p = sim::makePlant(kind, scenario.model, scenario.simulation.reduced,
                            scenario.simulation.reference);
    result = sim::runClosedLoop(scenario, *p, run);
  }
  const auto summary = sim::summaryJson(scenario, result, sim::RunDescription{path}, {}, "");
  py::object loads = py::module_::import("json").attr("loads");
  return py::make_tuple(trajectoryToDict(result.samples), loads(summary.dump()));
}

}  // namespace

void bindSim(py::module_& m) {
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("plant") = "reduced",
        py::arg("duration") = py::none(), py::arg("noise") = py::none(),
        py::arg("seed") = py::none(),
        "Runs the closed loop of a scenario file on the 'reduced' or 'reference' plant (as "
        "`coop simulate`, without files). duration [s], noise (bool) and seed default to the "
        "scenario's. Returns (trajectory, summary): trajectory a dict of numpy arrays at the "
        "output rate (t, tool_position (n, 3), tool_wrench (n, 6), ...), summary the dict of "
        "summary.json (summary['complete'] is False when the run stopped early).");
}

}  // namespace coop::python
