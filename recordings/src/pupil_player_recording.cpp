// Pupil Player exports (Pupil Core and Pupil Invisible recordings exported with Pupil Player):
// world.mp4 (the scene video), world_timestamps.csv (each frame's Pupil time, seconds) and
// gaze_positions.csv (norm_pos, confidence); fixations.csv and the rest are not read (fixations
// are found here from the gaze). Pupil time has an arbitrary zero, so every time is taken
// relative to the first scene frame's: gaze and frames share that clock. An export carries no
// camera calibration: it comes from RecordingOptions::camera_file, or world.intrinsics copied
// into the folder, else nominal Pupil Invisible values, said in a warning.
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/camera_file.hpp"
#include "metadata_fields.hpp"
#include "recording_readers.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// The nominal Pupil Invisible scene camera (1088×1080, ~82° across): used when no calibration is
// given, with a warning. The Pupil Cloud reader has none of its own to share (its exports carry
// scene_camera.json).
const PinholeIntrinsics kNominalInvisible{766.0, 766.0, 543.5, 539.5, 0, 1088, 1080};

// Pupil Player has named the frame-time column both ways.
std::size_t frame_time_column(const CsvRows& rows) {
    const std::size_t current = rows.column("# timestamps [seconds]", /*required=*/false);
    if (current != CsvRows::kMissing) return current;
    const std::size_t older = rows.column("timestamps [seconds]", /*required=*/false);
    return older != CsvRows::kMissing ? older : rows.column("# timestamps [seconds]");
}

class PupilPlayerRecording final : public Recording {
public:
    PupilPlayerRecording(const fs::path& folder, const RecordingOptions& options);

    std::vector<double> frame_times() const override {
        std::vector<double> times;
        CsvRows rows(files_.frame_times);
        const std::size_t column = frame_time_column(rows);
        std::vector<std::string> fields;
        while (rows.next(fields)) times.push_back(rows.number(fields, column) - start_time_s_);
        return times;
    }
    GazeReadStatistics read_gaze(const GazeCallback& callback, const MalformedLineCallback& on_malformed) const override {
        return read_pupil_player_gaze(files_.gaze, start_time_s_, camera_.intrinsics.width, camera_.intrinsics.height, callback, on_malformed);
    }
    // Invisible records 200 Hz; Core 120 or 200 (for progress estimates only).
    double nominal_gaze_rate_hz() const override { return 200.0; }
    ImuReadStatistics read_imu(const ImuCallback&) const override { return {}; }
    std::optional<Eigen::Isometry3d> imu_from_camera() const override { return std::nullopt; }
    EventReadStatistics read_events(const EventCallback&, const MalformedLineCallback&) const override { return {}; }

private:
    double start_time_s_ = 0;  // the first scene frame's Pupil time: the zero of every time
};

PupilPlayerRecording::PupilPlayerRecording(const fs::path& folder, const RecordingOptions& options)
    : Recording(RecordingFormat::pupil_player, folder.string()) {
    device_ = "Pupil Labs (Pupil Player export)";
    files_.gaze = metadata::existing_file(folder / "gaze_positions.csv");
    files_.frame_times = metadata::existing_file(folder / "world_timestamps.csv");
    files_.video = metadata::existing_file(folder / "world.mp4");
    if (files_.gaze.empty()) throw Error(folder_ + ": the pupil_player export has no gaze file: gaze_positions.csv is missing");
    if (files_.frame_times.empty()) {
        throw Error(folder_ + ": the pupil_player export has no world_timestamps.csv (its first frame's time is the clock's zero)");
    }
    {
        CsvRows rows(files_.frame_times);
        const std::size_t column = frame_time_column(rows);
        std::vector<std::string> fields;
        if (!rows.next(fields)) throw Error(files_.frame_times + ": no frames (its first frame's time is the clock's zero)");
        start_time_s_ = rows.number(fields, column);
    }
    if (files_.video.empty()) warnings_.push_back("world.mp4 missing: no scene video (no frames to track)");
    warnings_.push_back("no IMU or events in a Pupil Player export");

    camera_.intrinsics = kNominalInvisible;
    const std::string intrinsics = metadata::existing_file(folder / "world.intrinsics");
    if (!options.camera_file.empty()) {
        use_camera_file(options);
    } else if (!intrinsics.empty()) {
        use_camera_file({intrinsics});
    } else {
        warnings_.push_back(
            "no scene camera calibration (a Pupil Player export has none): nominal Pupil Invisible camera 1088x1080, f = 766 px, "
            "c = (543.5, 539.5), no distortion; give the camera's calibration with --camera FILE (the recording's world.intrinsics, "
            "or a JSON camera matrix and dist_coefs such as Pupil Cloud's scene_camera.json)");
    }
}

}  // namespace

bool is_pupil_player_folder(const fs::path& folder) { return fs::exists(folder / "gaze_positions.csv"); }

std::unique_ptr<Recording> open_pupil_player(const fs::path& folder, const RecordingOptions& options) {
    return std::make_unique<PupilPlayerRecording>(folder, options);
}

}  // namespace a4d
