#include "background_run.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

namespace py = pybind11;

namespace a4d::python {

namespace {

struct Progress {
    std::string stage;
    std::uint64_t done = 0, total = 0;
};

// What the worker thread and the caller's share.
struct RunChannel {
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<Progress> reports;
    bool finished = false;
    std::exception_ptr error;
};

}  // namespace

void run_in_background(const std::function<void(const std::atomic<bool>& stop, const ProgressReport& report)>& work,
                       const py::object& progress) {
    std::atomic<bool> stop{false};
    RunChannel channel;
    const ProgressReport report = [&](const std::string& stage, std::uint64_t done, std::uint64_t total) {
        const std::lock_guard lock(channel.mutex);
        channel.reports.push_back({stage, done, total});
        channel.changed.notify_one();
    };
    std::thread worker([&] {
        std::exception_ptr error;
        try {
            work(stop, report);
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
}

}  // namespace a4d::python
