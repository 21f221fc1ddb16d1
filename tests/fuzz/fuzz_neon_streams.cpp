// A Neon native recording's binary streams: the input as a record layout (.dtype, text), as the
// gaze stream and its timestamps (.raw/.time: the same bytes both), as an IMU stream read with the
// real layout, and as calibration.bin.
#include <filesystem>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/neon_streams.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string dtype = a4d::fuzz::write_input("fuzz.dtype", data, size);
    const std::string raw = a4d::fuzz::write_input("fuzz ps1.raw", data, size);
    const std::string time = a4d::fuzz::write_input("fuzz ps1.time", data, size);
    static const std::string imu_layout = R"([("timestamp_ns", "int64"), ("gyro_x", "float32"), ("gyro_y", "float32"), ("gyro_z", "float32"),
        ("accel_x", "float32"), ("accel_y", "float32"), ("accel_z", "float32")])";
    const std::string imu_dtype = a4d::fuzz::write_input("imu.dtype", reinterpret_cast<const std::uint8_t*>(imu_layout.data()), imu_layout.size());
    std::size_t seen = 0;
    const auto attempt = [&](const auto& read) {
        try {
            read();
        } catch (const a4d::Error&) {
        }
    };
    attempt([&] { (void)a4d::read_neon_dtype(dtype); });
    attempt([&] { a4d::read_neon_gaze(raw, time, raw, {{0.5, 1.0}}, 1760676788219000000, [&](const a4d::GazeSample&) { ++seen; }); });
    attempt([&] { a4d::read_neon_imu(raw, imu_dtype, 0, [&](const a4d::ImuSample&) { ++seen; }); });
    attempt([&] { (void)a4d::read_neon_times(time, -1); });
    attempt([&] { (void)a4d::read_neon_calibration(raw, 1600, 1200); });
    return 0;
}
