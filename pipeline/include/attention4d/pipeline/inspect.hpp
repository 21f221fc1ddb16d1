// What a recording folder holds, counted from its files: format, duration, scene frames, gaze
// samples by validity, IMU samples, the camera model, the files, and what is missing or odd —
// `a4d inspect --json`'s object (docs/cli.md lists its keys).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "attention4d/recordings/recording.hpp"

namespace a4d {

// Throws a4d::Error naming the folder or file when it is no recording or cannot be read.
nlohmann::json inspect_recording(const std::string& folder, const RecordingOptions& options = {});

}  // namespace a4d
