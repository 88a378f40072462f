#pragma once
// What the Python module's files share: pybind11, numpy arrays from vectors, and the
// GIL and signal handling of long calls.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <vector>

namespace syncseg::python {

namespace py = pybind11;

/// From a C++ loop that runs without the GIL: takes it briefly and runs Python's signal
/// handlers; a pending Ctrl-C (or any handler's exception) leaves as py::error_already_set,
/// which pybind11 raises again in Python (KeyboardInterrupt). Off the main thread Python
/// runs no handlers, so this is then a no-op.
void check_signals();

/// A 1-D numpy array holding a copy of `values`.
template <class T>
py::array_t<T> to_array(const std::vector<T>& values) {
  py::array_t<T> out(py::ssize_t(values.size()));
  auto view = out.template mutable_unchecked<1>();
  for (std::size_t k = 0; k < values.size(); ++k) view(py::ssize_t(k)) = values[k];
  return out;
}

/// A rows x columns numpy array holding `values` (row-major).
template <class T>
py::array_t<T> to_array(const std::vector<T>& values, std::size_t rows, std::size_t columns) {
  py::array_t<T> out({py::ssize_t(rows), py::ssize_t(columns)});
  auto view = out.template mutable_unchecked<2>();
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c) view(py::ssize_t(r), py::ssize_t(c)) = values[r * columns + c];
  return out;
}

void register_ps(py::module_& m);
void register_bounce(py::module_& m);
void register_simulation(py::module_& m);
void register_bench(py::module_& m);

}  // namespace syncseg::python
