#include "attention4d/recordings/recording.hpp"

#include <filesystem>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/camera_file.hpp"
#include "recording_readers.hpp"

namespace fs = std::filesystem;

namespace a4d {

const char* to_string(RecordingFormat format) {
    switch (format) {
    case RecordingFormat::tobii_g3: return "tobii_g3";
    case RecordingFormat::tobii_g2: return "tobii_g2";
    case RecordingFormat::pupil_cloud: return "pupil_cloud";
    case RecordingFormat::neon_native: return "neon_native";
    case RecordingFormat::pupil_player: return "pupil_player";
    }
    return "unknown";
}

void Recording::use_camera_file(const RecordingOptions& options) {
    if (options.camera_file.empty()) return;
    camera_ = read_camera_file(options.camera_file, camera_.intrinsics.width, camera_.intrinsics.height);
    camera_calibrated_ = true;
}

std::unique_ptr<Recording> open_recording(const std::string& folder, const RecordingOptions& options) {
    const fs::path path(folder);
    if (!fs::is_directory(path)) throw Error(folder + ": not a folder (a recording folder is expected)");
    // The readers, in the order they are tried: the first whose marker files are there reads it.
    struct Reader {
        bool (*recognizes)(const fs::path&);
        std::unique_ptr<Recording> (*open)(const fs::path&, const RecordingOptions&);
    };
    static constexpr Reader readers[] = {
        {is_tobii_g3_folder, open_tobii_g3},
        {is_tobii_g2_folder, open_tobii_g2},
        {is_pupil_cloud_folder, open_pupil_cloud},
        {is_neon_native_folder, open_neon_native},
        {is_pupil_player_folder, open_pupil_player}};
    for (const Reader& reader : readers)
        if (reader.recognizes(path)) return reader.open(path, options);
    throw Error(folder + ": neither a Tobii Pro Glasses 3 recording (recording.g3 or gazedata.gz), a Tobii Pro Glasses 2 segment "
                         "(livedata.json.gz), a Pupil Cloud export (gaze.csv with world_timestamps.csv or info.json), a Neon native "
                         "recording (info.json with \"gaze ps1.raw\") nor a Pupil Player export (gaze_positions.csv)");
}

}  // namespace a4d
