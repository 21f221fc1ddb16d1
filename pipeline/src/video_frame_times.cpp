#include "attention4d/pipeline/video_frame_times.hpp"

#include <opencv2/videoio.hpp>

#include "attention4d/core/error.hpp"

namespace a4d {

std::vector<double> video_frame_times(const Recording& recording) {
    std::vector<double> times = recording.frame_times();
    if (!times.empty()) return times;
    cv::VideoCapture video(recording.files().video, cv::CAP_FFMPEG);
    if (!video.isOpened()) throw Error(recording.files().video + ": cannot open the scene video (FFmpeg)");
    cv::Mat frame;
    while (video.grab()) {
        video.retrieve(frame);
        times.push_back(video.get(cv::CAP_PROP_POS_MSEC) * 1e-3);
    }
    return times;
}

}  // namespace a4d
