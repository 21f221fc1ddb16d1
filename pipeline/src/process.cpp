#include "attention4d/pipeline/process.hpp"

#include <filesystem>

#include "attention4d/pipeline/map_gaze.hpp"
#include "attention4d/pipeline/run_record.hpp"
#include "attention4d/pipeline/run_scene.hpp"
#include "attention4d/pipeline/run_state.hpp"
#include "attention4d/pipeline/track_frames.hpp"
#include "attention4d/pipeline/write_outputs.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

ProcessSummary process(const ProcessOptions& o, RunState& run) {
    const std::unique_ptr<Recording> recording = open_recording(o.recording, {o.camera_file});
    RunScene scene(o.map, o.objects, &run.trace, o.wearers);
    const FrameTrack frames = track_frames(*recording, scene, o, run);
    GazeMapping gaze = map_gaze(*recording, scene, frames, o, run);
    const std::uint64_t events = copy_events(*recording, o, run);
    write_outputs(*recording, scene, frames, gaze, events, o, run);
    return run.summary;
}

}  // namespace

ProcessSummary run_process(const ProcessOptions& o) {
    if (o.initial_pose && !o.initial_pose->matrix().allFinite()) throw Error("--initial-pose is not a finite pose");
    RunState run;
    fs::create_directories(o.out);
    run.settings = run_settings(o);
    if (o.resume) check_resumable(o.out, run.settings);
    clear_outputs(o.out, o.resume);
    // Written first, so that a run killed outright (SIGKILL, power) leaves a summary saying so.
    write_summary_file(o.out, {{"state", "running"}, {"settings", run.settings}});
    try {
        return process(o, run);
    } catch (const AccountingError&) {
        throw;  // the outputs and summary.json are written: the books are what is wrong
    } catch (const std::exception& e) {
        write_failure_summary(o, run.settings, e.what(), run.at, run.summary, run.last_frame_time, run.notes);
        throw;
    }
}

}  // namespace a4d
