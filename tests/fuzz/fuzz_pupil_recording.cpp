// A Pupil Cloud export whose info.json (the recording's start time, duration and device) is the
// input; world_timestamps.csv beside it, read through read_frame_times, is the input too.
#include "attention4d/engine/error.hpp"
#include "attention4d/recordings/recording_folder.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    a4d::fuzz::write_input("pupil/info.json", data, size);
    a4d::fuzz::write_input("pupil/world_timestamps.csv", data, size);
    try {
        const a4d::RecordingFolder recording = a4d::open_recording((a4d::fuzz::scratch_folder() / "pupil").string());
        (void)a4d::read_frame_times(recording);
    } catch (const a4d::Error&) {
    }
    return 0;
}
