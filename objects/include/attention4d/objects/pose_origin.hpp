// How an object's pose at some moment was known: gaze_hits.csv's object_pose_source and the
// objects' own tables (objects/NAME_sources.csv) say it per row.
#pragma once

#include <utility>

#include "attention4d/core/enum_names.hpp"

namespace a4d {

enum class PoseOrigin {
    measured,      // its tags were seen in a frame at that time
    interpolated,  // between two sightings no further apart than the track's max_gap_s
    held,          // near a sighting, the sighting's pose (no velocity known to carry it on)
    predicted,     // carried on from the nearest sighting at the track's velocity, within its horizon
    stream,        // a pose stream's (interpolated as the stream allows)
    fixed,         // placed once in the objects file
    animation,     // placed once, moving by its own clip
    joints,        // a joint stream's body
};
template <>
struct EnumNames<PoseOrigin> {
    static constexpr std::pair<PoseOrigin, const char*> names[] = {
        {PoseOrigin::measured, "measured"}, {PoseOrigin::interpolated, "interpolated"}, {PoseOrigin::held, "held"},
        {PoseOrigin::predicted, "predicted"}, {PoseOrigin::stream, "stream"},           {PoseOrigin::fixed, "fixed"},
        {PoseOrigin::animation, "animation"}, {PoseOrigin::joints, "joints"}};
};
inline const char* to_string(PoseOrigin origin) { return enum_name(origin); }

}  // namespace a4d
