// syncseg._syncseg: the compiled part of the `syncseg` Python package (tools/python/syncseg/).
// Errors: a parameter out of range (core::ParameterError) or bad input (tools::InputError, with
// the CLI's own wording) is ValueError; a run that could not finish (tools::RunError) is
// RuntimeError.

#include "common.hpp"

#include "syncseg/core/params.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/io/run_info.hpp"

namespace syncseg::python {

void check_signals() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

}  // namespace syncseg::python

PYBIND11_MODULE(_syncseg, m) {
  using namespace syncseg;
  namespace py = pybind11;
  m.doc() = "syncseg: phase synchronization and segregation of beads between vibrated plates (the C++ libraries).\n"
            "Units: lengths in bead diameters, time in the unit where g = 980 (seconds for 1 cm beads).";
  m.attr("__version__") = tools::program_version();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::ParameterError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const tools::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const tools::RunError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  python::register_ps(m);
  python::register_bounce(m);
  python::register_simulation(m);
  python::register_bench(m);
}
