// The scene frames' times a run sees: the recording's own (Pupil: world_timestamps.csv), or the
// video's presentation timestamps read the way track_frames reads them (grab, retrieve, then the
// position), so that a recording rewritten in another layout keeps the same times.
#pragma once

#include <vector>

#include "attention4d/recordings/recording.hpp"

namespace a4d {

// Throws a4d::Error naming the video when it cannot be opened.
std::vector<double> video_frame_times(const Recording& recording);

}  // namespace a4d
