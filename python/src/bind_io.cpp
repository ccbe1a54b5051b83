// io/ in Python: scenario and state files. A file that cannot be used raises coop.InputError
// (a ValueError) whose message is the CLI's error line without its "coop: error: " prefix,
// with the parts as attributes file, key and reason.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "coop/io/eval_state.hpp"
#include "coop/io/input_error.hpp"

namespace coop::python {

void bindIo(py::module_& m) {
  // Never destroyed: the type object must outlive the interpreter's finalization.
  static auto* input_error = new py::exception<io::InputError>(m, "InputError", PyExc_ValueError);
  input_error->doc() =
      "A scenario or state file that cannot be used: str() is 'FILE: KEY: REASON' (the line "
      "`coop` prints after 'coop: error: '); attributes file, key, reason.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::InputError& e) {
      py::object error = py::handle(input_error->ptr())(e.what());
      error.attr("file") = e.file();
      error.attr("key") = e.key();
      error.attr("reason") = e.reason();
      PyErr_SetObject(input_error->ptr(), error.ptr());
    }
  });

  py::class_<Scenario>(m, "Scenario", "A loaded scenario file (coop.load_scenario).")
      .def_property_readonly("path", [](const Scenario& s) { return s.scenario.path; })
      .def_readonly("model", &Scenario::model, "The validated Model (the same object each time).")
      .def_property_readonly("arm_names", [](const Scenario& s) { return s.scenario.arm_names; });

  m.def(
      "load_scenario",
      [](const std::string& path) {
        Scenario s{io::loadScenario(path), nullptr};
        s.model = std::make_shared<CooperativeModel>(s.scenario.model);
        return s;
      },
      py::arg("path"),
      "Loads and validates a scenario file (the model part; see docs/scenario.md). Raises "
      "coop.InputError naming the file, the key and the reason.");
  m.def(
      "load_state",
      [](const std::string& path, const CooperativeModel& model) {
        io::EvalState state = io::loadState(path, model);
        return py::make_tuple(state.object, state.input);
      },
      py::arg("path"), py::arg("model"),
      "Loads a state file of `coop eval --state` for `model`: (ObjectState, CooperativeInput).");
}

}  // namespace coop::python
