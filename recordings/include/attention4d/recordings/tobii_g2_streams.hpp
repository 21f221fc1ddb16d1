// The streams of a Tobii Pro Glasses 2 segment's livedata.json.gz: one JSON object a line, every
// kind of data interleaved in one file, each line with "ts" (µs on the glasses' device clock) and
// "s" (status, 0 = ok). Gaze ("gp"), accelerometer ("ac") and gyroscope ("gy") lines are read
// here; the rest (pupil "pc"/"pd", gaze direction "gd", "gp3", sync "pts"/"vts"/"evts", port
// "sig", API "type" events) are counted and skipped. Everything streams.
//
// Times come out on the scene video's clock, in seconds: t = (ts − video_offset_us) · 1e-6, where
// video_offset_us = ts − vts of the segment's "vts" lines (the device time at which the scene
// video's timestamp is vts µs; constant within a segment, and the "vts":0 line marks the video's
// first frame). The video's own presentation timestamps are then the frame times, as for the
// Tobii Pro Glasses 3. ("pts" lines hold the live stream's 90 kHz MPEG-TS timestamp, not the
// recorded file's, and are not used.)
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/imu_readers.hpp"

namespace a4d {

// ts − vts of the first "vts" line (µs), none when the file has none (no scene video was
// recorded). Reads only as far as that line; other lines are not checked here.
std::optional<std::int64_t> read_tobii_g2_video_offset_us(const std::string& path);

// Every "gp" line is one GazeSample: "gp" is normalized to the scene video (origin top-left) →
// pixels of a width × height video; valid false where "s" is not 0. A malformed line (not JSON,
// no numeric "ts" or "s", a "gp" that is not [x, y]): an a4d::Error naming the file and line, or
// with `on_malformed` a report and a malformed sample; an unterminated last line (a recording cut
// short) is counted and skipped.
GazeReadStatistics read_tobii_g2_gaze(const std::string& path, std::int64_t video_offset_us, std::uint32_t width,
                                      std::uint32_t height, const GazeCallback& callback, const MalformedLineCallback& on_malformed = {});

// Accelerometer (m/s²) and gyroscope (deg/s) come on separate lines at their own rates (about
// 104 Hz and 93 Hz, not in step): each gyroscope sample becomes one ImuSample with the
// accelerometer linearly interpolated at its time between the accelerometer samples on either
// side. Gyroscope samples outside the accelerometer's span, and lines with "s" not 0, are not
// delivered (counted in `skipped`). Only lines holding "ac" or "gy" are parsed, so a damaged gaze
// line is the gaze reader's to report; a malformed IMU line throws a4d::Error naming the file and
// line, except an unterminated last line, which is counted and skipped.
ImuReadStatistics read_tobii_g2_imu(const std::string& path, std::int64_t video_offset_us, const ImuCallback& callback);

}  // namespace a4d
