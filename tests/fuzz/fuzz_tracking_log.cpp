// tracking.csv as --resume reads it back: what a run killed outright, or a damaged disk, leaves.
#include <vector>

#include "attention4d/core/error.hpp"
#include "attention4d/pipeline/tracking_log.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("tracking.csv", data, size);
    try {
        std::vector<a4d::TrackingRow> done;
        a4d::TrackingLog log = a4d::TrackingLog::resume(path, done);
        a4d::TrackingRow next;
        next.frame = done.size();
        next.status = a4d::FrameStatus::lost;
        log.append(next);
    } catch (const a4d::Error&) {
    }
    return 0;
}
