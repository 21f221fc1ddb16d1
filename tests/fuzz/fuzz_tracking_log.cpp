// tracking.csv as --resume reads it back: what a run killed outright, or a damaged disk, leaves.
#include <vector>

#include "attention4d/engine/error.hpp"
#include "fuzz_input.hpp"
#include "tracking_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("tracking.csv", data, size);
    try {
        std::vector<a4d::app::TrackingRow> done;
        a4d::app::TrackingLog log = a4d::app::TrackingLog::resume(path, done);
        a4d::app::TrackingRow next;
        next.frame = done.size();
        next.status = "lost";
        log.append(next);
    } catch (const a4d::Error&) {
    }
    return 0;
}
