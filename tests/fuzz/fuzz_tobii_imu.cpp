// Tobii Pro Glasses 3 imudata(.gz) lines (accelerometer, gyroscope, magnetometer), gzip or plain.
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/imu_readers.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("imudata.gz", data, size);
    try {
        const std::vector<a4d::ImuSample> samples = a4d::read_all_imu(path, a4d::read_tobii_imu);
        (void)samples;
    } catch (const a4d::Error&) {
    }
    return 0;
}
