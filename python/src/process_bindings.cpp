// process(): the pipeline run in-process on a thread of its own, while the calling (Python)
// thread hands its progress to the callback and watches for Ctrl-C — the GIL released all the
// while, so a notebook stays responsive and KeyboardInterrupt ends the run as it ends on the
// command line: the outputs written, summary.json saying where it stopped.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <pybind11/stl.h>

#include "attention4d/core/json_file.hpp"
#include "attention4d/pipeline/process_arguments.hpp"
#include "bindings.hpp"
#include "json_conversion.hpp"

namespace py = pybind11;

namespace a4d::python {

namespace {

struct Progress {
    std::string stage;
    std::uint64_t done = 0, total = 0;
};

// What the pipeline's thread and the caller's share.
struct RunChannel {
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<Progress> reports;
    bool finished = false;
    std::exception_ptr error;
};

py::object process(const std::vector<std::string>& arguments, const py::object& progress) {
    ProcessOptions options = parse_process_arguments(arguments);
    std::atomic<bool> stop{false};
    options.stop = &stop;
    RunChannel channel;
    options.on_progress = [&](const std::string& stage, std::uint64_t done, std::uint64_t total) {
        const std::lock_guard lock(channel.mutex);
        channel.reports.push_back({stage, done, total});
        channel.changed.notify_one();
    };
    std::thread worker([&] {
        std::exception_ptr error;
        try {
            run_process(options);
        } catch (...) {
            error = std::current_exception();
        }
        const std::lock_guard lock(channel.mutex);
        channel.error = error;
        channel.finished = true;
        channel.changed.notify_one();
    });
    bool interrupted = false;
    std::optional<py::error_already_set> callback_error;
    for (bool finished = false; !finished;) {
        std::deque<Progress> reports;
        {
            py::gil_scoped_release unlocked;
            std::unique_lock lock(channel.mutex);
            channel.changed.wait_for(lock, std::chrono::milliseconds(100), [&] { return channel.finished || !channel.reports.empty(); });
            reports.swap(channel.reports);
            finished = channel.finished;
        }
        if (PyErr_CheckSignals() != 0) {  // Ctrl-C (KeyboardInterrupt): stop, keep what is done
            PyErr_Clear();
            interrupted = true;
            stop = true;
        }
        if (progress.is_none() || callback_error) continue;
        for (const Progress& p : reports) {
            try {
                progress(p.stage, p.done, p.total);
            } catch (py::error_already_set& e) {  // the callback's own error ends the run, and is raised after it
                callback_error.emplace(std::move(e));
                stop = true;
                break;
            }
        }
    }
    worker.join();
    if (channel.error) std::rethrow_exception(channel.error);
    if (callback_error) throw std::move(*callback_error);
    if (interrupted) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
    }
    return to_python(read_json_file(options.out + "/summary.json", "run summary"));
}

}  // namespace

void bind_process(py::module_& m) {
    m.def("process", &process, py::arg("arguments"), py::arg("progress"),
          "Runs a4d process with these command-line arguments; returns summary.json's object.");
}

}  // namespace a4d::python
