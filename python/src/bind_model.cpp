// model/ in Python: the state and input types, Model and Data, every algorithm of the reduced
// model (Eq. 13-21, 27, 38), the grasp matrix and its pseudo-inverses (Eq. 11-12, 23) and the
// batch forward acceleration. Each algorithm runs what it needs first (the C++ functions
// expect their prerequisites to have run), so a Python call never reads stale data.
#include <pybind11/stl.h>

#include <Eigen/Cholesky>
#include <sstream>

#include "arrays.hpp"
#include "bindings.hpp"
#include "coop/model/grasp.hpp"

namespace coop::python {

void requireDataOf(const CooperativeModel& model, const Data& data) {
  if (data.model.get() != &model)
    throw py::value_error(
        "data: was constructed for another model (use coop.Data(model) with this model)");
}

void requireInputFor(const CooperativeModel& model, const CooperativeInput& input,
                     const std::string& name) {
  const std::size_t n = static_cast<std::size_t>(model.numArms());
  if (input.arm_wrenches.size() != n || input.arm_disturbances.size() != n)
    throw py::value_error(name + ": sized for " + std::to_string(input.arm_wrenches.size()) +
                          " arms, the model has " + std::to_string(n));
}

namespace {

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Vec13 = Eigen::Matrix<double, 13, 1>;

const CooperativeInput& inputOr(const CooperativeModel& model, Data& data,
                                const CooperativeInput* input) {
  requireDataOf(model, data);
  if (!input) return data.zero_input;
  requireInputFor(model, *input);
  return *input;
}

/// The object state from [p (3), q (4, w first), v (3), w (3)] (13); `name` for messages.
ObjectState stateFromArray(const double* x, const std::string& name) {
  for (int j = 0; j < 13; ++j)
    if (!std::isfinite(x[j]))
      throw py::value_error(name + ": not finite (column " + std::to_string(j) + ")");
  ObjectState state;
  state.pose = poseFromArray(Eigen::Map<const Vec7>(x), name);
  state.twist = Eigen::Map<const Vec6>(x + 7);
  return state;
}

Vec13 stateToArray(const ObjectState& s) {
  Vec13 x;
  x << s.pose.p, quatToWxyz(s.pose.q), s.twist;
  return x;
}

void setArmWrenches(std::vector<SpatialForce>& target, py::handle value, const std::string& name) {
  const std::vector<Vec6> list = toVec6List(value, name, static_cast<int>(target.size()));
  target.assign(list.begin(), list.end());
}

py::dict armDataDict(const ArmData& a) {
  py::dict d;
  d["p_oi"] = toNumpy(a.p_oi);
  d["p_oi_desired"] = toNumpy(a.p_oi_desired);
  d["J_W"] = toNumpy(a.J_W);
  d["actual"] = motionToDict(a.actual);
  d["desired"] = motionToDict(a.desired);
  d["spring_wrench"] = toNumpy(a.spring_wrench);
  d["impedance_force"] = toNumpy(a.impedance_force);
  d["velocity_bias"] = toNumpy(a.velocity_bias);
  d["gyroscopic"] = toNumpy(a.gyroscopic);
  d["grasp_wrench"] = toNumpy(a.grasp_wrench);
  return d;
}

py::dict inputWrenchesDict(const CooperativeData& d) {
  py::dict w;
  w["h_xd"] = toNumpy(d.h_xd);
  w["h_r"] = toNumpy(d.h_r);
  w["h_od"] = toNumpy(d.h_od);
  w["h_x_tilde"] = toNumpy(d.h_x_tilde);
  w["h_g"] = toNumpy(d.h_g);
  w["tool_wrench_on_com"] = toNumpy(d.tool_wrench_on_com);
  return w;
}

std::vector<Vec6> graspWrenches(const CooperativeData& d) {
  std::vector<Vec6> h;
  for (const ArmData& arm : d.arms) h.push_back(arm.grasp_wrench);
  return h;
}

template <class Member>
std::vector<Vec3> armPoints(const CooperativeData& d, Member member) {
  std::vector<Vec3> p;
  for (const ArmData& arm : d.arms) p.push_back(arm.*member);
  return p;
}

/// The state and a 6N wrench stack argument for the grasp functions.
VecX toStack(py::handle value, const std::string& name, std::size_t num_points) {
  return toVector(value, name, static_cast<Eigen::Index>(6 * num_points));
}

/// Eq. 13 solved for every row of an (n, 13) state array with one input.
py::array_t<double> forwardAccelerationBatch(const CooperativeModel& model, py::handle states,
                                             const CooperativeInput* input, bool matrix_free) {
  const auto array = toDoubleArray(states, "states", false);
  requireShape(array, {-1, 13}, "states");
  const CooperativeInput zero(model.numArms());
  if (input) requireInputFor(model, *input);
  const CooperativeInput& in = input ? *input : zero;
  const py::ssize_t n = array.shape(0);
  // Validated (and the quaternions normalized) into a copy first, so that the loop below
  // runs without the interpreter and cannot fail half-way.
  std::vector<ObjectState> rows(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i)
    rows[i] = stateFromArray(array.data() + 13 * i, "states[" + std::to_string(i) + "]");
  py::array_t<double> out({n, static_cast<py::ssize_t>(6)});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    CooperativeData data(model);
    for (py::ssize_t i = 0; i < n; ++i) {
      const Vec6& a = matrix_free ? forwardAccelerationMatrixFree(model, data, rows[i], in)
                                  : forwardAcceleration(model, data, rows[i], in);
      Eigen::Map<Vec6>(o + 6 * i) = a;
    }
  }
  return out;
}

}  // namespace

