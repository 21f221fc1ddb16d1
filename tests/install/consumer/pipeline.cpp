// The whole library: the pipeline's pieces with everything they need (a filter that has seen
// nothing has no pose; a pose lookup with no frames gives none).
#include <cstdio>

#include <attention4d/localization/error_state_filter.hpp>
#include <attention4d/pipeline/pose_lookup.hpp>
#include <attention4d/pipeline/process.hpp>

int main() {
    a4d::ErrorStateFilter filter;
    const bool filter_empty = filter.pose_at(0.0).source == a4d::PoseSource::not_initialized;
    const a4d::Trajectory none;
    const a4d::PoseLookup lookup{none, none, 0.25, 0.5};
    a4d::SamplePoseSource source = a4d::SamplePoseSource::tracked;
    const bool no_pose = !lookup.at(1.0, source).has_value() && source == a4d::SamplePoseSource::none;
    a4d::ProcessOptions options;
    std::printf("filter empty: %d, no pose without frames: %d, default localizer %s\n", filter_empty, no_pose, options.localizer.c_str());
    return filter_empty && no_pose ? 0 : 1;
}
