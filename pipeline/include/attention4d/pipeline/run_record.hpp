// What `a4d process` records about a run beside its outputs, so that one stopped part-way — by an
// error, Ctrl-C or a kill — says so and can be resumed: the settings it ran with, summary.json
// written whole (a temporary file renamed over it), and the summary of a run that failed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "attention4d/pipeline/process.hpp"

namespace a4d {

// Where a run is: the stage, the frames done, whether the gaze rows are all written.
struct RunProgress {
    std::string stage = "start-up";
    std::uint64_t frames_done = 0;
    bool gaze_done = false;
};

// The options of a run, as summary.json's "settings" records them.
nlohmann::json run_settings(const ProcessOptions& options);

// --resume: throws a4d::Error naming the option when the run in `out` (its summary.json, when
// there is one) had other settings for what the frames depend on.
void check_resumable(const std::string& out, const nlohmann::json& settings);

// Removes the outputs of an earlier run in `out` (but tracking.csv when `keep_tracking`), so
// that whatever is there when a run stops is this run's.
void clear_outputs(const std::string& out, bool keep_tracking);

// out/summary.json, whole or not at all. Throws a4d::Error naming it when it cannot be written.
void write_summary_file(const std::string& out, const nlohmann::json& summary);

// The summary of a run that an error stopped: the error, the stage and frame it stopped in,
// the whole rows tracking.csv and gaze_hits.csv hold, and how to go on. Best effort (the disk
// may be what failed): a failure to write it is printed, not thrown.
void write_failure_summary(const ProcessOptions& options, const nlohmann::json& settings, const std::string& message,
                           const RunProgress& at, const ProcessSummary& summary, double last_frame_time,
                           const std::vector<std::string>& notes);

}  // namespace a4d
