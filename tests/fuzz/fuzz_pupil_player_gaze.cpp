// Pupil Player gaze_positions.csv (gaze_timestamp, world_index, confidence, norm_pos_x/y), with
// and without the malformed-line handler.
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("gaze_positions.csv", data, size);
    std::size_t samples = 0;
    try {
        a4d::read_pupil_player_gaze(path, 65.300018, 1088, 1080, [&](const a4d::GazeSample&) { ++samples; }, [](const std::string&) {});
        a4d::read_pupil_player_gaze(path, 65.300018, 1088, 1080, [&](const a4d::GazeSample&) { ++samples; });
    } catch (const a4d::Error&) {
    }
    return 0;
}
