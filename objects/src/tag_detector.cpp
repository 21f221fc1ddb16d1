#include "attention4d/objects/tag_detector.hpp"

#include <algorithm>

#include <apriltag.h>

#include "attention4d/core/error.hpp"
#include "attention4d/core/parallel_for.hpp"
#include "attention4d/objects/tag_edge_refinement.hpp"

namespace a4d {

TagDetector::TagDetector(const TagDetectorOptions& options) : options_(options), family_(options.family) {
    if (options.max_hamming < 0 || options.max_hamming > 3) {
        throw Error("AprilTag detector: max_hamming must be 0..3, got " + std::to_string(options.max_hamming));
    }
    if (!(options.decimate >= 1.0f)) throw Error("AprilTag detector: decimate must be at least 1");
    detector_ = apriltag_detector_create();
    apriltag_detector_add_family_bits(detector_, family_.get(), options.max_hamming);
    detector_->quad_decimate = options.decimate;
    detector_->quad_sigma = options.blur_sigma;
    detector_->refine_edges = options.refine_edges;
    detector_->decode_sharpening = options.decode_sharpening;
    detector_->nthreads = std::max(1, options.threads);
}

TagDetector::~TagDetector() {
    if (detector_) apriltag_detector_destroy(detector_);
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& grey, float decimate) const {
    if (!(decimate >= 1.0f)) throw Error("AprilTag detector: decimate must be at least 1");
    detector_->quad_decimate = decimate;
    std::vector<TagDetection> out;
    try {
        out = detect(grey);
    } catch (...) {
        detector_->quad_decimate = options_.decimate;
        throw;
    }
    detector_->quad_decimate = options_.decimate;
    return out;
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& grey, const cv::Rect& window, float decimate) const {
    if (window.empty() || (window & cv::Rect(0, 0, grey.cols, grey.rows)) != window)
        throw Error("AprilTag detector: the search window is empty or not inside the image");
    std::vector<TagDetection> out = detect(grey(window), decimate);
    const Eigen::Vector2d origin(window.x, window.y);
    for (TagDetection& d : out) {
        for (Eigen::Vector2d& corner : d.corners) corner += origin;
        d.centre += origin;
    }
    return out;  // the same order: a shift keeps the centres' order along x
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& grey) const {
    if (grey.empty() || grey.type() != CV_8UC1) {
        throw Error("AprilTag detector: needs an 8-bit single-channel image");
    }
    // libapriltag reads the pixels in place through its own image header.
    image_u8_t image{grey.cols, grey.rows, static_cast<std::int32_t>(grey.step[0]), const_cast<std::uint8_t*>(grey.ptr<std::uint8_t>())};
    zarray_t* found = apriltag_detector_detect(detector_, &image);
    std::vector<TagDetection> out;
    for (int i = 0; i < zarray_size(found); ++i) {
        apriltag_detection_t* d = nullptr;
        zarray_get(found, i, &d);
        TagDetection t;
        t.id = d->id;
        t.hamming = d->hamming;
        t.decision_margin = d->decision_margin;
        // libapriltag's pixel coordinates put the first pixel's corner at 0: shift to centres.
        for (int c = 0; c < 4; ++c) t.corners[static_cast<std::size_t>(c)] = {d->p[c][0] - 0.5, d->p[c][1] - 0.5};
        t.centre = {d->c[0] - 0.5, d->c[1] - 0.5};
        out.push_back(t);
    }
    apriltag_detections_destroy(found);
    // Families whose black border lies inside a white margin (not the reversed-border ones).
    if (options_.linear_edges && !out.empty() && !family_.get()->reversed_border) {
        const cv::Mat linear = linear_light(grey, options_.transfer);
        // Each tag's fit on its own core (a few milliseconds a tag; the frame loop waits on them).
        parallel_for(out.size(), [&](std::size_t i) { out[i].linear_edges = refine_tag_edges(linear, family_.border_cells(), out[i]).refined; });
    }
    std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) {
        return a.id != b.id ? a.id < b.id : a.centre.x() < b.centre.x();
    });
    return out;
}

}  // namespace a4d
