// objects/ of `a4d process`'s output: what became of each object (tag-tracked, streamed, fixed,
// animated or driven by joints), and every tag seen (docs/outputs.md#objects):
//   objects/NAME.tum          object → world wherever its pose was known, at the tracked frames'
//                             times and the track's own samples' (TUM: time tx ty tz qx qy qz qw)
//   objects/NAME_sources.csv  line for line with NAME.tum: time_s, source (measured,
//                             interpolated, held, predicted, stream, fixed, animation, joints)
//   objects/NAME_joints.jsonl  a person driven by a joint stream: its body at the same times, as
//                             a joint stream naming every joint of its skins
//   objects/tag_detections.csv  one row per tag of a tag-tracked object per frame it was seen in
// NAME is the objects file's name with any character but letters, digits, '.', '-', '_' as '_'.
#pragma once

#include <string>

#include "attention4d/objects/object_scene.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

// The file name an object's tables take.
std::string object_file_stem(const std::string& object_name);

// Writes the tables into `folder` (created); `tracked`: the camera's tracked frames. Throws
// a4d::Error naming the file when it cannot be written.
void write_object_tables(const ObjectScene& objects, const Trajectory& tracked, const std::string& folder);

}  // namespace a4d
