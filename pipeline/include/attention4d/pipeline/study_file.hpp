// A study: many participants, each with recordings of the same place, processed with the same map,
// objects and options (docs/study.md). The study file names them once; every recording becomes
// one `a4d process` run whose options are the shared ones with its own on top.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include "attention4d/pipeline/process.hpp"

namespace a4d {

// What one recording's job asks of a machine (a cluster job's cores and memory).
struct StudyResources {
    int threads = 2;
    int memory_mb = 4096;
};

struct StudyRecording {
    std::string participant, name;  // ids: letters, digits, '.', '-', '_'
    std::string folder;             // resolved against the study file's folder
    // Every `a4d process` option of this recording by its long name ("recording", "map",
    // "tracking-width", …): the study's shared ones, the recording's own on top. No "out".
    nlohmann::json options;
    std::map<std::string, std::string> labels;  // the participant's, the recording's on top
    StudyResources resources;
    double duration_s = 0;  // of its video, when the folder was checked (0: not known)
    // What the reader found wrong when the folder was checked (a damaged video, a malformed
    // calibration): the recording will fail, the others need not.
    std::string problem;

    std::string key() const { return participant + "/" + name; }
};

// One wearer of a joint recording: their recording, and the model that stands for them in the
// other wearers' worlds (objects/wearer_body.hpp).
struct JointWearer {
    std::size_t recording = 0;  // index into Study::recordings
    std::string name;           // the object the others' hits name (default: the participant's id)
    std::string model;          // glTF, resolved; empty: the bundled figure
    std::string aoi;            // the model's AOI file, resolved; empty: its node names
    std::string head_joint = "head";
    std::optional<Eigen::Vector3d> eyes;  // the camera on the model in its rest pose; none: the figure's
    std::optional<double> offset_s;       // the joint clock is the recording's clock + this
};

// Recordings of the same place and time, one per wearer (docs/study.md#joint-recordings).
struct JointRecording {
    std::string id;
    std::string sync_event;  // an event every wearer's recording has at the same instant; "": none
    double joint_attention_lag_s = 1.0;
    std::vector<JointWearer> wearers;
};

struct Study {
    std::string file;  // the study file
    std::string name;
    std::string map, objects, map_aoi;       // resolved; objects and map_aoi empty when not given
    std::vector<std::string> participants;   // in the file's order
    std::vector<std::string> label_keys;     // every label key of any recording, sorted
    std::vector<StudyRecording> recordings;  // in the file's order, participant by participant
    std::vector<JointRecording> joint_recordings;
};

// Reads and checks the study file: every key known, ids unique, every recording's options parsed
// as `a4d process` parses them. With `check_recordings`, the recording folders `only` names
// (select_recordings(): "" every one) are checked too: a missing or unreadable one is named
// before anything runs; one whose files a reader rejects keeps the reader's message in `problem`.
// Throws a4d::Error naming the file, the key and the participant.
Study read_study_file(const std::string& path, bool check_recordings = true, const std::string& only = "");

// The recordings `only` names: "" all, "PARTICIPANT" theirs, "PARTICIPANT/RECORDING" one.
// Throws a4d::Error naming what matched nothing.
std::vector<const StudyRecording*> select_recordings(const Study& study, const std::string& only);

// Where a recording's outputs go under a study's output folder: OUT/recordings/PARTICIPANT/RECORDING.
std::string recording_out_folder(const std::string& out, const StudyRecording& recording);

// The recording's `a4d process` options, writing into `out_folder`.
ProcessOptions recording_process_options(const StudyRecording& recording, const std::string& out_folder);

}  // namespace a4d
