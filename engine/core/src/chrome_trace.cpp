#include "attention4d/core/chrome_trace.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"

namespace a4d {

ChromeTrace::ChromeTrace() : origin_(std::chrono::steady_clock::now()) {}

double ChromeTrace::now_us() const {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - origin_).count();
}

std::uint32_t ChromeTrace::intern(const std::string& name) {
    const auto [it, inserted] = name_ids_.emplace(name, static_cast<std::uint32_t>(names_.size()));
    if (inserted) names_.push_back(name);
    return it->second;
}

void ChromeTrace::add(const std::string& name, const std::string& track, double start_us, double duration_us) {
    std::lock_guard lock(mutex_);
    events_.push_back({intern(name), intern(track), start_us, duration_us});
}

void ChromeTrace::add_gpu(const std::vector<GpuStageTime>& stages, double submit_us) {
    for (const auto& stage : stages) add(stage.name, "gpu", submit_us + stage.start_ms * 1000.0, stage.duration_ms * 1000.0);
}

void ChromeTrace::write(std::ostream& out) const {
    std::lock_guard lock(mutex_);
    // Names through nlohmann (escaped once each); times in microseconds to the nanosecond.
    std::vector<std::string> quoted(names_.size());
    for (std::size_t i = 0; i < names_.size(); ++i) quoted[i] = nlohmann::json(names_[i]).dump();
    std::vector<int> track_ids(names_.size(), 0);
    int tracks = 0;
    const auto number = [](double microseconds) {
        if (!std::isfinite(microseconds)) return std::string("null");  // as JSON has it
        char text[32];
        std::snprintf(text, sizeof text, "%.3f", microseconds);
        return std::string(text);
    };
    out << "{\"displayTimeUnit\": \"ms\", \"traceEvents\": [";
    bool first = true;
    const auto next = [&] {
        out << (first ? "\n" : ",\n");
        first = false;
    };
    for (const Event& e : events_) {
        int& tid = track_ids[e.track];
        if (tid == 0) {
            tid = ++tracks;
            next();
            out << "{\"name\": \"thread_name\", \"ph\": \"M\", \"pid\": 1, \"tid\": " << tid << ", \"args\": {\"name\": " << quoted[e.track]
                << "}}";
        }
        next();
        out << "{\"name\": " << quoted[e.name] << ", \"ph\": \"X\", \"ts\": " << number(e.start_us) << ", \"dur\": " << number(e.duration_us)
            << ", \"pid\": 1, \"tid\": " << tid << "}";
    }
    out << "\n]}\n";
}

void ChromeTrace::write(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot open the trace file for writing");
    write(out);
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
