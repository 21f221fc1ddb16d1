#include "attention4d/objects/pose_stream.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "json_fields.hpp"

namespace a4d {

std::string pose_stream_line(const std::string& object, double time, const Eigen::Isometry3d& world_from_object) {
    const Eigen::Quaterniond q(world_from_object.linear());
    const Eigen::Vector3d p = world_from_object.translation();
    return nlohmann::json{{"t", time}, {"object", object}, {"pose", {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}}}.dump();
}

std::vector<PoseStreamSample> read_pose_stream(const std::string& path) {
    std::vector<PoseStreamSample> samples;
    json_fields::for_each_line(path, "pose stream", [&](const nlohmann::json& j, const std::string& where) {
        PoseStreamSample s;
        if (!j.contains("t") || !j["t"].is_number() || !std::isfinite(j["t"].get<double>())) {
            throw Error(where + ": \"t\" (seconds) is missing or not a finite number");
        }
        s.time = j["t"].get<double>();
        if (!j.contains("object") || !j["object"].is_string() || j["object"].get<std::string>().empty()) {
            throw Error(where + ": \"object\" (the object's name) is missing");
        }
        s.object = j["object"].get<std::string>();
        if (!j.contains("pose")) throw Error(where + ": \"pose\" must be [tx, ty, tz, qx, qy, qz, qw]");
        s.pose = json_fields::pose(j["pose"], where + ": \"pose\"");
        if (j.contains("frame")) {
            const std::string frame = j["frame"].is_string() ? j["frame"].get<std::string>() : "";
            if (frame != "world" && frame != "camera") throw Error(where + ": \"frame\" must be \"world\" or \"camera\"");
            s.camera_frame = frame == "camera";
        }
        if (j.contains("confidence")) {
            if (!j["confidence"].is_number() || !(j["confidence"].get<double>() >= 0 && j["confidence"].get<double>() <= 1)) {
                throw Error(where + ": \"confidence\" must be a number from 0 to 1");
            }
            s.confidence = j["confidence"].get<double>();
        }
        samples.push_back(std::move(s));
    });
    return samples;
}

PoseStreamTracks pose_stream_tracks(const std::vector<PoseStreamSample>& samples, const CameraPoseAt& camera_pose_at,
                                    double max_gap) {
    PoseStreamTracks out;
    for (const PoseStreamSample& s : samples) {
        Eigen::Isometry3d world_from_object = s.pose;
        if (s.camera_frame) {
            const auto world_from_camera = camera_pose_at ? camera_pose_at(s.time) : std::nullopt;
            if (!world_from_camera) {
                ++out.without_camera_pose;
                continue;
            }
            world_from_object = *world_from_camera * s.pose;
        }
        out.tracks.try_emplace(s.object, max_gap).first->second.add(s.time, world_from_object, s.confidence);
    }
    return out;
}

}  // namespace a4d
