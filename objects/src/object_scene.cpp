#include "attention4d/objects/object_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <thread>

#include "attention4d/core/error.hpp"
#include "attention4d/core/usable_cores.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/objects/tag_pose.hpp"

namespace a4d {

namespace {

// The detector an object's tags need. libapriltag's own threads over every core: the frame loop
// waits on the detection (measured at 640×360 with the board in view: 45 ms a frame on one thread).
TagDetectorOptions detector_options(const PoseSourceSpec& pose) {
    TagDetectorOptions options;
    options.family = pose.family;
    options.transfer = pose.transfer;
    options.threads = static_cast<int>(usable_cores());
    return options;
}

// The tags of an object as a board whose frame is the object's: each placed by its object_from_tag.
TagBoard board_of(const PoseSourceSpec& pose) {
    TagBoard board;
    board.tag_size = pose.tag_size;
    for (const TagMount& mount : pose.tags) board.board_from_tag[mount.id] = mount.object_from_tag;
    return board;
}

// The window a frame's tags are searched in first: the box of the frame before's, widened on
// each side by its size and at least margin_share of the image's larger side, inside the image;
// none where that would cover most of the image.
std::optional<cv::Rect> window_around(const cv::Rect2d& box, const cv::Size& image, double margin_share) {
    const double margin = std::max({box.width, box.height, margin_share * std::max(image.width, image.height)});
    const cv::Rect widened(cv::Point(static_cast<int>(std::floor(box.x - margin)), static_cast<int>(std::floor(box.y - margin))),
                           cv::Point(static_cast<int>(std::ceil(box.x + box.width + margin)), static_cast<int>(std::ceil(box.y + box.height + margin))));
    const cv::Rect window = widened & cv::Rect(0, 0, image.width, image.height);
    if (window.area() <= 0 || window.area() > 0.6 * image.area()) return std::nullopt;
    return window;
}

// Objects of one family and encoding share a detector.
std::string detector_key(const PoseSourceSpec& pose) { return pose.family + "/" + to_string(pose.transfer); }

}  // namespace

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
    object.track = PoseTrack(spec.pose.max_gap_s, spec.pose.source == ObjectPoseSource::apriltag ? spec.pose.predict_s : 0.0);
    if (!spec.aoi_file.empty()) {
        object.aois = read_aoi_file(spec.aoi_file);
        for (const auto& [name, labels] : object.aois) labels.check_against(*object.data, spec.aoi_file);
    }
    switch (spec.pose.source) {
    case ObjectPoseSource::fixed:
        if (!spec.pose.tags.empty() && !detectors_.count(detector_key(spec.pose))) {
            detectors_[detector_key(spec.pose)] = std::make_unique<TagDetector>(detector_options(spec.pose));
        }
        break;
    case ObjectPoseSource::stream: {
        const PoseStreamTracks streams = pose_stream_tracks(read_pose_stream(spec.pose.stream_file), camera_pose_at, spec.pose.max_gap_s);
        const auto found = streams.tracks.find(spec.pose.stream_object);
        if (found == streams.tracks.end()) {
            throw Error(spec.pose.stream_file + ": no pose of object '" + spec.pose.stream_object + "' (for object '" + spec.name + "')");
        }
        object.track = spec.pose.smoothing_s > 0 ? found->second.smoothed(spec.pose.smoothing_s) : found->second;
        break;
    }
    case ObjectPoseSource::animation: {
        if (object.data->animations.empty()) throw Error(spec.name + ": " + spec.model + " has no animation clips");
        if (spec.pose.clip.empty()) break;
        bool found = false;
        for (std::size_t a = 0; a < object.data->animations.size(); ++a) {
            if (object.data->animations[a].name == spec.pose.clip || std::to_string(a) == spec.pose.clip) {
                object.clip = a;
                found = true;
                break;
            }
        }
        if (!found) {
            std::string known;
            for (const Animation& a : object.data->animations) known += (known.empty() ? "" : ", ") + ("'" + a.name + "'");
            throw Error(spec.name + ": " + spec.model + " has no clip '" + spec.pose.clip + "' (its clips: " + known + ")");
        }
        break;
    }
    case ObjectPoseSource::joints: {
        auto streams = read_joint_stream(spec.pose.stream_file);
        const auto found = streams.find(spec.pose.stream_object);
        if (found == streams.end()) {
            throw Error(spec.pose.stream_file + ": no body of object '" + spec.pose.stream_object + "' (for object '" + spec.name + "')");
        }
        object.joints = std::make_shared<JointTrack>(std::move(found->second), *object.data, camera_pose_at, spec.pose.max_gap_s,
                                                     spec.pose.stream_file);
        break;
    }
    case ObjectPoseSource::apriltag:
        if (!detectors_.count(detector_key(spec.pose))) {
            detectors_[detector_key(spec.pose)] = std::make_unique<TagDetector>(detector_options(spec.pose));
        }
        break;
    }
    objects_.push_back(std::move(object));
    return objects_.back().object_id;
}

