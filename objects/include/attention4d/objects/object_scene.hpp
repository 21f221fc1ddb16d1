// The world at any moment: the static map and every object where its pose source puts it, as
// the draw list the ID pass renders (so gaze lookups, key frames and pictures all see the same
// scene). Objects come and go: one is drawn only inside its visible interval and while its
// source vouches for a pose.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "attention4d/engine/draw_list.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/gaze/aoi_labels.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/objects/joint_stream.hpp"
#include "attention4d/objects/object_config.hpp"
#include "attention4d/objects/pose_origin.hpp"
#include "attention4d/objects/pose_stream.hpp"
#include "attention4d/objects/pose_track.hpp"
#include "attention4d/objects/tag_detector.hpp"
#include "attention4d/objects/tag_pose.hpp"

namespace a4d {

class OffscreenRenderer;

// An object's pose at some time and how it was known.
struct ObjectPose {
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    PoseOrigin origin = PoseOrigin::fixed;
};

// One tag of a tag-tracked object seen in one frame: objects/tag_detections.csv's row.
struct TagObservation {
    double time = 0;
    std::uint32_t object_id = 0;
    TagDetection detection;       // corners as refined (detection.linear_edges: in linear light)
    Pose camera_from_tag = Pose::Identity();  // this tag's own pose (its four corners)
    double reprojection_rms_px = 0;           // of those corners
};

class ObjectScene {
public:
    // A tag's shortest edge, in pixels, above which the next frame's quads are searched at half
    // size: 16 px there, two pixels a cell of tag36h11, within what libapriltag finds.
    static constexpr double kDecimatingEdgePx = 32;
    // Frames between searches of the whole image. Between them, where the frame before saw the
    // objects' tags, the next is searched in a window around them (their box, widened on each
    // side by its own size and at least kWindowMarginShare of the image's larger side: with a
    // 90° field of view 13.5°, what a head turn of ~340°/s moves in a frame at 25 frames/s), and
    // in the whole image when the window finds fewer of them or would cover most of the image;
    // where it saw none, the whole image at half size (tags of kDecimatingEdgePx or more). So a
    // tag that comes into view away from the others is found within kWholeImageEvery frames, a
    // large one at once where no tag was in view.
    static constexpr double kWindowMarginShare = 0.15;
    static constexpr int kWholeImageEvery = 5;

    struct Object {
        ObjectSpec spec;
        ModelHandle model = 0;
        std::shared_ptr<const SceneData> data;
        std::uint32_t object_id = 0;  // 32-bit: any number of objects
        PoseTrack track;
        std::shared_ptr<JointTrack> joints;      // joints source
        std::size_t clip = 0;                    // animation source
        std::map<std::string, AoiLabels> aois;  // from its AOI file, by model name
    };

    // The map is instance 0 (object id 0, category map); `map` must have been added to `renderer`.
    ObjectScene(OffscreenRenderer& renderer, ModelHandle map);

    // Loads the object's model into the renderer and sets up its pose source: a fixed pose, a
    // pose stream (camera-frame lines through `camera_pose_at`), AprilTags (observe_frame), the
    // model's own animation clip, or a joint stream.
    // Returns its object id.
    std::uint32_t add(const ObjectSpec& spec, const CameraPoseAt& camera_pose_at = {});

    // AprilTag sources: detects the tags in a scene-camera frame taken at `time` from
    // `world_from_camera`, and adds each tag-tracked object's pose seen there to its track.
    // Every tag of such an object is kept in tag_observations(). Returns how many objects were seen.
    // Frame to frame: where the objects' tags were all large in the frame before (every edge
    // kDecimatingEdgePx or more), quads are searched on an image half the size (a quarter of the
    // pixels; corners are still refined on the whole one), and again at full size when that
    // finds fewer of them than the frame before did; between whole-image searches, in a window
    // around them (kWholeImageEvery).
    int observe_frame(double time, const cv::Mat& grey, const Eigen::Isometry3d& world_from_camera, const CalibratedCamera& camera);

    // observe_frame in its two halves, so that the detection can run while the frame tracks.
    // What a frame's tags say before the camera's pose is known: each tag-tracked object's
    // board in the camera, and each of its tags' own pose.
    struct FrameTags {
        struct Board {
            std::size_t object = 0;  // index into objects()
            TagPose pose;
            std::vector<TagPose> tags;  // of pose.fitted, each by its own corners
        };
        std::vector<Board> boards;
    };
    // Touches the detectors and their frame-to-frame state only: may run on another thread
    // while this scene is drawn or its poses are read, though never two at once.
    FrameTags detect_tags(const cv::Mat& grey, const CalibratedCamera& camera);
    // Adds the boards of a frame taken at `time` from `world_from_camera` to their tracks.
    // Returns how many objects were seen.
    int add_tags(double time, const FrameTags& tags, const Eigen::Isometry3d& world_from_camera);

    // The camera's pose from the tags of fixed objects (anchors: tags whose place in the map is
    // known) seen in a frame; nullopt when none is seen. The anchor seen with the most tags wins.
    std::optional<Eigen::Isometry3d> locate_camera(const cv::Mat& grey, const CalibratedCamera& camera) const;
    bool has_anchors() const;

    // Replaces each track by its smoothed copy where the spec asks for smoothing (after all
    // frames were observed).
    void smooth_tracks();

    // Map and objects as they are at `time` (skinned people in their pose of that time).
    DrawList draws_at(double time) const;
    // Gives `lookup` the AOI definitions of every object that has them (the entry named after
    // the object, else the file's only entry).
    void apply_aois(GazeCaster& lookup) const;
    // One object's pose at `time`, or nullopt when it is absent then.
    std::optional<Eigen::Isometry3d> pose_at(const Object& object, double time) const;
    // The same with how it was known: a tag track's origin (measured, interpolated, held,
    // predicted), else the source's (stream, fixed, animation, joints).
    std::optional<ObjectPose> located_at(const Object& object, double time) const;

    // Every tag of a tag-tracked object seen so far, in the order of the frames.
    const std::vector<TagObservation>& tag_observations() const { return tag_observations_; }

    const std::vector<Object>& objects() const { return objects_; }
    const Object* find(std::uint32_t object_id) const;

private:
    OffscreenRenderer& renderer_;
    DrawInstance map_;
    std::vector<Object> objects_;
    std::map<std::string, std::unique_ptr<TagDetector>> detectors_;  // by family and transfer curve
    // By detector, what its objects' tags were in the frame before: how many, the shortest edge,
    // the box around their corners; and the frames since the whole image was last searched (the
    // first frame's search is whole).
    struct LastSighting {
        std::size_t tags = 0;
        double shortest_edge_px = 0;
        cv::Rect2d box;
        int frames_since_whole = kWholeImageEvery;
    };
    std::map<std::string, LastSighting> last_sighting_;
    std::vector<TagObservation> tag_observations_;
};

}  // namespace a4d
