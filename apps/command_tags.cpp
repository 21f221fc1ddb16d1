#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/objects/tag_detector.hpp"
#include "attention4d/objects/tag_pose.hpp"
#include "commands.hpp"

namespace a4d::app {

namespace {

struct TagsOptions {
    std::string image, intrinsics, distortion, family = "tag36h11", transfer = "srgb";
    double tag_size = 0;
    float decimate = 1.0f;
    bool json = false;
};

std::vector<double> parse_distortion(const std::string& text) {
    std::istringstream in(text);
    std::vector<double> values;
    double v = 0;
    while (in >> v) values.push_back(v);
    if (!in.eof() || (values.size() != 4 && values.size() != 5 && values.size() != 8)) {
        throw Error("distortion must be 4, 5 or 8 OpenCV coefficients \"k1 k2 p1 p2 [k3 [k4 k5 k6]]\", got '" + text + "'");
    }
    return values;
}

void run_tags(const TagsOptions& o) {
    if (!std::filesystem::is_regular_file(o.image)) throw Error(o.image + ": no such image file");
    const cv::Mat grey = cv::imread(o.image, cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw Error(o.image + ": cannot read the image");
    CalibratedCamera camera;
    camera.intrinsics = parse_intrinsics(o.intrinsics, static_cast<std::uint32_t>(grey.cols), static_cast<std::uint32_t>(grey.rows));
    if (!o.distortion.empty()) camera.distortion = parse_distortion(o.distortion);
    if (!(o.tag_size > 0)) throw Error("--tag-size must be the tag's black square edge in metres, got " + std::to_string(o.tag_size));
    TagDetectorOptions detector_options;
    detector_options.family = o.family;
    detector_options.decimate = o.decimate;
    detector_options.transfer = transfer_curve_named(o.transfer, "--transfer");
    const TagDetector detector(detector_options);
    const auto detections = detector.detect(grey);

    nlohmann::json out = nlohmann::json::array();
    for (const TagDetection& d : detections) {
        const TagPose pose = estimate_tag_pose(d, camera, o.tag_size);
        const Eigen::Quaterniond q(pose.camera_from_tag.linear());
        const Eigen::Vector3d t = pose.camera_from_tag.translation();
        nlohmann::json corners = nlohmann::json::array();
        for (const Eigen::Vector2d& c : d.corners) corners.push_back({c.x(), c.y()});
        out.push_back({{"id", d.id},
                       {"family", o.family},
                       {"corners_px", corners},
                       {"centre_px", {d.centre.x(), d.centre.y()}},
                       {"hamming", d.hamming},
                       {"decision_margin", d.decision_margin},
                       {"linear_edges", d.linear_edges},
                       {"translation_m", {t.x(), t.y(), t.z()}},
                       {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
                       {"reprojection_rms_px", pose.reprojection_rms_px}});
        if (!o.json) {
            std::printf("tag %d (%s): centre (%.1f, %.1f) px, camera_from_tag t = (%.4f %.4f %.4f) m, q = (%.4f %.4f %.4f %.4f), "
                        "rms %.2f px, hamming %d\n",
                        d.id, o.family.c_str(), d.centre.x(), d.centre.y(), t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w(),
                        pose.reprojection_rms_px, d.hamming);
        }
    }
    if (o.json) {
        std::printf("%s\n", out.dump(2).c_str());
    } else {
        std::printf("%zu tag%s found in %s\n", detections.size(), detections.size() == 1 ? "" : "s", o.image.c_str());
    }
}

}  // namespace

void add_tags_command(CLI::App& app) {
    auto options = std::make_shared<TagsOptions>();
    auto* command = app.add_subcommand("tags", "Detects AprilTags in a photo and prints each one's id, corners and pose in the camera frame");
    command->add_option("--image", options->image, "photo to search (any format OpenCV reads)")->required();
    command->add_option("--intrinsics", options->intrinsics, "camera \"fx fy cx cy\" in pixels")->required();
    command->add_option("--distortion", options->distortion, "OpenCV distortion \"k1 k2 p1 p2 [k3 [k4 k5 k6]]\" (default: none)");
    command->add_option("--tag-size", options->tag_size, "edge of the tag's black square, metres")->required();
    command->add_option("--family", options->family, "tag family")->capture_default_str();
    command->add_option("--decimate", options->decimate, "find quads on an image this many times smaller (faster, misses small tags)")
        ->capture_default_str();
    command->add_option("--transfer", options->transfer, "how the image's values encode light: srgb (photos, video) or linear (for the corners' edge fit)")
        ->capture_default_str();
    command->add_flag("--json", options->json, "print a JSON array of detections");
    command->callback([options] { run_tags(*options); });
}

}  // namespace a4d::app
