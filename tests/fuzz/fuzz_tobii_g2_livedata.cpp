// Tobii Pro Glasses 2 livedata.json(.gz) lines, gzip-compressed or plain: the sync-line scan, the
// gaze stream with the malformed-line handler a4d process uses (every "gp" line comes out, as a
// sample or as a malformed one) and strict, and the accelerometer–gyroscope pairing.
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/tobii_g2_streams.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("livedata.json.gz", data, size);
    std::size_t samples = 0;
    std::int64_t offset = 0;
    try {
        offset = a4d::read_tobii_g2_video_offset_us(path).value_or(0);
    } catch (const a4d::Error&) {
    }
    try {
        a4d::read_tobii_g2_gaze(path, offset, 1920, 1080, [&](const a4d::GazeSample&) { ++samples; }, [](const std::string&) {});
        a4d::read_tobii_g2_gaze(path, offset, 1920, 1080, [&](const a4d::GazeSample&) { ++samples; });  // strict: throws on the first bad line
    } catch (const a4d::Error&) {
    }
    try {
        a4d::read_tobii_g2_imu(path, offset, [&](const a4d::ImuSample&) { ++samples; });
    } catch (const a4d::Error&) {
    }
    return 0;
}
