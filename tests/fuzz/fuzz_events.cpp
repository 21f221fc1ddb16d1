// Recording events: Tobii eventdata(.gz) JSON lines and Pupil Cloud events.csv, each with and
// without the malformed-line handler (the same bytes through both readers).
#include "attention4d/core/error.hpp"
#include "attention4d/recordings/event_readers.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::size_t events = 0;
    const auto count = [&](const a4d::RecordingEvent&) { ++events; };
    const auto ignore = [](const std::string&) {};
    const std::string tobii = a4d::fuzz::write_input("eventdata.gz", data, size);
    try {
        a4d::read_tobii_events(tobii, count, ignore);
        a4d::read_tobii_events(tobii, count);
    } catch (const a4d::Error&) {
    }
    const std::string pupil = a4d::fuzz::write_input("events.csv", data, size);
    try {
        a4d::read_pupil_events(pupil, 1636035061000000000, count, ignore);
        a4d::read_pupil_events(pupil, 1636035061000000000, count);
    } catch (const a4d::Error&) {
    }
    return 0;
}
