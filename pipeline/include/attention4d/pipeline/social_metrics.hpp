// What several wearers in one world do with their eyes together (docs/study.md#social-metrics):
// looks at each other's face, mutual gaze, joint attention. Computed from every wearer's gaze
// samples on the joint clock — what each hit, as gaze_hits.csv says — by definitions that follow
// the dual eye-tracking literature:
//   look          a run of samples on one target (an object and AOI: another wearer's face, a
//                 poster), gaps up to merge_gap_s bridged (a blink, a noisy sample off its edge),
//                 kept when at least min_duration_s long; it ends one sample interval after its
//                 last sample (the dwell of that sample)
//   mutual gaze   both wearers of a pair look at each other's face at once: the overlap of the
//                 two looks; its initiator the one whose look began first
//   joint attention  both look at the same target (not at each other), the second arriving
//                 within lag_s of the first (who leads), while the first is still there: from the
//                 follower's arrival to the first of the two leaving
#pragma once

#include <string>
#include <vector>

namespace a4d {

struct WearerSample {
    double time = 0;  // joint clock
    bool hit = false;
    std::string object, aoi;
};

struct WearerGaze {
    std::string name;
    std::vector<WearerSample> samples;  // in time order
};

struct SocialSettings {
    double merge_gap_s = 0.25;
    double min_duration_s = 0.1;
    double lag_s = 1.0;
    std::string face_aoi = "face";
};

struct GazeLook {
    double start_s = 0, end_s = 0;
    std::string object, aoi;
};

struct SocialEpisode {
    std::string kind;     // "mutual_gaze" or "joint_attention"
    std::string first, second;  // the pair, in the joint recording's order
    std::string leader;   // who looked first (mutual gaze: the initiator); "" when within a sample
    std::string object, aoi;  // joint attention's target; mutual gaze: empty
    double start_s = 0, end_s = 0;
    double lag_s = 0;     // the follower's arrival after the leader's
};

struct PairMetrics {
    std::string looker, looked_at;
    std::size_t face_looks = 0;
    double face_look_total_s = 0, face_look_mean_s = 0;
    double time_to_first_face_look_s = -1;  // from the joint start; -1: never
    std::size_t mutual_gaze_episodes = 0;
    double mutual_gaze_total_s = 0;
    std::size_t mutual_gaze_initiated = 0;  // … that the looker began
    std::size_t joint_attention_episodes = 0;
    double joint_attention_total_s = 0;
    std::size_t joint_attention_led = 0;    // … that the looker led
};

struct SocialMetrics {
    double joint_start_s = 0, joint_end_s = 0;  // every wearer recording: the latest first sample, the earliest last
    std::vector<PairMetrics> pairs;             // every ordered pair
    std::vector<SocialEpisode> episodes;        // by start time
};

// A wearer's looks at each target, by start time.
std::vector<GazeLook> gaze_looks(const WearerGaze& wearer, const SocialSettings& settings);

SocialMetrics social_metrics(const std::vector<WearerGaze>& wearers, const SocialSettings& settings);

// social_metrics.csv (per ordered pair) and social_episodes.csv (per episode) in `folder`, each
// row led by `joint_id`. Throws a4d::Error naming the file that cannot be written.
void write_social_metrics(const SocialMetrics& metrics, const std::string& joint_id, const std::string& folder);

// social_episodes.csv read back (for a4d eval). Throws a4d::Error naming the file and line.
std::vector<SocialEpisode> read_social_episodes(const std::string& path);

}  // namespace a4d
