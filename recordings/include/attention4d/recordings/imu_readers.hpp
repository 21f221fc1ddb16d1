// IMU streams of the recording formats attention4d reads, converted to SI units in the IMU frame
// (attention4d/core/imu_sample.hpp). Each reader streams: samples go to a callback one at a time.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "attention4d/core/imu_sample.hpp"

namespace a4d {

struct ImuReadStatistics {
    std::uint64_t lines = 0;
    std::uint64_t samples = 0;             // accelerometer + gyroscope samples delivered
    std::uint64_t magnetometer_lines = 0;  // Tobii: magnetometer-only lines (not IMU samples)
    std::uint64_t other_lines = 0;         // valid lines of other types, skipped
    bool truncated_last_line = false;      // the file ends inside a line (a recording cut short)
    std::uint64_t skipped = 0;             // Tobii G2: gyroscope samples with no accelerometer either side, or "s" not 0
};

using ImuCallback = std::function<void(const ImuSample&)>;

// Tobii Pro Glasses 3 imudata.gz (JSON lines; m/s², deg/s). Throws a4d::Error naming the file
// and line for a malformed line, except an unterminated last line, which is counted and skipped.
ImuReadStatistics read_tobii_imu(const std::string& path, const ImuCallback& callback);

// EuRoC mav0/imu0/data.csv (ns, rad/s, m/s²). Throws a4d::Error naming the file and line.
ImuReadStatistics read_euroc_imu(const std::string& path, const ImuCallback& callback);

// Pupil Cloud imu.csv (timestamp [ns], gyro x/y/z [deg/s], acceleration x/y/z [g]; columns by
// name), times relative to `start_time_ns` (info.json), in the IMU's own axes. Throws a4d::Error
// naming the file, line and column.
ImuReadStatistics read_pupil_imu(const std::string& path, std::int64_t start_time_ns, const ImuCallback& callback);

// Convenience: everything in memory (tests, short recordings).
std::vector<ImuSample> read_all_imu(const std::string& path,
                                    ImuReadStatistics (*reader)(const std::string&, const ImuCallback&),
                                    ImuReadStatistics* statistics = nullptr);

}  // namespace a4d
