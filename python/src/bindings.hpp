// The Python module's parts (one function per layer) and the types they share.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <utility>

#include "coop/io/scenario.hpp"
#include "coop/model/cooperative.hpp"

namespace coop::python {

namespace py = pybind11;

/// An object built for one model (T(model, args...)), kept with that model: the model lives as
/// long as the object, and inputs are checked against the model's arm count.
template <class T>
struct BoundToModel {
  template <class... Args>
  explicit BoundToModel(std::shared_ptr<const CooperativeModel> m, Args&&... args)
      : model(std::move(m)), value(*model, std::forward<Args>(args)...) {}
  std::shared_ptr<const CooperativeModel> model;
  T value;
};

/// The Python class of BoundToModel<T>: constructed as `name(model, args...)` (`model` a Model,
/// not None; `args` the further constructor arguments of T, named by `arg_names`), with the
/// read-only property `model`. Returns the class for further definitions.
template <class T, class... Args, class... ArgNames>
py::class_<BoundToModel<T>> bindToModelClass(py::module_& m, const char* name, const char* doc,
                                             const ArgNames&... arg_names) {
  using Bound = BoundToModel<T>;
  py::class_<Bound> c(m, name, doc);
  c.def(py::init([](std::shared_ptr<const CooperativeModel> model, const Args&... args) {
          return new Bound(std::move(model), args...);
        }),
        py::arg("model").none(false), arg_names...);
  c.def_property_readonly("model", [](const Bound& b) { return b.model; });
  return c;
}

/// CooperativeData with the model it was constructed for: its per-model constants are valid
/// for that model only, so every algorithm refuses a Data of another model.
struct Data : BoundToModel<CooperativeData> {
  explicit Data(std::shared_ptr<const CooperativeModel> m)
      : BoundToModel(std::move(m)), zero_input(model->numArms()) {}
  CooperativeInput zero_input;  ///< the input of algorithms called without one
};

/// A loaded scenario file; `model` is one shared object, so Data(scenario.model) matches it.
struct Scenario {
  io::Scenario scenario;
  std::shared_ptr<CooperativeModel> model;
};

/// ValueError unless `data` was constructed for `model`.
void requireDataOf(const CooperativeModel& model, const Data& data);
/// ValueError unless `input` is sized for the model's arm count.
void requireInputFor(const CooperativeModel& model, const CooperativeInput& input,
                     const std::string& name = "input");

void bindModel(py::module_& m);      // types, algorithms of model/, batch, grasp matrix
void bindIo(py::module_& m);         // load_scenario, load_state, InputError
void bindControl(py::module_& m);    // the controller step
void bindReference(py::module_& m);  // the Simbody reference evaluation
void bindSim(py::module_& m);        // simulate

}  // namespace coop::python
