// A recording rewritten in the layout of a Pupil Labs Neon native recording (neon_streams.hpp,
// docs/formats.md): info.json, calibration.bin (the recording's camera: its matrix and distortion,
// Brown's 5 coefficients as the rational model's first 5), the scene video as "Neon Scene Camera
// v1 ps1.mp4" with its .time, the gaze (float32 pixels; worn 0 where the gaze was invalid), the
// IMU turned into Neon's IMU axes, and the .dtype files. The project's synthetic recordings, whose
// truth is known, then go through the Neon reader as well as their own, and the runs can be
// compared. The Neon scene camera is 1600 × 1200: a recording of another size is refused.
#pragma once

#include <cstdint>
#include <string>

namespace a4d {

// Times are written as UTC nanoseconds from `start_time_ns` (info.json's start_time). Throws
// a4d::Error naming what cannot be read or written.
void write_neon_native_recording(const std::string& recording_folder, const std::string& out,
                                 std::int64_t start_time_ns = 1760000000000000000);

}  // namespace a4d
