// A scene video's container tables (MP4 / QuickTime: moov, moof) as mp4_frame_times reads them.
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/mp4_frame_times.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        (void)a4d::mp4_frame_times(a4d::fuzz::write_input("scenevideo.mp4", data, size));
    } catch (const a4d::Error&) {
    }
    return 0;
}
