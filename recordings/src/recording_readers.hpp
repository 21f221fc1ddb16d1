// The readers open_recording() chooses from: one per device's folder layout, each in a file of its
// own. A new device is one more file and one more line in recording.cpp's list.
#pragma once

#include <filesystem>
#include <memory>

#include "attention4d/recordings/recording.hpp"

namespace a4d {

// Whether the folder has the files that mark the layout, and the reader for it (throws
// a4d::Error naming a malformed metadata file). Each reader takes options.camera_file over its
// own calibration.
bool is_tobii_g3_folder(const std::filesystem::path& folder);
std::unique_ptr<Recording> open_tobii_g3(const std::filesystem::path& folder, const RecordingOptions& options);

bool is_tobii_g2_folder(const std::filesystem::path& folder);
std::unique_ptr<Recording> open_tobii_g2(const std::filesystem::path& folder, const RecordingOptions& options);

bool is_pupil_cloud_folder(const std::filesystem::path& folder);
std::unique_ptr<Recording> open_pupil_cloud(const std::filesystem::path& folder, const RecordingOptions& options);

bool is_neon_native_folder(const std::filesystem::path& folder);
std::unique_ptr<Recording> open_neon_native(const std::filesystem::path& folder, const RecordingOptions& options);

bool is_pupil_player_folder(const std::filesystem::path& folder);
std::unique_ptr<Recording> open_pupil_player(const std::filesystem::path& folder, const RecordingOptions& options);

}  // namespace a4d
