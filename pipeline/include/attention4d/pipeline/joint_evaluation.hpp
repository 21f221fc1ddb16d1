// `a4d eval --joint OUT/joint/ID --truth DIR`: a joint recording's second pass against what
// `a4d synth --scenario two-wearers` wrote into DIR — per wearer, the samples on the other wearer
// against the floor's (the written gaze looked up with every true pose), the clocks against the
// true offsets, and the social episodes (social_metrics.hpp) against the truth's (the exact gaze),
// the floor's episodes scored the same way beside ours, and ours against the floor's: the eye
// tracker's noise alone makes and moves episodes where a look skirts an AOI's edge (the floor's
// own score against the truth says how much), which no localization can undo.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace a4d {

struct WearerHitScore {
    std::string wearer, other;
    std::size_t floor_on_other = 0;  // samples the floor has on the other wearer
    std::size_t agreed = 0;          // … that we mapped onto the other wearer, with the same AOI
    std::size_t ours_on_other = 0;   // samples we have on the other wearer
    double agreement = 0;            // agreed / floor_on_other
};

struct EpisodeScore {
    std::string kind;  // mutual_gaze, joint_attention
    std::size_t truth = 0, found = 0, matched = 0;  // matched: truth episodes with one of ours overlapping (same pair and target)
    std::size_t true_positives = 0;                 // of ours, those overlapping a truth episode
    double precision = 0, recall = 0;
    double onset_error_mean_s = 0, onset_error_max_s = 0;  // over the matched
};

struct ClockScore {
    std::string wearer;
    double offset_s = 0, truth_s = 0, error_s = 0, frame_period_s = 0;
};

struct JointEvaluation {
    std::vector<WearerHitScore> hits;
    std::vector<ClockScore> clocks;
    std::vector<EpisodeScore> ours, floor;  // against the truth
    std::vector<EpisodeScore> ours_to_floor;  // ours against the floor's episodes: what localization costs
};

// Throws a4d::Error naming the file that is missing or does not parse.
JointEvaluation evaluate_joint_recording(const std::string& joint_folder, const std::string& truth);
nlohmann::json to_json(const JointEvaluation& evaluation);
std::string joint_evaluation_table(const JointEvaluation& evaluation);

}  // namespace a4d
