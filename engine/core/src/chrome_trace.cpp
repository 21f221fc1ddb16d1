#include "attention4d/core/chrome_trace.hpp"

#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"

namespace a4d {

ChromeTrace::ChromeTrace() : origin_(std::chrono::steady_clock::now()) {}

double ChromeTrace::now_us() const {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - origin_).count();
}

void ChromeTrace::add(const std::string& name, const std::string& track, double start_us, double duration_us) {
    std::lock_guard lock(mutex_);
    events_.push_back({name, track, start_us, duration_us});
}

void ChromeTrace::add_gpu(const std::vector<GpuStageTime>& stages, double submit_us) {
    for (const auto& stage : stages) add(stage.name, "gpu", submit_us + stage.start_ms * 1000.0, stage.duration_ms * 1000.0);
}

std::string ChromeTrace::json() const {
    std::lock_guard lock(mutex_);
    nlohmann::json events = nlohmann::json::array();
    std::map<std::string, int> track_ids;
    for (const auto& e : events_) {
        auto [it, inserted] = track_ids.emplace(e.track, static_cast<int>(track_ids.size()) + 1);
        if (inserted) {
            events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", it->second},
                              {"args", {{"name", e.track}}}});
        }
        events.push_back({{"name", e.name}, {"ph", "X"}, {"ts", e.start_us}, {"dur", e.duration_us}, {"pid", 1},
                          {"tid", it->second}});
    }
    return nlohmann::json{{"traceEvents", events}, {"displayTimeUnit", "ms"}}.dump(1);
}

void ChromeTrace::write(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot open the trace file for writing");
    out << json();
    if (!out) throw Error(path + ": writing the trace failed");
}

TraceScope::TraceScope(ChromeTrace* trace, std::string name, std::string track)
    : trace_(trace), name_(std::move(name)), track_(std::move(track)) {
    if (trace_) start_us_ = trace_->now_us();
}

TraceScope::~TraceScope() {
    if (trace_) trace_->add(name_, track_, start_us_, trace_->now_us() - start_us_);
}

}  // namespace a4d
