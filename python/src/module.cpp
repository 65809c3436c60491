// posicast._core: the compiled half of the Python package (python/posicast/ is the other half).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "posicast/config.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "posicast's C++ core: the streaming blocks, the sampled simulation, the R-value and the CLI's subcommands";
  m.attr("__version__") = POSICAST_VERSION;
  posicast::python::bind_streams(m);
  posicast::python::bind_analysis(m);
  posicast::python::bind_moves(m);
  posicast::python::bind_commands(m);
  posicast::python::bind_resonance(m);
}
