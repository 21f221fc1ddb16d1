#include "attention4d/objects/object_scene.hpp"

#include "attention4d/engine/error.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/objects/tag_pose.hpp"

namespace a4d {

ObjectScene::ObjectScene(OffscreenRenderer& renderer, ModelHandle map) : renderer_(renderer) {
    map_.model = map;
    map_.object_id = 0;
    map_.category = static_cast<std::uint8_t>(Category::map);
}

std::uint32_t ObjectScene::add(const ObjectSpec& spec, const CameraPoseAt& camera_pose_at) {
    Object object;
    object.spec = spec;
    object.data = std::make_shared<SceneData>(load_gltf(spec.model));
    object.model = renderer_.add_model(object.data);
    object.object_id = static_cast<std::uint32_t>(objects_.size() + 1);
    object.track = PoseTrack(spec.pose.max_gap_s);
    if (!spec.aoi_file.empty()) {
        object.aois = read_aoi_file(spec.aoi_file);
        for (const auto& [name, labels] : object.aois) labels.check_against(*object.data, spec.aoi_file);
    }
    switch (spec.pose.source) {
    case PoseSource::fixed:
        break;
    case PoseSource::stream: {
        const PoseStreamTracks streams = pose_stream_tracks(read_pose_stream(spec.pose.stream_file), camera_pose_at, spec.pose.max_gap_s);
        const auto found = streams.tracks.find(spec.pose.stream_object);
        if (found == streams.tracks.end()) {
            throw Error(spec.pose.stream_file + ": no pose of object '" + spec.pose.stream_object + "' (for object '" + spec.name + "')");
        }
        object.track = spec.pose.smoothing_s > 0 ? found->second.smoothed(spec.pose.smoothing_s) : found->second;
        break;
    }
    case PoseSource::apriltag:
        if (!detectors_.count(spec.pose.family)) {
            TagDetectorOptions options;
            options.family = spec.pose.family;
            detectors_[spec.pose.family] = std::make_unique<TagDetector>(options);
        }
        break;
    }
    objects_.push_back(std::move(object));
    return objects_.back().object_id;
}

int ObjectScene::observe_frame(double time, const cv::Mat& grey, const Eigen::Isometry3d& world_from_camera,
                               const CalibratedCamera& camera) {
    std::map<std::string, std::vector<TagDetection>> found;  // by family
    for (const auto& [family, detector] : detectors_) found[family] = detector->detect(grey);
    int seen = 0;
    for (Object& object : objects_) {
        if (object.spec.pose.source != PoseSource::apriltag) continue;
        // The object's frame is the board's: each tag placed by its object_from_tag.
        TagBoard board;
        board.tag_size = object.spec.pose.tag_size;
        for (const TagMount& mount : object.spec.pose.tags) board.board_from_tag[mount.id] = mount.object_from_tag;
        const auto pose = estimate_board_pose(found[object.spec.pose.family], board, camera);
        if (!pose) continue;
        // Confidence falls with the corners' misfit (a pixel of rms halves it).
        object.track.add(time, world_from_camera * pose->camera_from_tag, 1.0 / (1.0 + pose->reprojection_rms_px));
        ++seen;
    }
    return seen;
}

void ObjectScene::smooth_tracks() {
    for (Object& object : objects_) {
        if (object.spec.pose.source == PoseSource::apriltag && object.spec.pose.smoothing_s > 0) {
            object.track = object.track.smoothed(object.spec.pose.smoothing_s);
        }
    }
}

std::optional<Eigen::Isometry3d> ObjectScene::pose_at(const Object& object, double time) const {
    if (object.spec.visible && (time < object.spec.visible->first || time > object.spec.visible->second)) return std::nullopt;
    if (object.spec.pose.source == PoseSource::fixed) return object.spec.pose.world_from_object;
    return object.track.at(time);
}

DrawList ObjectScene::draws_at(double time) const {
    DrawList draws{map_};
    for (const Object& object : objects_) {
        const auto pose = pose_at(object, time);
        if (!pose) continue;
        DrawInstance instance;
        instance.model = object.model;
        instance.world_from_model = *pose;
        instance.object_id = object.object_id;
        instance.category = object.spec.category;
        draws.push_back(instance);
    }
    return draws;
}

const ObjectScene::Object* ObjectScene::find(std::uint32_t object_id) const {
    if (object_id == 0 || object_id > objects_.size()) return nullptr;
    return &objects_[object_id - 1];
}

}  // namespace a4d
