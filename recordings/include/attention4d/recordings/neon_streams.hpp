// The binary streams of a Pupil Labs Neon native recording (the Companion app's folder, before
// any Cloud upload). Each stream is a pair of files: "<name> ps1.raw", fixed-size little-endian
// records whose fields its "<name>.dtype" lists (numpy's notation: [("x", "float32"), …],
// packed), and "<name> ps1.time", one int64 UTC nanosecond timestamp per record. Times come out
// in seconds after info.json's start_time, as the Pupil Cloud reader gives them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/recordings/event_readers.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/imu_readers.hpp"

namespace a4d {

// A .dtype file: each field's name, byte offset and type, and the record's size.
struct NeonRecordLayout {
    struct Field {
        std::string name, type;  // type: int8 … int64, uint8 … uint64, float32, float64
        std::size_t offset = 0, size = 0;
    };
    std::vector<Field> fields;
    std::size_t record_size = 0;

    // The field's offset; throws a4d::Error naming `dtype_file` when the layout has no such field
    // of that type.
    std::size_t offset_of(const std::string& name, const std::string& type, const std::string& dtype_file) const;
};
// Throws a4d::Error naming the file and the entry it cannot read.
NeonRecordLayout read_neon_dtype(const std::string& path);

// The gaze stream: "gaze ps1.raw" (x, y float32: pixels of the distorted scene image) with
// "gaze ps1.time"; a sample is valid when "worn ps1.raw" (uint8 a sample, when given) says worn and
// it lies in no blink of `blinks` (start, end in seconds). A .raw that ends inside a record (a
// recording cut short) has that record left out (truncated_last_line); a .time with fewer times
// than the .raw has records, or a worn stream with fewer flags, is an a4d::Error naming both.
struct NeonBlink {
    double start = 0, end = 0;
};
GazeReadStatistics read_neon_gaze(const std::string& raw, const std::string& time, const std::string& worn, const std::vector<NeonBlink>& blinks,
                                  std::int64_t start_time_ns, const GazeCallback& callback);

// "blinks ps1.raw" per blinks.dtype (start_timestamp_ns, end_timestamp_ns), seconds after the start.
std::vector<NeonBlink> read_neon_blinks(const std::string& raw, const std::string& dtype, std::int64_t start_time_ns);

// "imu ps1.raw" per imu.dtype (timestamp_ns, gyro_x … accel_z: deg/s and g, as Pupil Cloud's
// imu.csv), in the IMU's own axes, in SI units.
ImuReadStatistics read_neon_imu(const std::string& raw, const std::string& dtype, std::int64_t start_time_ns, const ImuCallback& callback);

// The timestamps of a .time file, in seconds after the start (the scene camera's frame times).
std::vector<double> read_neon_times(const std::string& path, std::int64_t start_time_ns);

// "event.txt" (one name a line) with "event.time" (int64 ns a line's event).
EventReadStatistics read_neon_events(const std::string& text, const std::string& time, std::int64_t start_time_ns, const EventCallback& callback);

// calibration.bin: version (uint8), the module's serial (6 bytes), then the scene camera's matrix
// (3x3 float64, row-major) and its 8 distortion coefficients (float64: OpenCV's rational model).
// Throws a4d::Error naming the file when it is shorter than that or its numbers are not a camera.
CalibratedCamera read_neon_calibration(const std::string& path, std::uint32_t width, std::uint32_t height);

}  // namespace a4d
