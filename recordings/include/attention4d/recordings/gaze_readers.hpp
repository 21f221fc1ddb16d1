// Gaze streams of the recording formats attention4d reads, streamed one sample at a time (an
// hour of 200 Hz gaze is never held in memory whole). Every line that carries a gaze sample
// becomes exactly one GazeSample — with `valid` false where the tracker had no gaze — so that
// every sample that goes in comes out of the pipeline with a status.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include <Eigen/Core>

namespace a4d {

struct GazeSample {
    double time = 0;       // seconds on the recording's clock (Tobii: from its start; Pupil Cloud: from info.json start_time;
                           // Pupil Player: from the first scene frame)
    bool valid = false;    // false: blink, tracking loss, glasses not worn
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // in the distorted scene image, pixel centres at integers
    bool one_eye = false;  // Tobii: only one eye had data (the binocular point is then less accurate)
    double pupil_left_mm = std::numeric_limits<double>::quiet_NaN();
    double pupil_right_mm = std::numeric_limits<double>::quiet_NaN();
    std::uint64_t source_line = 0;  // line of the file it came from (1-based), for tracing a row back
    // A line that could not be read (when the reader is told to go on): valid is false and the
    // time is the previous sample's (0 before the first), so it still comes out with a row.
    bool malformed = false;
};

struct GazeReadStatistics {
    std::uint64_t lines = 0;
    std::uint64_t samples = 0;    // gaze samples delivered (valid or not)
    std::uint64_t valid = 0;
    std::uint64_t empty = 0;      // Tobii "data":{} / Pupil not worn or in a blink
    std::uint64_t one_eye = 0;
    std::uint64_t other_lines = 0;        // valid lines of other types, skipped
    std::uint64_t malformed = 0;          // lines that could not be read (delivered as malformed samples)
    bool truncated_last_line = false;     // the file ends inside a line (a recording cut short)
};

using GazeCallback = std::function<void(const GazeSample&)>;
// Told "file:line: problem" for each malformed line. Given to a reader, it goes on past such
// lines (each delivered as a malformed sample) instead of throwing.
using MalformedLineCallback = std::function<void(const std::string& message)>;

// Tobii Pro Glasses 3 gazedata.gz: gaze2d (normalized to the scene video, origin top-left) →
// pixels of a width × height video. A malformed line: an a4d::Error naming the file and line, or
// with `on_malformed` a report and a malformed sample; an unterminated last line (a recording
// cut short) is counted and skipped.
GazeReadStatistics read_tobii_gaze(const std::string& path, std::uint32_t width, std::uint32_t height, const GazeCallback& callback,
                                   const MalformedLineCallback& on_malformed = {});

// Pupil Cloud gaze.csv (timestamp [ns], gaze x/y [px], worn, blink id); times relative to
// `start_time_ns` (info.json). A sample is invalid when not worn or inside a blink. Columns are
// found by their header names. A malformed row: as for Tobii (a missing column is always an error).
GazeReadStatistics read_pupil_gaze(const std::string& path, std::int64_t start_time_ns, const GazeCallback& callback,
                                   const MalformedLineCallback& on_malformed = {});

// Pupil Player's gaze_positions.csv (gaze_timestamp [s, Pupil time], confidence, norm_pos_x/y:
// normalized to the scene video with y up, origin bottom-left) → pixels of a width × height
// video, times in seconds after `start_time_s` (the first scene frame's Pupil time). A sample is
// valid when its confidence is at least kPupilMinimumConfidence. Columns are found by their header
// names. A malformed row: as for Tobii (a missing column is always an error).
GazeReadStatistics read_pupil_player_gaze(const std::string& path, double start_time_s, std::uint32_t width, std::uint32_t height,
                                          const GazeCallback& callback, const MalformedLineCallback& on_malformed = {});
// Pupil's own default threshold (Pupil Player's "minimum data confidence"): gaze below it is
// what Pupil's plugins drop as unreliable.
inline constexpr double kPupilMinimumConfidence = 0.6;

}  // namespace a4d
