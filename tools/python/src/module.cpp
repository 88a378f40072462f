// syncseg._syncseg: the compiled part of the `syncseg` Python package (tools/python/syncseg/).
// Errors: a parameter out of range (core::ParameterError) or bad input (tools::InputError, with
// the CLI's own wording) is ValueError; a run that could not finish (tools::RunError) is
// RuntimeError.

#include "common.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include <cstdint>

#include "syncseg/core/params.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/io/run_info.hpp"

namespace syncseg::python {

void check_signals() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

namespace {

std::string text_of(py::handle value) { return std::string(py::str(value)); }

std::int64_t integer_keyword(py::handle value, const char* name) {
  if (PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr()))
    throw tools::not_a_scene_number(name, text_of(value), true);
  return value.cast<std::int64_t>();
}

std::vector<double> numbers_keyword(py::handle value, const char* name) {
  if (PyUnicode_Check(value.ptr()) || !py::isinstance<py::iterable>(value))
    throw tools::not_a_scene_number(name, text_of(value), false);
  std::vector<double> out;
  for (py::handle item : value) out.push_back(number_keyword(item, name));
  return out;
}

}  // namespace

double number_keyword(py::handle value, const char* name) {
  if (!PyBool_Check(value.ptr()) && !PyUnicode_Check(value.ptr())) {
    const double x = PyFloat_AsDouble(value.ptr());  // float, int, numpy scalars: __float__ or __index__
    if (!(x == -1.0 && PyErr_Occurred())) return x;
    PyErr_Clear();
  }
  throw tools::not_a_scene_number(name, text_of(value), false);
}

void set_keywords(tools::SceneDocument& doc, std::initializer_list<Keyword> keywords) {
  for (const Keyword& k : keywords) {
    switch (k.type) {
      case Keyword::Type::Number: doc.set(k.key, number_keyword(k.value, k.name), k.name); break;
      case Keyword::Type::Integer: doc.set(k.key, integer_keyword(k.value, k.name), k.name); break;
      case Keyword::Type::Numbers: doc.set(k.key, numbers_keyword(k.value, k.name), k.name); break;
      case Keyword::Type::Boolean: doc.set(k.key, k.value.cast<bool>(), k.name); break;
      case Keyword::Type::String: doc.set(k.key, k.value.cast<std::string>(), k.name); break;
    }
  }
}

// Well inside the ~0.2 s a Ctrl-C should take, and no measurable load (a wake-up is microseconds).
constexpr auto kSignalPoll = std::chrono::milliseconds(20);

void run_stoppable(const std::function<void(const std::atomic<bool>& stop)>& work) {
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::thread worker([&] {
    try {
      work(stop);
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard lock(mutex);
    done = true;
    finished.notify_one();
  });
  std::optional<py::error_already_set> signal;
  {
    std::unique_lock lock(mutex);
    while (!finished.wait_for(lock, kSignalPoll, [&] { return done; })) {
      if (signal) continue;  // stopping: wait for the worker
      lock.unlock();
      try {
        check_signals();
      } catch (py::error_already_set& e) {
        signal.emplace(std::move(e));
        stop = true;
      }
      lock.lock();
    }
  }
  worker.join();
  if (signal) throw std::move(*signal);
  if (failure) std::rethrow_exception(failure);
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
