// A Pupil Cloud export whose info.json (the recording's start time, duration and device) is the
// input; world_timestamps.csv beside it, read as its frame times, is the input too.
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/recording.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    a4d::fuzz::write_input("pupil/info.json", data, size);
    a4d::fuzz::write_input("pupil/world_timestamps.csv", data, size);
    try {
        (void)a4d::open_recording((a4d::fuzz::scratch_folder() / "pupil").string())->frame_times();
    } catch (const a4d::Error&) {
    }
    return 0;
}
