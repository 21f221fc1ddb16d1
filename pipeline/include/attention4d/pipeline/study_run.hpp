// `a4d study run`: every recording of a study through `a4d process`, one after another, into
// OUT/recordings/PARTICIPANT/RECORDING/, then each joint recording's second pass into
// OUT/joint/ID/ (joint_recording.hpp), then the group outputs (study_aggregate.hpp).
// A recording finished before with the same inputs and settings is not done again; one that
// stopped part-way (a kill, Ctrl-C, an error) continues with --resume's machinery; one that fails
// does not stop the others.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "attention4d/pipeline/joint_recording.hpp"
#include "attention4d/pipeline/study_file.hpp"

namespace a4d {

struct StudyRunOptions {
    std::string out;
    std::string only;        // select_recordings(): "" every recording
    bool force = false;      // redo finished recordings too
    bool aggregate = true;   // the group outputs at the end (never with `only`: that is one job of many)
    bool quiet = false;
    const std::atomic<bool>* stop = nullptr;  // set (Ctrl-C): the current recording ends as interrupted, no other starts
};

struct StudyJobResult {
    const StudyRecording* recording = nullptr;
    // "finished", "unchanged" (finished before with the same inputs and settings), "failed",
    // "interrupted", "not_run" (the study was stopped before it)
    std::string state;
    std::string error;
    bool resumed = false;  // continued a run that had stopped part-way
};

struct StudyRunResult {
    std::vector<StudyJobResult> jobs;
    std::vector<JointRunResult> joint;  // the joint recordings' second passes (a whole study's run only)
    bool interrupted = false;
    std::size_t failed = 0;
    bool aggregated = false;
};

// `a4d study`'s exit codes beyond a4d process's (docs/cli.md).
enum StudyExit : int { exit_recordings_failed = 4 };

// Throws a4d::Error only for what stops the whole study (the output folder cannot be written);
// a recording's failure is in its result and its study_job.json.
StudyRunResult run_study(const Study& study, const StudyRunOptions& options);

}  // namespace a4d
