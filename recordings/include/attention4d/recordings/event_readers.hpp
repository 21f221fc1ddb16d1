// Events of a recording, on the gaze stream's clock: Tobii Pro Glasses 3's eventdata.gz (sync-port
// signals — {"type":"syncport","data":{"direction":"in"|"out","value":0|1}} — and events an
// application sent through the glasses' API) and Pupil Cloud's events.csv (recording.begin/end
// and the wearer's or researcher's annotations). `a4d process` writes them to events.csv beside
// the gaze rows, which is how a study aligns its other devices with the gaze.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "attention4d/recordings/gaze_readers.hpp"

namespace a4d {

struct RecordingEvent {
    double time = 0;            // seconds, the gaze stream's clock
    std::string type;           // Tobii: the line's "type" (syncport, event, …); Pupil: the type column
    std::string name;           // syncport: "in" or "out"; Pupil: the event's name; else the type
    std::optional<double> value;  // syncport: the signal's level (0 or 1)
    std::string detail;         // the rest of the event as compact JSON (Tobii; empty when none)
};

struct EventReadStatistics {
    std::uint64_t lines = 0;
    std::uint64_t events = 0;          // delivered
    std::uint64_t malformed_lines = 0;  // named through the callback and skipped
    bool truncated_last_line = false;   // the file ends inside a line (a recording cut short)
};

using EventCallback = std::function<void(const RecordingEvent&)>;

// Tobii eventdata.gz (JSON lines). A malformed line is named (file and line) through
// `on_malformed` and skipped; without one it throws a4d::Error.
EventReadStatistics read_tobii_events(const std::string& path, const EventCallback& callback, const MalformedLineCallback& on_malformed = {});

// Pupil Cloud events.csv (timestamp [ns], name, type; columns by name), times relative to
// `start_time_ns` (info.json). A malformed row is named through `on_malformed` and skipped;
// without one, and for a missing column, it throws a4d::Error naming the file.
EventReadStatistics read_pupil_events(const std::string& path, std::int64_t start_time_ns, const EventCallback& callback,
                                      const MalformedLineCallback& on_malformed = {});

}  // namespace a4d
