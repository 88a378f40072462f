// The C++ side of the call-overhead benchmark (`syncseg bench python`, data/python/
// bench_call_overhead.py): the calls the module wraps, timed in C++, so the script can set
// the Python call's time against them.

#include <chrono>
#include <vector>

#include "common.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/windows.hpp"

namespace syncseg::python {

void register_bench(py::module_& m) {
  using Clock = std::chrono::steady_clock;
  m.def(
      "_bench_find_windows",
      [](int repeats, double eps, double H, double f) {
        ps::OrbitParams p;
        p.restitution = eps, p.room = H, p.frequency = f;
        std::vector<double> seconds;
        py::gil_scoped_release release;
        for (int k = 0; k < repeats; ++k) {
          const auto t0 = Clock::now();
          const auto report = ps::find_windows(p);
          seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
          if (!report.stable) seconds.back() = -1.0;  // no window: not the call the bench means
        }
        return seconds;
      },
      py::arg("repeats"), py::arg("eps"), py::arg("H"), py::arg("f"),
      "seconds of each of `repeats` ps::find_windows calls (the C++ call under window(attractor=False))");
  m.def(
      "_bench_closed_forms",
      [](int repeats, int batch, double eps, double H) {
        std::vector<double> seconds;
        volatile double sink = 0.0;  // keeps the calls from being optimised away
        for (int k = 0; k < repeats; ++k) {
          const auto t0 = Clock::now();
          for (int j = 0; j < batch; ++j) sink = sink + ps::closed_form_window(eps, H).gamma_min;
          seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / batch);
        }
        return seconds;
      },
      py::arg("repeats"), py::arg("batch"), py::arg("eps"), py::arg("H"),
      "seconds per ps::closed_form_window call, each of `repeats` the mean over `batch` calls");
}

}  // namespace syncseg::python
