// Writes a Tobii Pro Glasses 2 segment folder from a Tobii Pro Glasses 3 recording, so recordings
// made here (a4d synth writes the G3 layout) go through the G2 reader as real segments do: the
// same gaze, IMU and scene video, only laid out as the G2 writes them (docs/formats.md).
#pragma once

#include <string>

namespace a4d {

// `tobii_g3_folder` → `out` (created): livedata.json.gz with a "pts" and a "vts" sync line at the
// video's start, one "gp" line per gaze sample ("s":1 where invalid) and an "ac" and a "gy" line
// per IMU sample, in time order; segment.json, recording.json and calibration.json;
// fullstream.mp4 a copy of the scene video; scene_camera.json with the G3 recording's camera.
// Times are written as device µs, 10 s ahead of the video clock (ts − vts = 10 000 000). The
// streams are held in memory while merged (meant for synthetic recordings). Throws a4d::Error
// naming what cannot be read or written.
void write_tobii_g2_segment(const std::string& tobii_g3_folder, const std::string& out);

}  // namespace a4d
