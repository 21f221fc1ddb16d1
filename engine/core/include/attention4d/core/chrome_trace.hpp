// A Chrome trace (Trace Event Format, JSON) of CPU and GPU stages; opens in Perfetto and
// chrome://tracing. CPU events are wall-clock; GPU stages are placed at the CPU time their
// submission started, on their own track. A run of hours has millions of events: each is held in
// 24 bytes (names interned) and written out one by one, never as one JSON document in memory.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace a4d {

// One GPU stage of a submission, as the engine's GpuProfiler measures it (the trace itself needs
// no Vulkan).
struct GpuStageTime {
    std::string name;
    double start_ms = 0;  // from the first timestamp of the submission
    double duration_ms = 0;
};

class ChromeTrace {
public:
    ChromeTrace();

    // Microseconds since this trace was created.
    double now_us() const;
    // A complete event ("ph": "X") on a track.
    void add(const std::string& name, const std::string& track, double start_us, double duration_us);
    // GPU stages of one submission that began (on the CPU clock) at submit_us.
    void add_gpu(const std::vector<GpuStageTime>& stages, double submit_us);

    void write(std::ostream& out) const;
    // Throws a4d::Error naming the file when it cannot be written.
    void write(const std::string& path) const;

private:
    struct Event {
        std::uint32_t name, track;  // indices into names_
        double start_us, duration_us;
    };
    std::uint32_t intern(const std::string& name);

    std::chrono::steady_clock::time_point origin_;
    mutable std::mutex mutex_;
    std::vector<std::string> names_;
    std::unordered_map<std::string, std::uint32_t> name_ids_;
    std::vector<Event> events_;
};

// Adds a CPU event spanning its own lifetime.
class TraceScope {
public:
    TraceScope(ChromeTrace* trace, std::string name, std::string track = "cpu");
    ~TraceScope();
    TraceScope(const TraceScope&) = delete;
    TraceScope& operator=(const TraceScope&) = delete;

private:
    ChromeTrace* trace_;
    std::string name_, track_;
    double start_us_ = 0;
};

}  // namespace a4d
