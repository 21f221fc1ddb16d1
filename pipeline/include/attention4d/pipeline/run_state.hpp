// What a run of the pipeline has done so far, shared by its stages and by the summary of a run
// that fails: the trace, the counts, where it is, and the warnings it will report.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "attention4d/core/chrome_trace.hpp"
#include "attention4d/pipeline/process.hpp"
#include "attention4d/pipeline/run_record.hpp"

namespace a4d {

struct RunState {
    std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
    nlohmann::json settings;         // summary.json's "settings" (run_settings)
    ChromeTrace trace;               // profile.json
    ProcessSummary summary;          // the counts so far
    RunProgress at;                  // the stage and frame it is in
    std::vector<std::string> notes;  // summary.json's "warnings"
    double last_frame_time = 0;      // the last scene frame's time (seconds, the video's clock)

    // A warning that may come many times: the `count`th of its kind is kept in the notes up to
    // the 20th and printed on stderr up to the 3rd (not with --quiet).
    void warn(const ProcessOptions& options, const std::string& message, std::uint64_t count);
    double seconds_since_start() const;
};

// Progress of a stage: on a terminal one line redrawn in place with a bar, the rate and the ETA;
// elsewhere (a log, CI) plain lines; nothing with --quiet. `last` ends the stage's line. Tells
// options.on_progress too, quiet or not.
void report_progress(const ProcessOptions& options, const char* stage, std::uint64_t done, std::uint64_t total, double elapsed_s,
                     bool last = false);

}  // namespace a4d
