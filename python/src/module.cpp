// The Python module `coop` (docs/python.md).
#include "bindings.hpp"

PYBIND11_MODULE(coop, m) {
  m.doc() =
      "coop: the reduced cooperative model (Eq. 13-21), its controller, closed loop and Simbody "
      "reference, with numpy arrays in and out. Poses are [p (3), q (4, w first)], twists "
      "[v; w], wrenches [f; tau], world components.";
  coop::python::bindIo(m);
  coop::python::bindModel(m);
  coop::python::bindControl(m);
  coop::python::bindReference(m);
  coop::python::bindSim(m);
}
