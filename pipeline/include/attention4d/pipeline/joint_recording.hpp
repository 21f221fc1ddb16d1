// A joint recording's second pass (docs/study.md#joint-recordings): once every wearer's recording
// is tracked, each wearer's gaze is mapped again with the other wearers in the world — each one
// a model whose head follows their tracked scene camera (objects/wearer_body.hpp), placed at the
// sample's time on the joint clock (joint_clocks.hpp), absent where their own tracking was lost —
// and the pair metrics are drawn from all of them (social_metrics.hpp).
//
// OUT/joint/ID/: WEARER/ (a4d process's outputs for that wearer, the frames replayed from their
// tracking.csv, the others in the scene: WEARER/wearers/ holds them as objects and joint streams),
// social_metrics.csv, social_episodes.csv, joint_summary.json.
#pragma once

#include <atomic>
#include <string>

#include "attention4d/pipeline/study_file.hpp"

namespace a4d {

struct JointRunResult {
    std::string id;
    std::string state;  // "finished", "unchanged" (the same wearers' runs and settings as before), "failed", "interrupted"
    std::string error;
};

std::string joint_out_folder(const std::string& out, const JointRecording& joint);

// Needs every wearer's recording finished in OUT/recordings/ (else it fails, naming them).
JointRunResult run_joint_recording(const Study& study, const JointRecording& joint, const std::string& out, bool force, bool quiet,
                                   const std::atomic<bool>* stop);

}  // namespace a4d
