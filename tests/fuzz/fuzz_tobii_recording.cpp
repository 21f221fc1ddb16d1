// A Tobii Pro Glasses 3 folder whose recording.g3 (the JSON with the scene camera's calibration,
// the file names and the duration) is the input.
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/recording.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    a4d::fuzz::write_input("tobii/recording.g3", data, size);
    try {
        (void)a4d::open_recording((a4d::fuzz::scratch_folder() / "tobii").string());
    } catch (const a4d::Error&) {
    }
    return 0;
}
