// The AOI metrics researchers report, per object and per AOI label of it, from the fixations
// (each labelled with what it landed on) and the gaze samples' hits:
//   time to first fixation, first-fixation duration, total fixation duration (dwell), fixation
//   count, average fixation duration, visits (runs of consecutive fixations on the AOI) and
//   revisits, total visit duration, and percent of time seen (share of the recording's duration
//   whose gaze samples hit it).
// Definitions follow Tobii Pro Lab's; an AOI never fixated has NaN times and zero counts.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "attention4d/gaze/fixation_filter.hpp"

namespace a4d {

// What one gaze sample (or one fixation) landed on; `object_id` is meaningful only when `hit`.
struct Target {
    bool hit = false;
    std::uint32_t object_id = 0;
    std::string aoi;  // "" when the object has no AOI labels there
};

// Each fixation's target: the one most of its samples hit (ties: the earliest), not a hit when
// most of its samples hit nothing.
std::vector<Target> fixation_targets(const IvtResult& fixations, std::span<const Target> sample_targets);

struct AoiMetrics {
    std::uint32_t object_id = 0;
    std::string aoi;  // "*": the whole object, all its labels together
    double time_to_first_fixation_s = 0;   // from `start`; NaN: never fixated
    double first_fixation_duration_s = 0;  // NaN: never fixated
    double total_fixation_duration_s = 0;
    std::size_t fixation_count = 0;
    double average_fixation_duration_s = 0;  // NaN: never fixated
    std::size_t visits = 0;
    std::size_t revisits = 0;
    double total_visit_duration_s = 0;  // from each visit's first fixation start to its last fixation end
    double percent_time_seen = 0;       // of `duration`, from the samples' hits and durations
};

// One row per object hit (aoi "*") and per (object, AOI label) hit, sorted by object then label.
// `sample_durations` weight the samples (seconds each); `start` and `duration` are the
// interval the metrics are over (usually the recording).
std::vector<AoiMetrics> aoi_metrics(const IvtResult& fixations, std::span<const Target> fixation_targets,
                                    std::span<const Target> sample_targets, std::span<const double> sample_durations, double start,
                                    double duration);

}  // namespace a4d
