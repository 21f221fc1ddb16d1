#include "attention4d/pipeline/object_tables.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/row_file.hpp"
#include "attention4d/core/table_text.hpp"

namespace a4d {

std::string object_file_stem(const std::string& object_name) {
    std::string stem = object_name;
    for (char& c : stem) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '_';
        if (!plain) c = '_';
    }
    if (stem.empty() || stem == "." || stem == "..") stem = "_" + stem;
    return stem;
}

namespace {

std::string pose_fields(const Eigen::Isometry3d& pose) {
    const Eigen::Quaterniond q(pose.linear());
    std::string text;
    for (const double v : {pose.translation().x(), pose.translation().y(), pose.translation().z(), q.x(), q.y(), q.z(), q.w()}) {
        text += ',';
        text += shortest_decimal(v);
    }
    return text;
}

// objects/NAME_joints.jsonl: the person's body at each of `times`, as a joint stream
// (objects/joint_stream.hpp) that names every joint of the model's skins: what a4d read, resampled.
void write_joint_table(const ObjectScene::Object& object, const std::vector<double>& times, const std::string& path) {
    std::vector<int> joints;
    for (const Skin& skin : object.data->skins) joints.insert(joints.end(), skin.joints.begin(), skin.joints.end());
    std::sort(joints.begin(), joints.end());
    joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
    std::ofstream file(path, std::ios::binary);
    if (!file) throw Error(path + ": cannot write");
    for (const double t : times) {
        const std::optional<JointTrack::Body> body = object.joints->at(t);
        if (!body) continue;
        const auto quaternion = [](const Eigen::Quaterniond& q) { return nlohmann::json::array({q.x(), q.y(), q.z(), q.w()}); };
        const Eigen::Quaterniond root_rotation(body->world_from_object.linear());
        const Eigen::Vector3d root = body->world_from_object.translation();
        nlohmann::json line = {{"t", t}, {"object", object.spec.name}, {"frame", "world"}};
        line["root"] = {root.x(), root.y(), root.z(), root_rotation.x(), root_rotation.y(), root_rotation.z(), root_rotation.w()};
        nlohmann::json& rotations = line["joints"];
        for (const int node : joints)
            rotations[object.data->nodes[std::size_t(node)].name] = quaternion(Eigen::Quaterniond(Eigen::Matrix3d(body->locals[std::size_t(node)].topLeftCorner<3, 3>())).normalized());
        file << line.dump() << '\n';
    }
    if (!file.flush()) throw Error(path + ": cannot write (disk full?)");
}

}  // namespace

void write_object_tables(const ObjectScene& objects, const Trajectory& tracked, const std::string& folder) {
    std::filesystem::create_directories(folder);
    std::map<std::string, std::string> stems;  // file stem → the object's name
    for (const ObjectScene::Object& object : objects.objects()) {
        const auto [taken, fresh] = stems.emplace(object_file_stem(object.spec.name), object.spec.name);
        if (!fresh) {
            throw Error(folder + "/" + taken->first + ".tum: objects '" + taken->second + "' and '" + object.spec.name +
                        "' would share this file (rename one in the objects file)");
        }
        std::vector<double> times;
        for (const StampedPose& frame : tracked) times.push_back(frame.time);
        for (const StampedPose& sample : object.track.samples()) times.push_back(sample.time);
        std::sort(times.begin(), times.end());
        times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return b - a < 1e-9; }), times.end());
        const std::string stem = folder + "/" + object_file_stem(object.spec.name);
        Trajectory trajectory;
        RowFile sources(stem + "_sources.csv", "time_s,source\n");
        for (const double t : times) {
            const auto located = objects.located_at(object, t);
            if (!located) continue;
            trajectory.push_back({t, located->world_from_object});
            // The TUM file's own time text, so the two pair line for line.
            char time_text[64];
            std::snprintf(time_text, sizeof time_text, "%.9f", t);
            sources.append(std::string(time_text) + ',' + to_string(located->origin) + '\n');
        }
        sources.flush();
        write_tum(trajectory, stem + ".tum");
        if (object.spec.pose.source == ObjectPoseSource::joints && object.joints) write_joint_table(object, times, stem + "_joints.jsonl");
    }
    const std::vector<TagObservation>& seen = objects.tag_observations();
    if (seen.empty() && std::none_of(objects.objects().begin(), objects.objects().end(),
                                     [](const ObjectScene::Object& o) { return o.spec.pose.source == ObjectPoseSource::apriltag; }))
        return;
    RowFile detections(folder + "/tag_detections.csv",
                       "time_s,object,tag_id,hamming,decision_margin,linear_edges,corner0_x_px,corner0_y_px,corner1_x_px,corner1_y_px,"
                       "corner2_x_px,corner2_y_px,corner3_x_px,corner3_y_px,tx_m,ty_m,tz_m,qx,qy,qz,qw,reprojection_rms_px\n");
    for (const TagObservation& o : seen) {
        const ObjectScene::Object* object = objects.find(o.object_id);
        std::string row = shortest_decimal(o.time) + ',' + csv_field(object ? object->spec.name : std::to_string(o.object_id)) + ',' +
                          std::to_string(o.detection.id) + ',' + std::to_string(o.detection.hamming) + ',' +
                          shortest_decimal(o.detection.decision_margin) + ',' + (o.detection.linear_edges ? "1" : "0");
        for (const Eigen::Vector2d& c : o.detection.corners) row += ',' + shortest_decimal(c.x()) + ',' + shortest_decimal(c.y());
        row += pose_fields(o.camera_from_tag) + ',' + shortest_decimal(o.reprojection_rms_px) + '\n';
        detections.append(row);
    }
    detections.flush();
}

}  // namespace a4d
