// The scene frames' times a run sees, i-th time for the i-th decoded frame:
//   1. the recording's own (Pupil: world_timestamps.csv, Neon: world timestamps);
//   2. else the video container's presentation timestamps (mp4_frame_times.hpp), exact with
//      B-frames and variable frame rates, read without decoding;
//   3. else (another container, or damaged tables: said in a warning) none, and the decoder's
//      clock gives each frame's time as it is decoded.
#pragma once

#include <string>
#include <vector>

#include "attention4d/recordings/recording.hpp"

namespace a4d {

// 1 or 2; empty for 3. A warning saying why the container's times were not used goes into
// `warnings` when given.
std::vector<double> listed_frame_times(const Recording& recording, std::vector<std::string>* warnings = nullptr);

// 1, 2, or 3 by decoding the whole video. Throws a4d::Error naming the video when it cannot be opened.
std::vector<double> video_frame_times(const Recording& recording);

}  // namespace a4d
