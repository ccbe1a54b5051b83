// reference/ in Python: the Simbody closed-chain forward dynamics at one state (what
// `coop eval` reports as "reference").
#include "arrays.hpp"
#include "bindings.hpp"
#include "coop/reference/reference_model.hpp"

namespace coop::python {

namespace {

py::dict evaluationToDict(const ReferenceEvaluation& e) {
  py::dict d;
  d["acceleration"] = toNumpy(e.acceleration);
  d["grasp_wrenches"] = toNumpy(e.grasp_wrenches, 6);
  d["end_effector_reactions"] = toNumpy(e.end_effector_reactions, 6);
  d["impedance_wrenches"] = toNumpy(e.impedance_wrenches, 6);
  d["end_effector_accelerations"] = toNumpy(e.end_effector_accelerations, 6);
  py::dict errors;
  errors["position"] = e.constraint_errors.position;
  errors["velocity"] = e.constraint_errors.velocity;
  errors["acceleration"] = e.constraint_errors.acceleration;
  d["constraint_errors"] = errors;
  d["constraint_error"] = e.constraint_error;
  d["weld_power"] = e.weld_power;
  return d;
}

using Reference = BoundToModel<ReferenceModel>;

}  // namespace

void bindReference(py::module_& m) {
  bindToModelClass<ReferenceModel>(m, "ReferenceModel",
                                   "The Simbody closed-chain reference of a Model, reusable for "
                                   "many states (building it costs more than an evaluation).")
      .def(
          "evaluate",
          [](Reference& r, const ObjectState& state, const CooperativeInput& input) {
            requireInputFor(*r.model, input);
            return evaluationToDict(r.value.evaluate(state, input));
          },
          py::arg("state"), py::arg("input"),
          "Forward dynamics at (state, input) as a dict: acceleration (6), grasp_wrenches "
          "(N, 6), end_effector_reactions, impedance_wrenches, end_effector_accelerations "
          "(N, 6 each), constraint_errors, constraint_error, weld_power.");
  m.def(
      "evaluate_reference",
      [](const CooperativeModel& model, const ObjectState& state, const CooperativeInput& input) {
        requireInputFor(model, input);
        return evaluationToDict(evaluateReference(model, state, input));
      },
      py::arg("model"), py::arg("state"), py::arg("input"),
      "One-shot reference forward dynamics (as `coop eval` does; see ReferenceModel.evaluate).");
}

}  // namespace coop::python
