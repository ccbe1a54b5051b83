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
