// Fixations by velocity threshold (I-VT), with Tobii's I-VT filter's steps and defaults: gap
// fill-in, a moving median against noise, angular velocity over a time window, classification,
// merging of adjacent fixations, and discarding of short ones. Directions may be in the head
// (scene camera) frame or in the world frame: with the head pose known, world-frame velocities
// compensate head motion (a fixation held while turning the head stays one fixation).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace a4d {

struct IvtSettings {
    double gap_fill_max_s = 0.075;        // gaps of invalid gaze up to this long are interpolated
    int median_window = 3;                // samples of the moving median (odd; 1 turns it off)
    // Velocity from the samples this far apart — but never fewer than the two neighbours: the
    // window is widened to 3 median sample periods where the gaze rate is too low for it (at
    // 50 Hz a 20 ms window holds one sample, and no velocity would be known at all).
    double velocity_window_s = 0.020;
    double threshold_deg_s = 30.0;        // below: fixation (Tobii's "Attention" filter for glasses: 100)
    double merge_max_gap_s = 0.075;       // adjacent fixations closer in time than this…
    double merge_max_angle_deg = 0.5;     // …and in direction than this are merged
    double min_duration_s = 0.060;        // shorter fixations are discarded
};

struct FixationInput {
    double time = 0;
    bool valid = false;
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // gaze direction (any frame, not necessarily unit)
};

struct Fixation {
    std::size_t first = 0, last = 0;  // sample indices, inclusive
    double start = 0, end = 0;        // times of the first and last sample
    double duration = 0;              // end − start + one sample period
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // mean unit direction
    double dispersion_deg = 0;        // largest angle of a sample from the mean
};

enum class GazeMovement : std::uint8_t { fixation, saccade, unknown };

struct IvtResult {
    std::vector<Fixation> fixations;
    std::vector<GazeMovement> movement;      // per input sample
    std::vector<int> fixation_of_sample;     // per input sample: index into fixations, −1 when none
    std::vector<double> velocity_deg_s;      // per input sample (NaN where undefined)
    double velocity_window_s = 0;            // the window used (velocity_window_s, or widened to the rate)
    // Why no sample has a velocity, when none has (empty otherwise): for the run's warnings.
    std::string no_velocity_reason;
};

// Samples must be sorted by time. Throws a4d::Error for settings no filter can use.
IvtResult detect_fixations(std::span<const FixationInput> samples, const IvtSettings& settings = {});

}  // namespace a4d
