// `a4d eval --result OUT --truth DIR`: a4d process's outputs against a4d synth's truth, as the
// paper's Table I reports them, and against the floor — the same statistics for the written
// (noisy) gaze looked up with the true camera and object poses, i.e. what a perfect localizer
// would score with this gaze noise. Our ratio to the floor is what localization costs.
//
//   gaze APE      per fixation sample on a target, the distance from the mapped gaze point to the
//                 true one (where the noise-free gaze ray meets the world); mean ± std
//   gaze ATE      the mapped gaze points aligned to the true ones (Umeyama, rotation and
//                 translation), RMSE — the paper's second figure
//   hit accuracy  the share of samples with a true hit whose mapped object is the true one
//   camera        trajectory.tum against the true camera: ATE (SE3) and RPE over 1 s
//   objects       each objects/NAME.tum with a true track (truth/NAME.tum) against it in the world
//                 frame, no alignment: translation mean, RMSE, max and rotation mean, max over
//                 every pose written; and on the poses measured in a frame (NAME_sources.csv)
//                 the depth error along the camera's ray — the object's distance from the
//                 tracked camera against its true distance from the true camera — in % of it
// APE, ATE and the ratio use the fixation samples both we and the floor mapped (a sample the
// result did not map is counted apart, as unmapped).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "attention4d/recordings/trajectory_error.hpp"

namespace a4d {

struct GazePointError {
    std::size_t samples = 0;
    double ape_mean_m = 0, ape_std_m = 0;
    std::optional<double> ate_m;  // none for fewer than three samples
};

struct GazeEvaluationGroup {
    std::string object;                 // the true object ("all": every one)
    GazePointError ours, floor;
    std::size_t fixation_samples = 0;   // fixation samples on a target of this object
    std::size_t unmapped = 0;           // ... that the result gave no hit
    std::optional<double> ratio;        // ours.ape_mean / floor.ape_mean
};

struct ObjectTrajectoryEvaluation {
    std::string object;
    std::size_t poses = 0;                         // of objects/NAME.tum at a time the truth covers
    std::vector<std::pair<std::string, std::size_t>> sources;  // how they were known, counted
    double translation_mean_m = 0, translation_rmse_m = 0, translation_max_m = 0;
    double rotation_mean_deg = 0, rotation_max_deg = 0;
    std::size_t depth_poses = 0;                   // measured poses with a tracked camera pose then
    double depth_error_mean_percent = 0;           // signed: positive is too far
    double depth_error_mean_abs_percent = 0, depth_error_max_abs_percent = 0;
};

struct SynthEvaluation {
    std::string scenario;
    std::size_t truth_samples = 0, result_rows = 0, matched = 0;
    std::vector<GazeEvaluationGroup> groups;  // "all" first, then by object name
    std::size_t labelled = 0;                 // samples with a true hit
    double hit_accuracy = 0, floor_hit_accuracy = 0;
    std::optional<TrajectoryError> camera_ate;
    std::optional<RelativePoseError> camera_rpe;
    std::vector<ObjectTrajectoryEvaluation> objects;  // by name
};

// `truth` is the recording folder a4d synth wrote (or its truth/ folder). Throws a4d::Error
// naming the file when something is missing or does not parse.
SynthEvaluation evaluate_synthetic_result(const std::string& result, const std::string& truth);

nlohmann::json to_json(const SynthEvaluation& evaluation);
std::string evaluation_table(const SynthEvaluation& evaluation);

// `a4d eval --plot`: the top view (top_view_plot.hpp) of a result against the truth — the map,
// the true and tracked camera paths, the objects' true paths, the mapped gaze points.
void write_evaluation_plot(const std::string& result, const std::string& truth, const std::string& png);

// scripts/table1's table: every FOLDER/SCENARIO/LOCALIZER result (a folder with gaze_hits.csv)
// against FOLDER/SCENARIO/recording, one Markdown row each, beside the paper's figures.
std::string table_one_markdown(const std::string& folder);

}  // namespace a4d