void bindModel(py::module_& m) {
  // ---- state and input types ----
  py::class_<ObjectState>(m, "ObjectState",
                          "Object state: pose of the COM frame {O} in {W} [p (3), q (4, w "
                          "first)] and twist [v; w] (6, world).")
      .def(py::init([](py::object pose, py::object twist) {
             ObjectState s;
             if (!pose.is_none()) s.pose = toPose(pose, "pose");
             if (!twist.is_none()) s.twist = toFixedVector<6>(twist, "twist");
             return s;
           }),
           py::arg("pose") = py::none(), py::arg("twist") = py::none())
      .def_static(
          "from_array",
          [](py::handle x) {
            const auto a = toDoubleArray(x, "x", false);
            requireShape(a, {13}, "x");
            return stateFromArray(a.data(), "x");
          },
          py::arg("x"), "From [p (3), q (4, w first), v (3), w (3)] (13).")
      .def(
          "to_array", [](const ObjectState& s) { return toNumpy(stateToArray(s)); },
          "[p (3), q (4, w first), v (3), w (3)] (13), the row of forward_acceleration_batch.")
      .def_property(
          "pose", [](const ObjectState& s) { return poseToNumpy(s.pose); },
          [](ObjectState& s, py::handle v) { s.pose = toPose(v, "pose"); })
      .def_property(
          "position", [](const ObjectState& s) { return toNumpy(s.pose.p); },
          [](ObjectState& s, py::handle v) { s.pose.p = toFixedVector<3>(v, "position"); })
      .def_property(
          "orientation", [](const ObjectState& s) { return toNumpy(quatToWxyz(s.pose.q)); },
          [](ObjectState& s, py::handle v) {
            s.pose.q = toQuaternion(toFixedVector<4>(v, "orientation"), "orientation");
          })
      .def_property(
          "twist", [](const ObjectState& s) { return toNumpy(s.twist); },
          [](ObjectState& s, py::handle v) { s.twist = toFixedVector<6>(v, "twist"); })
      .def("__repr__", [](const ObjectState& s) {
        std::ostringstream out;
        out << "ObjectState(x=[" << stateToArray(s).transpose() << "])";
        return out.str();
      });

  py::class_<Motion>(m, "Motion",
                     "Motion of a frame: pose [p, q (w first)] (7), twist [v; w] (6) and "
                     "acceleration [a; alpha] (6), world.")
      .def(py::init([](py::object pose, py::object twist, py::object acceleration) {
             Motion motion;
             if (!pose.is_none()) motion.pose = toPose(pose, "pose");
             if (!twist.is_none()) motion.twist = toFixedVector<6>(twist, "twist");
             if (!acceleration.is_none())
               motion.acceleration = toFixedVector<6>(acceleration, "acceleration");
             return motion;
           }),
           py::arg("pose") = py::none(), py::arg("twist") = py::none(),
           py::arg("acceleration") = py::none())
      .def_property(
          "pose", [](const Motion& s) { return poseToNumpy(s.pose); },
          [](Motion& s, py::handle v) { s.pose = toPose(v, "pose"); })
      .def_property(
          "twist", [](const Motion& s) { return toNumpy(s.twist); },
          [](Motion& s, py::handle v) { s.twist = toFixedVector<6>(v, "twist"); })
      .def_property(
          "acceleration", [](const Motion& s) { return toNumpy(s.acceleration); },
          [](Motion& s, py::handle v) { s.acceleration = toFixedVector<6>(v, "acceleration"); });

  py::class_<CooperativeInput>(
      m, "CooperativeInput",
      "Inputs of Eq. 13, sized for N arms: desired object motion (Motion), h_i^d (N, 6; world, "
      "about grasp point i), h_e (6; the tool on the environment, about the tool point), "
      "h~_o (6, about the COM), h~_i (N, 6). Properties return copies: assign to change.")
      .def(py::init([](int num_arms, py::object desired, py::object arm_wrenches,
                       py::object tool_wrench, py::object object_disturbance,
                       py::object arm_disturbances) {
             if (num_arms < 1) throw py::value_error("num_arms: must be at least 1");
             CooperativeInput in(num_arms);
             if (!desired.is_none()) {
               if (!py::isinstance<Motion>(desired))
                 throw py::type_error("desired: expected a coop.Motion");
               in.desired = desired.cast<Motion>();
             }
             if (!arm_wrenches.is_none())
               setArmWrenches(in.arm_wrenches, arm_wrenches, "arm_wrenches");
             if (!tool_wrench.is_none())
               in.tool_wrench = toFixedVector<6>(tool_wrench, "tool_wrench");
             if (!object_disturbance.is_none())
               in.object_disturbance = toFixedVector<6>(object_disturbance, "object_disturbance");
             if (!arm_disturbances.is_none())
               setArmWrenches(in.arm_disturbances, arm_disturbances, "arm_disturbances");
             return in;
           }),
           py::arg("num_arms"), py::arg("desired") = py::none(),
           py::arg("arm_wrenches") = py::none(), py::arg("tool_wrench") = py::none(),
           py::arg("object_disturbance") = py::none(), py::arg("arm_disturbances") = py::none())
      .def_property_readonly("num_arms",
                             [](const CooperativeInput& in) { return in.arm_wrenches.size(); })
      .def_property(
          "desired", [](const CooperativeInput& in) { return in.desired; },
          [](CooperativeInput& in, const Motion& motion) { in.desired = motion; })
      .def_property(
          "arm_wrenches", [](const CooperativeInput& in) { return toNumpy(in.arm_wrenches, 6); },
          [](CooperativeInput& in, py::handle v) {
            setArmWrenches(in.arm_wrenches, v, "arm_wrenches");
          })
      .def_property(
          "tool_wrench", [](const CooperativeInput& in) { return toNumpy(in.tool_wrench); },
          [](CooperativeInput& in, py::handle v) {
            in.tool_wrench = toFixedVector<6>(v, "tool_wrench");
          })
      .def_property(
          "object_disturbance",
          [](const CooperativeInput& in) { return toNumpy(in.object_disturbance); },
          [](CooperativeInput& in, py::handle v) {
            in.object_disturbance = toFixedVector<6>(v, "object_disturbance");
          })
      .def_property(
          "arm_disturbances",
          [](const CooperativeInput& in) { return toNumpy(in.arm_disturbances, 6); },
          [](CooperativeInput& in, py::handle v) {
            setArmWrenches(in.arm_disturbances, v, "arm_disturbances");
          });

  // ---- parameters, Model, Data ----
  py::class_<ArmParameters>(
      m, "ArmParameters",
      "Arm i (Eq. 7): grasp ^O x_i [p, q (w first)] (7) in {O}; impedance mass m_i, inertia "
      "J_i (in {X_i}), damping, stiffness, rot_damping, rot_stiffness (world). Matrices: a "
      "number (s I), 3 numbers (diagonal) or 3 x 3.")
      .def(py::init([](const std::string& name, py::object grasp, double mass, py::object inertia,
                       py::object damping, py::object stiffness, py::object rot_damping,
                       py::object rot_stiffness) {
             ArmParameters a;
             a.name = name;
             if (!grasp.is_none()) a.grasp = toPose(grasp, "grasp");
             a.mass = mass;
             a.inertia = toMatrix3(inertia, "inertia");
             a.damping = toMatrix3(damping, "damping");
             a.stiffness = toMatrix3(stiffness, "stiffness");
             a.rot_damping = toMatrix3(rot_damping, "rot_damping");
             a.rot_stiffness = toMatrix3(rot_stiffness, "rot_stiffness");
             return a;
           }),
           py::arg("name") = "", py::arg("grasp") = py::none(), py::arg("mass") = 1.0,
           py::arg("inertia") = 1.0, py::arg("damping") = 0.0, py::arg("stiffness") = 0.0,
           py::arg("rot_damping") = 0.0, py::arg("rot_stiffness") = 0.0)
      .def_readonly("name", &ArmParameters::name)
      .def_property_readonly("grasp", [](const ArmParameters& a) { return poseToNumpy(a.grasp); })
      .def_readonly("mass", &ArmParameters::mass)
      .def_property_readonly("inertia", [](const ArmParameters& a) { return toNumpy(a.inertia); })
      .def_property_readonly("damping", [](const ArmParameters& a) { return toNumpy(a.damping); })
      .def_property_readonly("stiffness",
                             [](const ArmParameters& a) { return toNumpy(a.stiffness); })
      .def_property_readonly("rot_damping",
                             [](const ArmParameters& a) { return toNumpy(a.rot_damping); })
      .def_property_readonly("rot_stiffness",
                             [](const ArmParameters& a) { return toNumpy(a.rot_stiffness); });

  py::class_<ObjectParameters>(m, "ObjectParameters",
                               "The object: mass m_o, inertia J_o about the COM in {O} (number, "
                               "3 numbers or 3 x 3), tool frame ^O x_t [p, q (w first)] (7).")
      .def(py::init([](double mass, py::object inertia, py::object tool) {
             ObjectParameters o;
             o.mass = mass;
             o.inertia = toMatrix3(inertia, "inertia");
             if (!tool.is_none()) o.tool = toPose(tool, "tool");
             return o;
           }),
           py::arg("mass") = 1.0, py::arg("inertia") = 1.0, py::arg("tool") = py::none())
      .def_readonly("mass", &ObjectParameters::mass)
      .def_property_readonly("inertia",
                             [](const ObjectParameters& o) { return toNumpy(o.inertia); })
      .def_property_readonly("tool", [](const ObjectParameters& o) { return poseToNumpy(o.tool); });

  py::class_<CooperativeModel, std::shared_ptr<CooperativeModel>>(
      m, "Model",
      "The cooperative system's parameters (immutable), validated: coop.Model(object, arms, "
      "gravity) or coop.load_scenario(path).model.")
      .def(py::init([](const ObjectParameters& object, const std::vector<ArmParameters>& arms,
                       py::object gravity) {
             const Vec3 g = gravity.is_none() ? Vec3(0.0, 0.0, -9.81)
                                              : Vec3(toFixedVector<3>(gravity, "gravity"));
             return std::make_shared<CooperativeModel>(makeCooperativeModel(object, arms, g));
           }),
           py::arg("object"), py::arg("arms"), py::arg("gravity") = py::none())
      .def_property_readonly("num_arms", &CooperativeModel::numArms)
      .def_property_readonly("gravity",
                             [](const CooperativeModel& model) { return toNumpy(model.gravity); })
      .def_readonly("object", &CooperativeModel::object)
      .def_readonly("arms", &CooperativeModel::arms);

  py::class_<Data>(
      m, "Data",
      "Workspace and results of the reduced model for one Model (coop.Data(model)). The "
      "algorithms fill it; its properties are copies of the last results.")
      .def(py::init<std::shared_ptr<const CooperativeModel>>(), py::arg("model").none(false))
      .def_property_readonly("H", [](const Data& d) { return toNumpy(d.value.H); })
      .def_property_readonly("C", [](const Data& d) { return toNumpy(d.value.C); })
      .def_property_readonly("C_as_printed",
                             [](const Data& d) { return toNumpy(d.value.C_as_printed); })
      .def_property_readonly("D", [](const Data& d) { return toNumpy(d.value.D); })
      .def_property_readonly("K", [](const Data& d) { return toNumpy(d.value.K); })
      .def_property_readonly("h_xd", [](const Data& d) { return toNumpy(d.value.h_xd); })
      .def_property_readonly("h_r", [](const Data& d) { return toNumpy(d.value.h_r); })
      .def_property_readonly("h_od", [](const Data& d) { return toNumpy(d.value.h_od); })
      .def_property_readonly("h_x_tilde", [](const Data& d) { return toNumpy(d.value.h_x_tilde); })
      .def_property_readonly("h_g", [](const Data& d) { return toNumpy(d.value.h_g); })
      .def_property_readonly("tool_wrench_on_com",
                             [](const Data& d) { return toNumpy(d.value.tool_wrench_on_com); })
      .def_property_readonly("acceleration",
                             [](const Data& d) { return toNumpy(d.value.acceleration); })
      .def_property_readonly("storage", [](const Data& d) { return d.value.storage; })
      .def_property_readonly("pose_error",
                             [](const Data& d) { return toNumpy(d.value.pose_error); })
      .def_property_readonly("R_WO", [](const Data& d) { return toNumpy(d.value.R_WO); })
      .def_property_readonly("R_WOd", [](const Data& d) { return toNumpy(d.value.R_WOd); })
      .def_property_readonly("J_o_W", [](const Data& d) { return toNumpy(d.value.J_o_W); })
      .def_property_readonly("p_ot", [](const Data& d) { return toNumpy(d.value.p_ot); })
      .def_property_readonly("mass_moment",
                             [](const Data& d) { return toNumpy(d.value.mass_moment); })
      .def_property_readonly(
          "grasp_points",
          [](const Data& d) { return toNumpy(armPoints(d.value, &ArmData::p_oi), 3); },
          "p_oi (N, 3): grasp points relative to the COM, world (Eq. 8)")
      .def_property_readonly(
          "grasp_points_desired",
          [](const Data& d) { return toNumpy(armPoints(d.value, &ArmData::p_oi_desired), 3); })
      .def_property_readonly(
          "grasp_wrenches", [](const Data& d) { return toNumpy(graspWrenches(d.value), 6); },
          "h_i (N, 6): EE i on the object, world, about grasp point i (Eq. 38)")
      .def(
          "arm",
          [](const Data& d, int i) {
            if (i < 0 || i >= static_cast<int>(d.value.arms.size()))
              throw py::index_error("i: no arm " + std::to_string(i));
            return armDataDict(d.value.arms[static_cast<std::size_t>(i)]);
          },
          py::arg("i"), "Arm i's intermediates (Eq. 7-10, 38) as a dict.");

  // ---- algorithms ----
  using In = const CooperativeInput*;
#define COOP_ARGS py::arg("model"), py::arg("data"), py::arg("state"), py::arg("input")
#define COOP_ARGS_OPTIONAL_INPUT \
  py::arg("model"), py::arg("data"), py::arg("state"), py::arg("input") = py::none()

  m.def(
      "compute_arm_kinematics",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeArmKinematics(model, d.value, s, inputOr(model, d, in));
      },
      COOP_ARGS_OPTIONAL_INPUT,
      "R_WO, R_WO^d, p_ot, the pose error and the grasp points p_oi, p_oi^d (Eq. 8) into data.");
  m.def(
      "compute_arm_motions",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        const CooperativeInput& input = inputOr(model, d, in);
        computeArmKinematics(model, d.value, s, input);
        computeArmMotions(model, d.value, s, input);
      },
      COOP_ARGS_OPTIONAL_INPUT, "Eq. 7-10 for every arm into data (see Data.arm(i)).");
  m.def(
      "compute_inertia_matrix",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeArmKinematics(model, d.value, s, inputOr(model, d, in));
        computeInertiaMatrix(model, d.value);
        return toNumpy(d.value.H);
      },
      COOP_ARGS_OPTIONAL_INPUT, "H (6 x 6) of Eq. 14.");
  m.def(
      "compute_coriolis_matrix",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeArmKinematics(model, d.value, s, inputOr(model, d, in));
        computeInertiaMatrix(model, d.value);
        computeCoriolisMatrix(model, d.value, s);
        return toNumpy(d.value.C);
      },
      COOP_ARGS_OPTIONAL_INPUT,
      "The Christoffel-consistent C (6 x 6): Eq. 15 corrected, with the gyroscopic terms.");
  m.def(
      "compute_coriolis_matrix_as_printed",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeArmKinematics(model, d.value, s, inputOr(model, d, in));
        computeCoriolisMatrixAsPrinted(model, d.value, s);
        return toNumpy(d.value.C_as_printed);
      },
      COOP_ARGS_OPTIONAL_INPUT, "C (6 x 6) of Eq. 15 as printed (coop eval's C_paper).");
  m.def(
      "compute_damping_matrix",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeArmKinematics(model, d.value, s, inputOr(model, d, in));
        computeDampingMatrix(model, d.value);
        return toNumpy(d.value.D);
      },
      COOP_ARGS_OPTIONAL_INPUT, "D (6 x 6) of Eq. 16.");
  m.def(
      "compute_stiffness_matrix",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeArmKinematics(model, d.value, s, inputOr(model, d, in));
        computeStiffnessMatrix(model, d.value);
        return toNumpy(d.value.K);
      },
      COOP_ARGS_OPTIONAL_INPUT, "K (6 x 6) of Eq. 17 (not symmetric).");
  m.def(
      "compute_input_wrenches",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        const CooperativeInput& input = inputOr(model, d, in);
        computeArmKinematics(model, d.value, s, input);
        computeInputWrenches(model, d.value, s, input);
        return inputWrenchesDict(d.value);
      },
      COOP_ARGS,
      "Eq. 18-21, h_g and J_e^T h_e as a dict of 6-vectors: h_xd, h_r, h_od, h_x_tilde, h_g, "
      "tool_wrench_on_com.");
  m.def(
      "compute_reduced_model",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeReducedModel(model, d.value, s, inputOr(model, d, in));
      },
      COOP_ARGS, "Every term of Eq. 13 and the arms' motions into data (not C_as_printed).");
  m.def(
      "forward_acceleration",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        return toNumpy(forwardAcceleration(model, d.value, s, inputOr(model, d, in)));
      },
      COOP_ARGS, "Eq. 13 solved for xdd_o = [a_COM; alpha] (6, world), with H, C, D, K formed.");
  m.def(
      "forward_acceleration_matrix_free",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        return toNumpy(forwardAccelerationMatrixFree(model, d.value, s, inputOr(model, d, in)));
      },
      COOP_ARGS, "Eq. 13 solved for xdd_o without forming H, C, D, K (the reduced plant's).");
  m.def(
      "forward_dynamics",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        const Vec6 a = forwardDynamics(model, d.value, s, inputOr(model, d, in));
        return py::make_tuple(toNumpy(a), toNumpy(graspWrenches(d.value), 6));
      },
      COOP_ARGS,
      "Eq. 13 and Eq. 38: (xdd_o (6), grasp wrenches h_i (N, 6), world, about grasp point i).");
  m.def(
      "compute_grasp_wrenches",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in,
         py::handle acceleration) {
        const Vec6 a = toFixedVector<6>(acceleration, "acceleration");
        computeReducedModel(model, d.value, s, inputOr(model, d, in));
        computeGraspWrenches(model, d.value, s, a);
        return toNumpy(graspWrenches(d.value), 6);
      },
      COOP_ARGS, py::arg("acceleration"),
      "Grasp wrenches h_i (N, 6) of Eq. 38 for a given object acceleration (6).");
  m.def(
      "compute_storage_function",
      [](const CooperativeModel& model, Data& d, const ObjectState& s, In in) {
        computeReducedModel(model, d.value, s, inputOr(model, d, in));
        return computeStorageFunction(model, d.value, s);
      },
      COOP_ARGS, "V of Eq. 27 (as printed).");
