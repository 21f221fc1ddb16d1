// A video's frame times from its container, the way a player presents them: the presentation
// (composition) timestamps of the first video track of an MP4 / QuickTime file (ISO BMFF), read
// from its sample tables — decode durations (stts, or the fragments' trun/tfhd/trex), composition
// offsets (ctts, trun), the edit list (elst) and the track's timescale (mdhd) — without decoding
// a frame.
//
// Why not the decoder's own clock: with B-frames (libx264's default, what re-encoded videos have)
// frames come out of the decoder later than their packets went in, and at the stream's end
// OpenCV's CAP_PROP_POS_MSEC reports 0 for the frames still held in the decoder; on
// variable-frame-rate video a count times a rate is wrong everywhere. The tables are exact.
//
// Times are seconds from the first presented frame (what FFmpeg reports relative to the stream's
// start time), sorted: the i-th of them is the time of the i-th frame a decoder returns.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace a4d {

// nullopt when `path` is not an ISO BMFF / QuickTime file or has no video track (another
// container: the caller falls back to the decoder's times). Throws a4d::Error naming the file and
// the box when the file is one but its tables are damaged (a box running past its parent, counts
// that disagree, a timescale of 0).
std::optional<std::vector<double>> mp4_frame_times(const std::string& path);

// The same, from the file's bytes (the fuzz harness and tests); `name` is used in errors.
std::optional<std::vector<double>> mp4_frame_times_from_bytes(const std::string& bytes, const std::string& name);

}  // namespace a4d
