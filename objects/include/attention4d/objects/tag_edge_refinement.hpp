// A tag's corners refined in linear light. Video is gamma-encoded (sRGB for 8-bit cameras), but
// a lens and a moving sensor blur light, not code values: the half-way point of a blurred
// dark-to-light step in encoded values lies on the dark side of the true edge, so a detector that
// finds edges in the encoded image sees every tag a fraction of a pixel too small — the same
// fraction at every distance, a depth bias of a percent or two. Here the image is decoded to
// linear light, intensity profiles are taken across each of the four outer edges of the black
// border, a blurred step (levels, position, tilt, width) is fitted to each edge's profiles, and
// the corners are the intersections of the four fitted lines: for any symmetric blur the step's
// centre is the true edge.
#pragma once

#include <opencv2/core/mat.hpp>

#include "attention4d/objects/tag_detector.hpp"
#include "attention4d/objects/transfer_curve.hpp"

namespace a4d {

struct EdgeRefinementResult {
    bool refined = false;       // false: the detection was left as it was
    double mean_shift_px = 0;   // mean distance the corners moved
    double blur_sigma_px = 0;   // the fitted steps' mean width (a Gaussian's sigma)
};

// Refines `detection` in place from `linear` (linear_light's image) when its black border sits
// on a lighter margin (`border_cells` cells across the black square) and every edge fits; tags too
// small (under two pixels a cell), cut by the image's edge, without contrast, or whose fit moves
// an edge by more than half a cell are left as the detector found them.
EdgeRefinementResult refine_tag_edges(const cv::Mat& linear, int border_cells, TagDetection& detection);

}  // namespace a4d
