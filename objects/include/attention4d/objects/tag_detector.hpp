// AprilTag detection in a greyscale image (Debian's libapriltag): ids, corners to sub-pixel
// accuracy and decoding quality. Poses are tag_pose.hpp's business.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "attention4d/objects/tag_family.hpp"
#include "attention4d/objects/transfer_curve.hpp"

struct apriltag_detector;

namespace a4d {

struct TagDetectorOptions {
    std::string family = "tag36h11";
    float decimate = 1.0f;      // quad detection on an image this many times smaller (faster, loses small tags;
                                // edges are refined on the full image either way)
    float blur_sigma = 0.0f;    // Gaussian blur before quad detection (noisy images)
    bool refine_edges = true;   // snap quad edges to strong gradients (sub-pixel corners)
    double decode_sharpening = 0.25;  // sharpening of the decoded bits (small, blurry tags)
    int threads = 1;
    int max_hamming = 2;        // bit errors corrected and accepted (libapriltag's choice; 3 costs much memory)
    // The corners once more, from the outer edges fitted in linear light (tag_edge_refinement.hpp):
    // libapriltag finds edges in the encoded values, which on blurred video puts them a fraction
    // of a pixel inside the tag (tags look small, poses far).
    bool linear_edges = true;
    TransferCurve transfer = TransferCurve::srgb;  // how the image's values encode light
};

struct TagDetection {
    int id = 0;
    int hamming = 0;             // bits corrected
    double decision_margin = 0;  // decoding confidence (small tags mainly)
    // Corners in pixel coordinates (centres of pixels at integers), in libapriltag's order: the
    // tag's (-1, 1), (1, 1), (1, -1), (-1, -1) in its own frame (x right, y down as printed),
    // counter-clockwise in the image.
    std::array<Eigen::Vector2d, 4> corners;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    bool linear_edges = false;  // the corners came from the linear-light edge fit (else libapriltag's)
};

class TagDetector {
public:
    explicit TagDetector(const TagDetectorOptions& options = {});
    ~TagDetector();
    TagDetector(const TagDetector&) = delete;
    TagDetector& operator=(const TagDetector&) = delete;

    // Every tag of the family found in an 8-bit greyscale image, sorted by id (then x).
    std::vector<TagDetection> detect(const cv::Mat& grey) const;
    // The same with quads found on an image `decimate` times smaller this once (corners are
    // refined on the full image either way). Not for two threads at once on one detector.
    std::vector<TagDetection> detect(const cv::Mat& grey, float decimate) const;
    // The same within `window` of the image alone (quads found and corners refined there), the
    // corners and centres given in the whole image's pixel coordinates.
    std::vector<TagDetection> detect(const cv::Mat& grey, const cv::Rect& window, float decimate) const;
    const TagFamily& family() const { return family_; }

private:
    TagDetectorOptions options_;
    TagFamily family_;
    apriltag_detector* detector_ = nullptr;
};

}  // namespace a4d
