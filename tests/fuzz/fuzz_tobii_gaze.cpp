// Tobii Pro Glasses 3 gazedata(.gz) lines, gzip-compressed or plain, with the malformed-line
// handler a4d process uses (every line comes out, as a sample or as a malformed one).
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("gazedata.gz", data, size);
    std::size_t samples = 0;
    try {
        a4d::read_tobii_gaze(path, 1920, 1080, [&](const a4d::GazeSample&) { ++samples; }, [](const std::string&) {});
        a4d::read_tobii_gaze(path, 1920, 1080, [&](const a4d::GazeSample&) { ++samples; });  // strict: throws on the first bad line
    } catch (const a4d::Error&) {
    }
    return 0;
}
