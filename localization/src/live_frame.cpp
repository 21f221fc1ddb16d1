#include "attention4d/localization/live_frame.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

cv::Mat intrinsic_matrix(const PinholeIntrinsics& k) {
    return (cv::Mat_<double>(3, 3) << k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

}  // namespace

struct LiveFrameUndistorter::Maps {
    cv::Mat map1, map2;
};

LiveFrameUndistorter::LiveFrameUndistorter(const CalibratedCamera& camera, const PinholeIntrinsics& target)
    : camera_(camera), target_(target), maps_(new Maps) {
    (void)distort_normalized(camera.distortion, Eigen::Vector2d::Zero());  // throws for a wrong coefficient count
    // OpenCV's rectification maps: for each target pixel, where to sample the distorted frame.
    cv::initUndistortRectifyMap(intrinsic_matrix(camera.intrinsics), cv::Mat(camera.distortion), cv::Mat(), intrinsic_matrix(target),
                                cv::Size(static_cast<int>(target.width), static_cast<int>(target.height)), CV_32FC1,
                                maps_->map1, maps_->map2);
}

LiveFrameUndistorter::~LiveFrameUndistorter() { delete maps_; }

GreyImage LiveFrameUndistorter::undistort(const GreyImage& distorted) const {
    if (distorted.width != camera_.intrinsics.width || distorted.height != camera_.intrinsics.height) {
        throw Error("live frame is " + std::to_string(distorted.width) + "x" + std::to_string(distorted.height) +
                    ", the camera calibration is for " + std::to_string(camera_.intrinsics.width) + "x" +
                    std::to_string(camera_.intrinsics.height));
    }
    const cv::Mat source(static_cast<int>(distorted.height), static_cast<int>(distorted.width), CV_32FC1,
                         const_cast<float*>(distorted.pixels.data()));
    GreyImage out;
    out.width = target_.width;
    out.height = target_.height;
    out.pixels.resize(std::size_t(out.width) * out.height);
    cv::Mat destination(static_cast<int>(out.height), static_cast<int>(out.width), CV_32FC1, out.pixels.data());
    cv::remap(source, destination, maps_->map1, maps_->map2, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    return out;
}

GreyImage LiveFrameUndistorter::undistort(const std::uint8_t* pixels, std::uint32_t width, std::uint32_t height, int channels,
                                          std::size_t stride) const {
    if (channels != 1 && channels != 3 && channels != 4) throw Error("live frames must have 1, 3 or 4 channels");
    const cv::Mat frame(static_cast<int>(height), static_cast<int>(width), CV_8UC(channels), const_cast<std::uint8_t*>(pixels), stride);
    cv::Mat grey;
    if (channels == 1) grey = frame;
    else cv::cvtColor(frame, grey, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_RGBA2GRAY);
    GreyImage image;
    image.width = width;
    image.height = height;
    image.pixels.resize(std::size_t(width) * height);
    cv::Mat as_float(static_cast<int>(height), static_cast<int>(width), CV_32FC1, image.pixels.data());
    grey.convertTo(as_float, CV_32F, 1.0 / 255.0);
    return undistort(image);
}

}  // namespace a4d
