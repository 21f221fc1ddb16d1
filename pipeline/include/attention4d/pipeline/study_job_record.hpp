// What a study writes beside each recording's outputs (study_job.json): the inputs it was made
// from (every file, with its size and modification time) and the settings it ran with, and how it
// ended. A recording whose record says finished with the same inputs and settings is not done
// again; the aggregate reads the state from it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "attention4d/pipeline/study_file.hpp"

namespace a4d {

// The files a recording's run reads: its folder's, the map, the objects file and every file that
// names (models, pose and joint streams, AOI files), the map's AOI file, the camera file. Each as
// [path, size, modification time in ns], sorted by path.
nlohmann::json recording_inputs(const StudyRecording& recording);

// The record of a recording's job: its ids, `state` ("finished", "failed", "interrupted"), the
// error, the run's settings and inputs.
nlohmann::json job_record(const StudyRecording& recording, const std::string& state, const std::string& error,
                          const nlohmann::json& settings, const nlohmann::json& inputs);

// The record in a recording's output folder; null when there is none (never run, or killed).
// Throws a4d::Error naming the file when it is there but damaged.
nlohmann::json read_job_record(const std::string& out_folder);

// out_folder/study_job.json, whole or not at all.
void write_job_record(const std::string& out_folder, const nlohmann::json& record);

}  // namespace a4d
