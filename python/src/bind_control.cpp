// control/ in Python: the centralized controller's step (Eq. 4, 22-26) with its parameters
// and the tool reference in {C}.
#include <pybind11/stl.h>

#include <cmath>

#include "arrays.hpp"
#include "bindings.hpp"
#include "coop/control/controller.hpp"
#include "coop/sim/scenario_sections.hpp"

namespace coop::python {

namespace {

using control::CentralizedController;
using control::ControllerOutput;
using control::ControllerParameters;
using control::LoadDistribution;
using control::ToolReference;

py::dict outputToDict(const ControllerOutput& o) {
  py::dict d;
  d["t"] = o.t;
  d["tool_C"] = motionToDict(o.tool_C);
  d["tool_wrench_C"] = toNumpy(o.tool_wrench_C);
  d["tool_error_C"] = toNumpy(o.tool_error_C);
  d["tool_acceleration_target_C"] = toNumpy(o.tool_acceleration_target_C);
  d["tool_acceleration_target"] = toNumpy(o.tool_acceleration_target);
  d["object_acceleration_target"] = toNumpy(o.object_acceleration_target);
  d["object_wrench_target"] = toNumpy(o.object_wrench_target);
  d["object_target"] = motionToDict(o.object_target);
  d["arm_wrenches"] = toNumpy(o.arm_wrenches, 6);
  py::list arms;
  for (const Motion& motion : o.arm_desired) arms.append(motionToDict(motion));
  d["arm_desired"] = arms;
  return d;
}

double finiteTime(double t, const char* name) {
  if (!std::isfinite(t)) throw py::value_error(std::string(name) + ": not finite");
  return t;
}

using Controller = BoundToModel<CentralizedController>;

}  // namespace

void bindControl(py::module_& m) {
  py::class_<ToolReference>(m, "ToolReference",
                            "The tool's reference in {C}: pose ^C x_t^d [p, q (w first)] (7), "
                            "twist (6), acceleration (6) on position axes, wrench ^C h_t^d (6) "
                            "on force axes.")
      .def(py::init(
               [](py::object pose, py::object twist, py::object acceleration, py::object wrench) {
                 ToolReference r;
                 if (!pose.is_none()) r.pose = toPose(pose, "pose");
                 if (!twist.is_none()) r.twist = toFixedVector<6>(twist, "twist");
                 if (!acceleration.is_none())
                   r.acceleration = toFixedVector<6>(acceleration, "acceleration");
                 if (!wrench.is_none()) r.wrench = toFixedVector<6>(wrench, "wrench");
                 return r;
               }),
           py::arg("pose") = py::none(), py::arg("twist") = py::none(),
           py::arg("acceleration") = py::none(), py::arg("wrench") = py::none())
      .def_property_readonly("pose", [](const ToolReference& r) { return poseToNumpy(r.pose); })
      .def_property_readonly("twist", [](const ToolReference& r) { return toNumpy(r.twist); })
      .def_property_readonly("acceleration",
                             [](const ToolReference& r) { return toNumpy(r.acceleration); })
      .def_property_readonly("wrench", [](const ToolReference& r) { return toNumpy(r.wrench); });

  py::class_<ControllerParameters>(
      m, "ControllerParameters",
      "Controller parameters: rate [Hz]; Eq. 4 per axis of {C} (force_axes: 6 bools, mass, "
      "damping, stiffness: 6 each); constraint_frame {C} in {W} [p, q (w first)] (7); "
      "distribution 'moore_penrose' or 'weighted' with weights (N, 6, 6) SPD.")
      .def(py::init([](double rate, py::object force_axes, py::object mass, py::object damping,
                       py::object stiffness, py::object constraint_frame,
                       const std::string& distribution, py::object weights) {
             ControllerParameters p;
             p.rate = rate;
             if (!force_axes.is_none()) {
               const auto axes = force_axes.cast<std::vector<bool>>();
               if (axes.size() != 6) throw py::value_error("force_axes: expected 6 booleans");
               for (int i = 0; i < 6; ++i) p.hic.force_axis[i] = axes[i];
             }
             if (!mass.is_none()) p.hic.mass = toFixedVector<6>(mass, "mass");
             if (!damping.is_none()) p.hic.damping = toFixedVector<6>(damping, "damping");
             if (!stiffness.is_none()) p.hic.stiffness = toFixedVector<6>(stiffness, "stiffness");
             if (!constraint_frame.is_none())
               p.constraint_frame = toPose(constraint_frame, "constraint_frame");
             if (distribution == "weighted") {
               p.distribution = LoadDistribution::Weighted;
             } else if (distribution != "moore_penrose") {
               throw py::value_error("distribution: expected 'moore_penrose' or 'weighted', got '" +
                                     distribution + "'");
             }
             if (!weights.is_none()) {
               const auto w = toDoubleArray(weights, "weights");
               requireShape(w, {-1, 6, 6}, "weights");
               for (py::ssize_t i = 0; i < w.shape(0); ++i)
                 p.distribution_weights.push_back(
                     Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(w.data() +
                                                                                    36 * i));
             }
             return p;
           }),
           py::arg("rate") = 1000.0, py::arg("force_axes") = py::none(),
           py::arg("mass") = py::none(), py::arg("damping") = py::none(),
           py::arg("stiffness") = py::none(), py::arg("constraint_frame") = py::none(),
           py::arg("distribution") = "moore_penrose", py::arg("weights") = py::none())
      .def_readonly("rate", &ControllerParameters::rate)
      .def_property_readonly("force_axes",
                             [](const ControllerParameters& p) {
                               return std::vector<bool>(p.hic.force_axis.begin(),
                                                        p.hic.force_axis.end());
                             })
      .def_property_readonly("mass",
                             [](const ControllerParameters& p) { return toNumpy(p.hic.mass); })
      .def_property_readonly("damping",
                             [](const ControllerParameters& p) { return toNumpy(p.hic.damping); })
      .def_property_readonly("stiffness",
                             [](const ControllerParameters& p) { return toNumpy(p.hic.stiffness); })
      .def_property_readonly(
          "constraint_frame",
          [](const ControllerParameters& p) { return poseToNumpy(p.constraint_frame); })
      .def_property_readonly("distribution", [](const ControllerParameters& p) {
        return p.distribution == LoadDistribution::Weighted ? "weighted" : "moore_penrose";
      });

  bindToModelClass<CentralizedController, ControllerParameters>(
      m, "Controller",
      "The centralized controller of Fig. 3-4: Controller(model, parameters) or "
      "Controller(scenario) with the scenario file's controller section.",
      py::arg("parameters"))
      .def(py::init([](const Scenario& s) {
             return new Controller(s.model, sim::readClosedLoopScenario(s.scenario).controller);
           }),
           py::arg("scenario"))
      .def_property_readonly("parameters", [](const Controller& c) { return c.value.parameters(); })
      .def_property_readonly("period", [](const Controller& c) { return c.value.period(); })
      .def(
          "reset", [](Controller& c) { c.value.reset(); },
          "Forget the target state: the next step starts it at the measured state.")
      .def(
          "step",
          [](Controller& c, double t, const ObjectState& measured, py::handle tool_wrench,
             const ToolReference& reference) {
            const Vec6 h_e = toFixedVector<6>(tool_wrench, "tool_wrench");
            return outputToDict(c.value.step(finiteTime(t, "t"), measured, h_e, reference));
          },
          py::arg("t"), py::arg("measured"), py::arg("tool_wrench"), py::arg("reference"),
          "One control step at t_k with the measured object state and h_e (6, world, about the "
          "tool point): the output held until the next step, as a dict (object_wrench_target "
          "h_o^t of Eq. 22, arm_wrenches h_i^d (N, 6) of Eq. 23, object_target of Eq. 24, ...).")
      .def(
          "output", [](const Controller& c) { return outputToDict(c.value.output()); },
          "The last step's output (dict).")
      .def(
          "desired_at",
          [](const Controller& c, double t) {
            Motion motion;
            c.value.desiredAt(finiteTime(t, "t"), motion);
            return motion;
          },
          py::arg("t"), "The desired object motion at t in the current period (Motion).")
      .def(
          "input_at",
          [](const Controller& c, double t, const CooperativeInput* input) {
            CooperativeInput in = input ? *input : CooperativeInput(c.model->numArms());
            requireInputFor(*c.model, in);
            c.value.fillInput(finiteTime(t, "t"), in);
            return in;
          },
          py::arg("t"), py::arg("input") = py::none(),
          "The plants' input at t: a copy of `input` (default zero) with the desired motion and "
          "h_i^d of the controller filled in.");
}

}  // namespace coop::python
