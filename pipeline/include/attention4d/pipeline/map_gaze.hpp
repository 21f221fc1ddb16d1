// Stage 2 of `a4d process`: gaze samples → hits, attention and rows. Each sample gets the camera
// pose at its own time (pose_lookup.hpp), the scene with every object where it was then, the
// exact hit (through the ID pass, or Embree rays for the feature baseline) and its share of
// foveal attention; its row goes to gaze_hits.csv as it is answered. Every sample that goes in
// comes out with a row and a status: malformed lines too.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "attention4d/gaze/aoi_metrics.hpp"
#include "attention4d/gaze/attention_texture.hpp"
#include "attention4d/gaze/fixation_filter.hpp"
#include "attention4d/pipeline/overlay_video.hpp"
#include "attention4d/pipeline/track_frames.hpp"

namespace a4d {

// What mapping the gaze gives the outputs: per sample read, in the stream's order.
struct GazeMapping {
    std::vector<FixationInput> fixation_inputs;  // world-frame rays (head motion compensated); usable only for hits and misses in order
    std::vector<Target> targets;                 // what each sample hit
    std::vector<Eigen::Vector3d> points;         // the exact world point of each hit
    std::vector<double> durations;               // each sample's dwell (to the next sample)
    std::vector<OverlaySample> overlay;          // for overlay.mp4
    std::map<std::string, std::uint64_t> rows_by_status;
    AttentionAccumulator attention;              // dwell on the map's (id 0) and each object's texels
    std::uint64_t malformed_lines = 0, out_of_order = 0;
    std::uint64_t after_video = 0;               // samples later than the last scene frame's time
    std::uint64_t after_video_without_pose = 0;  // ... that got no pose (no_pose)
    double latest_gaze_time = -std::numeric_limits<double>::infinity();
    bool stopped_in_frames = false;  // options.stop was already set when the stage began
};

// Rows go to gaze_hits.csv in options.out; counts to run.summary (gaze_samples, rows,
// interrupted), warnings to run.notes. Stopped while tracking (Ctrl-C), gaze up to the last frame
// is still mapped and the rest left unread; stopped while mapping, nothing more is read.
GazeMapping map_gaze(const Recording& recording, RunScene& scene, const FrameTrack& frames, const ProcessOptions& options, RunState& run);

}  // namespace a4d
