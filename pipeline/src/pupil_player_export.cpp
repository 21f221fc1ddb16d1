#include "attention4d/pipeline/pupil_player_export.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "attention4d/core/error.hpp"
#include "attention4d/pipeline/video_frame_times.hpp"
#include "attention4d/recordings/camera_file.hpp"
#include "attention4d/recordings/recording.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// The frame nearest in time (Pupil's world_index).
std::size_t nearest_frame(const std::vector<double>& times, double t) {
    const auto after = std::lower_bound(times.begin(), times.end(), t);
    if (after == times.begin()) return 0;
    if (after == times.end()) return times.size() - 1;
    const auto before = after - 1;
    return static_cast<std::size_t>((t - *before <= *after - t ? before : after) - times.begin());
}

std::ofstream open_for_writing(const std::string& path) {
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot write the file");
    return out;
}

}  // namespace

void write_pupil_player_export(const std::string& recording_folder, const std::string& out, double pupil_time_offset_s) {
    const std::unique_ptr<Recording> recording = open_recording(recording_folder);
    if (recording->files().video.empty()) throw Error(recording_folder + ": no scene video to export");
    fs::create_directories(out);
    fs::copy_file(recording->files().video, out + "/world.mp4", fs::copy_options::overwrite_existing);
    write_camera_json(recording->camera(), out + "/camera.json");

    const std::vector<double> times = video_frame_times(*recording);
    if (times.empty()) throw Error(recording->files().video + ": no frames to export");
    char line[256];
    {
        std::ofstream csv = open_for_writing(out + "/world_timestamps.csv");
        csv << "# timestamps [seconds],pts\n";
        for (std::size_t i = 0; i < times.size(); ++i) {
            std::snprintf(line, sizeof line, "%.17g,%zu\n", pupil_time_offset_s + times[i], i);
            csv << line;
        }
        if (!csv) throw Error(out + "/world_timestamps.csv: cannot write the file");
    }
    // norm_pos from the pixel: the inverse of the reader's (x + 0.5) / w, 1 - (y + 0.5) / h.
    const double width = recording->camera().intrinsics.width, height = recording->camera().intrinsics.height;
    std::ofstream csv = open_for_writing(out + "/gaze_positions.csv");
    csv << "gaze_timestamp,world_index,confidence,norm_pos_x,norm_pos_y\n";
    recording->read_gaze([&](const GazeSample& s) {
        const Eigen::Vector2d pixel = s.pixel.allFinite() ? s.pixel : Eigen::Vector2d(width / 2, height / 2);
        std::snprintf(line, sizeof line, "%.17g,%zu,%.1f,%.17g,%.17g\n", pupil_time_offset_s + s.time, nearest_frame(times, s.time),
                      s.valid ? 1.0 : 0.0, (pixel.x() + 0.5) / width, 1.0 - (pixel.y() + 0.5) / height);
        csv << line;
    });
    if (!csv) throw Error(out + "/gaze_positions.csv: cannot write the file");
}

}  // namespace a4d
