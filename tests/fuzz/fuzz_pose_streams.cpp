// Pose streams and joint streams (JSON lines), and the tracks built from a pose stream.
#include "attention4d/core/error.hpp"
#include "attention4d/objects/joint_stream.hpp"
#include "attention4d/objects/pose_stream.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("stream.jsonl", data, size);
    try {
        const std::vector<a4d::PoseStreamSample> samples = a4d::read_pose_stream(path);
        const a4d::PoseStreamTracks tracks =
            a4d::pose_stream_tracks(samples, [](double) { return std::optional<Eigen::Isometry3d>(Eigen::Isometry3d::Identity()); });
        (void)tracks;
    } catch (const a4d::Error&) {
    }
    try {
        const auto bodies = a4d::read_joint_stream(path);
        (void)bodies;
    } catch (const a4d::Error&) {
    }
    return 0;
}
