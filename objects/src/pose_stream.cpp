#include "attention4d/objects/pose_stream.hpp"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "attention4d/engine/error.hpp"

namespace a4d {

std::vector<PoseStreamSample> read_pose_stream(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open the pose stream");
    std::vector<PoseStreamSample> samples;
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::string where = path + ":" + std::to_string(number);
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(line);
        } catch (const nlohmann::json::parse_error& e) {
            throw Error(where + ": not a JSON object (" + e.what() + ")");
        }
        if (!j.is_object()) throw Error(where + ": each line must be a JSON object");
        PoseStreamSample s;
        if (!j.contains("t") || !j["t"].is_number() || !std::isfinite(j["t"].get<double>())) {
            throw Error(where + ": \"t\" (seconds) is missing or not a finite number");
        }
        s.time = j["t"].get<double>();
        if (!j.contains("object") || !j["object"].is_string() || j["object"].get<std::string>().empty()) {
            throw Error(where + ": \"object\" (the object's name) is missing");
        }
        s.object = j["object"].get<std::string>();
        if (!j.contains("pose") || !j["pose"].is_array() || j["pose"].size() != 7) {
            throw Error(where + ": \"pose\" must be [tx, ty, tz, qx, qy, qz, qw]");
        }
        double v[7];
        for (int i = 0; i < 7; ++i) {
            if (!j["pose"][static_cast<std::size_t>(i)].is_number()) throw Error(where + ": \"pose\" must hold 7 numbers");
            v[i] = j["pose"][static_cast<std::size_t>(i)].get<double>();
            if (!std::isfinite(v[i])) throw Error(where + ": \"pose\" holds a non-finite number");
        }
        const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
        if (std::abs(q.norm() - 1.0) > 1e-3) {
            throw Error(where + ": the pose's quaternion has norm " + std::to_string(q.norm()) + ", not 1");
        }
        s.pose.linear() = q.normalized().toRotationMatrix();
        s.pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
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
    }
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