#undef COOP_ARGS
#undef COOP_ARGS_OPTIONAL_INPUT

  m.def(
      "forward_acceleration_batch",
      [](const CooperativeModel& model, py::handle states, In input, bool matrix_free) {
        return forwardAccelerationBatch(model, states, input, matrix_free);
      },
      py::arg("model"), py::arg("states"), py::arg("input") = py::none(),
      py::arg("matrix_free") = false,
      "Eq. 13 for every row [p (3), q (4, w first), v (3), w (3)] of an (n, 13) array with one "
      "input (default: zero): an (n, 6) array of xdd_o. The loop runs in C++ without the GIL.");

  m.def(
      "tool_jacobian",
      [](py::handle p) { return toNumpy(toolJacobian(toFixedVector<3>(p, "p_ot"))); },
      py::arg("p_ot"), "J_e (6 x 6) of Eq. 6 in the form that holds: [I, -S(p_ot); 0, I].");
  m.def(
      "tool_jacobian_as_printed",
      [](py::handle p) { return toNumpy(toolJacobianAsPrinted(toFixedVector<3>(p, "p_ot"))); },
      py::arg("p_ot"), "J_e exactly as printed in Eq. 6: [I, +S(p_ot); 0, I].");

  // ---- grasp matrix (Eq. 11-12) and its pseudo-inverses (Eq. 23) ----
  m.def(
      "grasp_matrix", [](py::handle p) { return toNumpy(graspMatrix(toVec3List(p, "p_oi"))); },
      py::arg("p_oi"),
      "G = [G_1 ... G_N] (6 x 6N) of Eq. 12 for grasp points p_oi (N, 3; world, relative to "
      "the COM, e.g. Data.grasp_points).");
  m.def(
      "apply_grasp_matrix",
      [](py::handle p, py::handle h) {
        const std::vector<Vec3> points = toVec3List(p, "p_oi");
        return toNumpy(applyGraspMatrix(points, toStack(h, "h", points.size())));
      },
      py::arg("p_oi"), py::arg("h"), "h_o = G h (6) of Eq. 11 for stacked wrenches h (6N).");
  m.def(
      "grasp_pseudo_inverse",
      [](py::handle p) { return toNumpy(graspPseudoInverse(toVec3List(p, "p_oi"))); },
      py::arg("p_oi"), "G^+ = G^T (G G^T)^-1 (6N x 6).");
  m.def(
      "apply_grasp_pseudo_inverse",
      [](py::handle p, py::handle h_o) {
        const std::vector<Vec3> points = toVec3List(p, "p_oi");
        VecX h(6 * points.size());
        applyGraspPseudoInverse(points, toFixedVector<6>(h_o, "h_o"), h);
        return toNumpy(h);
      },
      py::arg("p_oi"), py::arg("h_o"), "h = G^+ h_o (6N) of Eq. 23 (Moore-Penrose).");
  m.def(
      "apply_weighted_grasp_pseudo_inverse",
      [](py::handle p, py::handle weights, py::handle h_o) {
        const std::vector<Vec3> points = toVec3List(p, "p_oi");
        const auto w = toDoubleArray(weights, "weights");
        requireShape(w, {static_cast<py::ssize_t>(points.size()), 6, 6}, "weights");
        std::vector<Mat6> W(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) {
          W[i] = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(w.data() + 36 * i);
          if ((W[i] - W[i].transpose()).cwiseAbs().maxCoeff() > 1e-12 * W[i].norm() ||
              Eigen::LLT<Mat6>(W[i]).info() != Eigen::Success)
            throw py::value_error("weights[" + std::to_string(i) +
                                  "]: must be symmetric positive definite");
        }
        VecX h(6 * points.size());
        applyWeightedGraspPseudoInverse(points, W, toFixedVector<6>(h_o, "h_o"), h);
        return toNumpy(h);
      },
      py::arg("p_oi"), py::arg("weights"), py::arg("h_o"),
      "h = W^-1 G^T (G W^-1 G^T)^-1 h_o (6N) for SPD blocks W_i (N, 6, 6) (Eq. 23, weighted).");
  m.def(
      "internal_wrench_projector",
      [](py::handle p) { return toNumpy(internalWrenchProjector(toVec3List(p, "p_oi"))); },
      py::arg("p_oi"), "I - G^+ G (6N x 6N): the internal-wrench projector.");
  m.def(
      "apply_internal_wrench_projector",
      [](py::handle p, py::handle h) {
        const std::vector<Vec3> points = toVec3List(p, "p_oi");
        VecX internal(6 * points.size());
        applyInternalWrenchProjector(points, toStack(h, "h", points.size()), internal);
        return toNumpy(internal);
      },
      py::arg("p_oi"), py::arg("h"), "(I - G^+ G) h (6N): the internal part of stacked h.");
}

}  // namespace coop::python