int ObjectScene::observe_frame(double time, const cv::Mat& grey, const Eigen::Isometry3d& world_from_camera,
                               const CalibratedCamera& camera) {
    return add_tags(time, detect_tags(grey, camera), world_from_camera);
}

ObjectScene::FrameTags ObjectScene::detect_tags(const cv::Mat& grey, const CalibratedCamera& camera) {
    std::map<std::string, std::vector<TagDetection>> found;  // by detector
    for (const auto& entry : detectors_) {
        const std::string& key = entry.first;  // a named reference, not a binding: lambdas capture it (clang 14)
        const TagDetector& detector = *entry.second;
        // The tags of this detector's objects among its detections: how many, the shortest edge,
        // their box.
        const auto sighting = [&](const std::vector<TagDetection>& detections) {
            LastSighting seen;
            seen.shortest_edge_px = std::numeric_limits<double>::infinity();
            double left = std::numeric_limits<double>::infinity(), top = left, right = -left, bottom = -left;
            for (const TagDetection& d : detections) {
                const bool ours = std::any_of(objects_.begin(), objects_.end(), [&](const Object& o) {
                    return o.spec.pose.source == ObjectPoseSource::apriltag && detector_key(o.spec.pose) == key &&
                           std::any_of(o.spec.pose.tags.begin(), o.spec.pose.tags.end(), [&](const TagMount& m) { return m.id == d.id; });
                });
                if (!ours) continue;
                ++seen.tags;
                for (std::size_t c = 0; c < 4; ++c) {
                    seen.shortest_edge_px = std::min(seen.shortest_edge_px, (d.corners[c] - d.corners[(c + 1) % 4]).norm());
                    left = std::min(left, d.corners[c].x()), right = std::max(right, d.corners[c].x());
                    top = std::min(top, d.corners[c].y()), bottom = std::max(bottom, d.corners[c].y());
                }
            }
            if (seen.tags > 0) seen.box = cv::Rect2d(left, top, right - left, bottom - top);
            return seen;
        };
        const LastSighting before = last_sighting_[key];
        const bool large = before.tags > 0 && before.shortest_edge_px >= kDecimatingEdgePx;
        const bool whole_due = before.frames_since_whole + 1 >= kWholeImageEvery;
        std::vector<TagDetection> detections;
        LastSighting now;
        bool done = false;  // without the whole image's search
        if (!whole_due && before.tags > 0) {
            if (const std::optional<cv::Rect> window = window_around(before.box, grey.size(), kWindowMarginShare)) {
                detections = detector.detect(grey, *window, large ? 2.0f : 1.0f);
                now = sighting(detections);
                done = now.tags >= before.tags;
            }
        } else if (!whole_due) {
            detections = detector.detect(grey, 2.0f);  // nothing seen the frame before: large tags only
            now = sighting(detections);
            done = true;
        }
        if (!done) {
            detections.clear();
            if (large) {
                detections = detector.detect(grey, 2.0f);
                now = sighting(detections);
            }
            if (now.tags < before.tags || detections.empty()) {
                detections = detector.detect(grey);
                now = sighting(detections);
            }
        }
        now.frames_since_whole = done ? before.frames_since_whole + 1 : 0;
        last_sighting_[key] = now;
        found[key] = std::move(detections);
    }
    FrameTags tags;
    for (std::size_t index = 0; index < objects_.size(); ++index) {
        const Object& object = objects_[index];
        if (object.spec.pose.source != ObjectPoseSource::apriltag) continue;
        const TagBoard board = board_of(object.spec.pose);
        auto pose = estimate_board_pose(found[detector_key(object.spec.pose)], board, camera);
        if (!pose) continue;
        FrameTags::Board seen{index, std::move(*pose), {}};
        // The tags the board's pose was fitted to (not another tag in view with one of its ids).
        for (const TagDetection& detection : seen.pose.fitted) seen.tags.push_back(estimate_tag_pose(detection, camera, board.tag_size));
        tags.boards.push_back(std::move(seen));
    }
    return tags;
}

int ObjectScene::add_tags(double time, const FrameTags& tags, const Eigen::Isometry3d& world_from_camera) {
    for (const FrameTags::Board& board : tags.boards) {
        Object& object = objects_.at(board.object);
        for (std::size_t t = 0; t < board.tags.size(); ++t) {
            tag_observations_.push_back(
                {time, object.object_id, board.pose.fitted[t], board.tags[t].camera_from_tag, board.tags[t].reprojection_rms_px});
        }
        // Confidence falls with the corners' misfit (a pixel of rms halves it).
        object.track.add(time, world_from_camera * board.pose.camera_from_tag, 1.0 / (1.0 + board.pose.reprojection_rms_px));
    }
    return static_cast<int>(tags.boards.size());
}

