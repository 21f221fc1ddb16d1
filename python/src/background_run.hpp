// Long library calls (process, study_run) on a thread of their own, while the calling (Python)
// thread hands their progress to a callback and watches for Ctrl-C — the GIL released all the
// while, so a notebook stays responsive and KeyboardInterrupt ends the run as it ends on the
// command line: the outputs written, the summary saying where it stopped.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <pybind11/pybind11.h>

namespace a4d::python {

// Told how far the work is: a stage, done of total.
using ProgressReport = std::function<void(const std::string& stage, std::uint64_t done, std::uint64_t total)>;

// Runs work(stop, report) on a worker thread; `progress` (None, or a callable(stage, done, total))
// gets the reports on the calling thread. Ctrl-C or the callback's own exception sets `stop`;
// once the work has ended, its exception is rethrown, then the callback's, then
// KeyboardInterrupt.
void run_in_background(const std::function<void(const std::atomic<bool>& stop, const ProgressReport& report)>& work,
                       const pybind11::object& progress);

}  // namespace a4d::python
