#include "attention4d/pipeline/video_frame_times.hpp"

#include <algorithm>

#include <opencv2/videoio.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/mp4_frame_times.hpp"

namespace a4d {

std::vector<double> listed_frame_times(const Recording& recording, std::vector<std::string>* warnings) {
    std::vector<double> times = recording.frame_times();
    if (!times.empty() || recording.files().video.empty()) return times;
    const std::string& video = recording.files().video;
    try {
        std::optional<std::vector<double>> listed = mp4_frame_times(video);
        if (!listed) return {};
        // Two frames presented at one time cannot be told apart by time: the tables are wrong.
        if (std::adjacent_find(listed->begin(), listed->end()) != listed->end()) {
            throw Error(video + ": two frames have the same presentation time in the container's tables");
        }
        return std::move(*listed);
    } catch (const Error& e) {
        if (warnings) warnings->push_back(std::string(e.what()) + ": frame times are the decoder's instead (wrong at the end of a video with B-frames)");
        return {};
    }
}

std::vector<double> video_frame_times(const Recording& recording) {
    std::vector<double> times = listed_frame_times(recording);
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
