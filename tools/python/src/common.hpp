#pragma once
// What the Python module's files share: pybind11, numpy arrays from vectors, and the
// GIL and signal handling of long calls.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "syncseg/tools/scene/scene_document.hpp"

namespace syncseg::python {

namespace py = pybind11;

/// From a C++ loop that runs without the GIL: takes it briefly and runs Python's signal
/// handlers; a pending Ctrl-C (or any handler's exception) leaves as py::error_already_set,
/// which pybind11 raises again in Python (KeyboardInterrupt). Off the main thread Python
/// runs no handlers, so this is then a no-op.
void check_signals();

/// For a library call that can only be stopped by a flag (ps::unique_attractor_window's
/// `stop`): runs `work(stop)` on a worker thread while this thread, without the GIL, runs
/// Python's signal handlers every few tens of milliseconds. A Ctrl-C raises `stop`, waits
/// for `work` to return (the flag's own exception is dropped) and leaves as in
/// check_signals. The worker is needed because only this thread may run the handlers.
/// Call without the GIL.
void run_stoppable(const std::function<void(const std::atomic<bool>& stop)>& work);

/// A keyword that sets a scene key, read as the CLI reads the flag that sets it: a Number
/// (int or float, numpy's too; not bool, not str), an Integer (an int, not 1.5), a Numbers
/// list of them. Anything else is ValueError with the CLI's wording for a flag's value of the
/// wrong type (tools::not_a_scene_number), the keyword standing for the flag; set_keywords
/// then sets the key with the keyword as its origin, so the schema's messages name it too.
struct Keyword {
  enum class Type { Number, Integer, Numbers, Boolean, String };
  std::string key;
  const char* name;
  py::handle value;
  Type type = Type::Number;
};
void set_keywords(tools::SceneDocument& doc, std::initializer_list<Keyword> keywords);
/// A Number keyword's value (the ValueError above when it is not one).
double number_keyword(py::handle value, const char* name);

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
