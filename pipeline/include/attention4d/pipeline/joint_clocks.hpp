// How the clocks of a joint recording's wearers meet (docs/study.md#joint-recordings): each
// wearer's offset onto the joint clock (joint time = the wearer's video clock + offset; the first
// wearer's clock is the joint clock, shifted by its own offset_s when given), from an event every
// recording has at the same instant (a clap marked in each, a Tobii API event, a Pupil
// annotation), from given offsets, or from both — checked against each other.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "attention4d/pipeline/study_file.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

// A wearer's tracked head, from their run's tracking.csv: the tracked frames' camera poses (never
// interpolated across an untracked frame) and the video's frame period (the median step).
struct WearerTrajectory {
    Trajectory tracked;
    double frame_period_s = 0;
    double first_frame_s = 0, last_frame_s = 0;
};

// Throws a4d::Error naming the file when it cannot be read.
WearerTrajectory read_wearer_trajectory(const std::string& tracking_csv);

struct WearerClock {
    double offset_s = 0;
    std::string source;                  // "first" (the joint clock), "event", "offset_s", "event and offset_s"
    std::optional<double> event_time_s;  // the sync event on the wearer's video clock
    std::size_t event_count = 0;         // rows of events.csv with the event's name (the first is used)
};

// `folders`: each wearer's a4d process outputs (their events.csv), `trajectories` their heads (for
// the frame period). Throws a4d::Error naming the wearer and file when the event is missing, or
// when a given offset and the event disagree by more than a frame of either video.
std::vector<WearerClock> joint_clocks(const JointRecording& joint, const std::vector<std::string>& folders,
                                      const std::vector<WearerTrajectory>& trajectories);

}  // namespace a4d
