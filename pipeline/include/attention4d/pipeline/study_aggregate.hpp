// `a4d study aggregate`: a study's group outputs from its recordings' outputs (docs/study.md):
//   aoi_metrics.csv          every recording's rows, with participant, recording and label columns
//   aoi_metrics_summary.csv  per AOI/object, over everyone and per label value: participants,
//                            mean, SD and median of the per-participant metrics
//   fixations.csv            every recording's fixations, with the same columns first
//   gaze_hits_files.csv      where each recording's gaze_hits.csv is (all of them would be GBs)
//   attention/sum/, attention/mean/  group attention on every model: summed seconds, and the mean
//                            of each participant's attention as a share of their attended time
//   study_summary.json       every recording's state, tracked share, warnings, wall time
// Only finished recordings are aggregated; the others are named in study_summary.json. Attention
// is summed one recording's pages at a time.
#pragma once

#include <string>
#include <vector>

#include "attention4d/pipeline/study_file.hpp"

namespace a4d {

struct StudyAggregate {
    std::size_t recordings = 0, aggregated = 0, participants = 0;
    std::vector<std::string> not_aggregated;  // "P/R: state (error)"
};

// Throws a4d::Error naming the file when a recording's output cannot be read or the group
// outputs cannot be written.
StudyAggregate aggregate_study(const Study& study, const std::string& out, bool quiet = false);

}  // namespace a4d