bool ObjectScene::has_anchors() const {
    return std::any_of(objects_.begin(), objects_.end(), [](const Object& o) {
        return o.spec.pose.source == ObjectPoseSource::fixed && !o.spec.pose.tags.empty();
    });
}

std::optional<Eigen::Isometry3d> ObjectScene::locate_camera(const cv::Mat& grey, const CalibratedCamera& camera) const {
    std::map<std::string, std::vector<TagDetection>> found;
    std::optional<Eigen::Isometry3d> best;
    int best_tags = 0;
    for (const Object& object : objects_) {
        if (object.spec.pose.source != ObjectPoseSource::fixed || object.spec.pose.tags.empty()) continue;
        const std::string key = detector_key(object.spec.pose);
        if (!found.count(key)) found[key] = detectors_.at(key)->detect(grey);
        const auto pose = estimate_board_pose(found[key], board_of(object.spec.pose), camera);
        if (!pose || pose->tags_used <= best_tags) continue;
        // world_from_camera = world_from_object · object_from_camera.
        best = object.spec.pose.world_from_object * pose->camera_from_tag.inverse();
        best_tags = pose->tags_used;
    }
    return best;
}

void ObjectScene::smooth_tracks() {
    for (Object& object : objects_) {
        if (object.spec.pose.source == ObjectPoseSource::apriltag && object.spec.pose.smoothing_s > 0) {
            object.track = object.track.smoothed(object.spec.pose.smoothing_s);
        }
    }
}

std::optional<Eigen::Isometry3d> ObjectScene::pose_at(const Object& object, double time) const {
    const auto located = located_at(object, time);
    if (!located) return std::nullopt;
    return located->world_from_object;
}

std::optional<ObjectPose> ObjectScene::located_at(const Object& object, double time) const {
    if (object.spec.visible && (time < object.spec.visible->first || time > object.spec.visible->second)) return std::nullopt;
    switch (object.spec.pose.source) {
    case ObjectPoseSource::fixed: return ObjectPose{object.spec.pose.world_from_object, PoseOrigin::fixed};
    case ObjectPoseSource::animation: return ObjectPose{object.spec.pose.world_from_object, PoseOrigin::animation};
    case ObjectPoseSource::joints: {
        const auto body = object.joints->at(time);
        if (!body) return std::nullopt;
        return ObjectPose{body->world_from_object, PoseOrigin::joints};
    }
    case ObjectPoseSource::stream: {
        const auto pose = object.track.at(time);
        if (!pose) return std::nullopt;
        return ObjectPose{*pose, PoseOrigin::stream};
    }
    case ObjectPoseSource::apriltag: break;
    }
    const auto pose = object.track.sample_at(time);
    if (!pose) return std::nullopt;
    return ObjectPose{pose->world_from_object, pose->origin};
}

namespace {

// The clip time of an animation source at a recording time.
double clip_time(const PoseSourceSpec& pose, double duration, double time) {
    const double t = (time - pose.start_s) * pose.speed;
    if (!pose.loop || duration <= 0) return std::clamp(t, 0.0, duration);
    return t - duration * std::floor(t / duration);
}

}  // namespace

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
        if (object.spec.pose.source == ObjectPoseSource::animation) {
            const double duration = object.data->animations[object.clip].duration;
            instance.pose = pose_model(*object.data, animated_locals(*object.data, object.clip, clip_time(object.spec.pose, duration, time)));
        } else if (object.spec.pose.source == ObjectPoseSource::joints) {
            instance.pose = pose_model(*object.data, object.joints->at(time)->locals);
        }
        draws.push_back(instance);
    }
    return draws;
}

void ObjectScene::apply_aois(GazeCaster& lookup) const {
    for (const Object& object : objects_) {
        if (object.spec.aois_from_node_names) lookup.set_aois(object.model, aois_from_node_names(*object.data));
        if (object.aois.empty()) continue;
        const auto named = object.aois.find(object.spec.name);
        if (named != object.aois.end()) {
            lookup.set_aois(object.model, named->second);
        } else if (object.aois.size() == 1) {
            lookup.set_aois(object.model, object.aois.begin()->second);
        } else {
            throw Error(object.spec.aoi_file + ": has no entry for '" + object.spec.name + "' among several models");
        }
    }
}

const ObjectScene::Object* ObjectScene::find(std::uint32_t object_id) const {
    if (object_id == 0 || object_id > objects_.size()) return nullptr;
    return &objects_[object_id - 1];
}

}  // namespace a4d
