// A recording rewritten in Pupil Player's export layout (docs/formats.md): world.mp4 (the scene
// video, copied), world_timestamps.csv (the frame times), gaze_positions.csv (norm_pos with y up,
// confidence 1 for valid gaze and 0 for none) and camera.json (the recording's calibration, for
// --camera). The project's synthetic recordings, whose truth is known, then go through the Pupil
// Player reader as well as their own, and the two runs can be compared.
#pragma once

#include <string>

namespace a4d {

// Times are written on a Pupil clock whose zero lies `pupil_time_offset_s` before the recording's
// (Pupil time's zero is arbitrary, so the reader must not take it for the recording's start).
// Throws a4d::Error naming what cannot be read or written (a recording without a video).
void write_pupil_player_export(const std::string& recording_folder, const std::string& out, double pupil_time_offset_s = 1000.0);

}  // namespace a4d
