// What a recording holds, trajectories, and the names the output tables use for statuses.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "attention4d/engine/draw_list.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/objects/pose_origin.hpp"
#include "attention4d/pipeline/frame_status.hpp"
#include "attention4d/pipeline/inspect.hpp"
#include "attention4d/pipeline/pose_lookup.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "bindings.hpp"
#include "json_conversion.hpp"
#include "pose_conversion.hpp"

namespace py = pybind11;

namespace a4d::python {

namespace {

template <class Enum>
std::vector<std::string> names_of() {
    std::vector<std::string> names;
    for (const auto& [value, name] : EnumNames<Enum>::names) names.emplace_back(name);
    return names;
}

// A TUM file as columns: time_s, tx, ty, tz, qx, qy, qz, qw.
py::dict trajectory_columns(const std::string& path) {
    const Trajectory trajectory = read_tum(path);
    const auto n = static_cast<py::ssize_t>(trajectory.size());
    const char* names[] = {"time_s", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    std::vector<py::array_t<double>> columns;
    for (int c = 0; c < 8; ++c) columns.emplace_back(n);
    for (py::ssize_t i = 0; i < n; ++i) {
        const StampedPose& p = trajectory[static_cast<std::size_t>(i)];
        const Eigen::Quaterniond q(p.pose.linear());
        const double values[] = {p.time, p.pose.translation().x(), p.pose.translation().y(), p.pose.translation().z(), q.x(), q.y(), q.z(), q.w()};
        for (int c = 0; c < 8; ++c) columns[c].mutable_at(i) = values[c];
    }
    py::dict out;
    for (int c = 0; c < 8; ++c) out[names[c]] = columns[c];
    return out;
}

}  // namespace

void bind_recordings(py::module_& m) {
    m.def(
        "inspect", [](const std::string& folder, const std::string& camera) { return to_python(inspect_recording(folder, {camera})); },
        py::arg("folder"), py::arg("camera"), "What a recording folder holds: the same keys and values as `a4d inspect --json`.");
    m.def(
        "pose_text", [](const py::array_t<double, py::array::c_style | py::array::forcecast>& pose) { return tum_pose_text(to_pose(pose)); },
        py::arg("pose"), "A pose ([tx, ty, tz, qx, qy, qz, qw] or 4x4) as the text --initial-pose takes.");
    m.def("trajectory_columns", &trajectory_columns, py::arg("path"), "A TUM trajectory file as columns (time_s, tx … qw).");
    m.def("gaze_statuses", &names_of<GazeStatus>, "gaze_hits.csv's status values, in the library's order.");
    m.def("pose_sources", &names_of<SamplePoseSource>, "gaze_hits.csv's pose_source values.");
    m.def("object_pose_sources", &names_of<PoseOrigin>, "gaze_hits.csv's object_pose_source values (how the hit object's pose was known).");
    m.def("frame_statuses", &names_of<FrameStatus>, "tracking.csv's status values.");
    m.def("categories", &names_of<Category>, "The engine's own category names (a user's labels are numbers).");
}

}  // namespace a4d::python
