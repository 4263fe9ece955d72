// The extension module sges._sges: the C++ core of the Python package sges (python/sges/).
#include "common.h"
#include "sges/config.h"

PYBIND11_MODULE(_sges, m) {
  m.doc() = "The C++ core of sges: strategies, minimize, benchmark functions and policy training.";
  m.attr("__version__") = SGES_VERSION;
  m.attr("HAS_MUJOCO") = pybind11::bool_(SGES_HAS_MUJOCO != 0);
  sges::python::BindStrategies(m);
  sges::python::BindMinimize(m);
  sges::python::BindRl(m);
}
