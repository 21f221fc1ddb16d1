#include "attention4d/recordings/event_readers.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/gzip_lines.hpp"

namespace a4d {

namespace {

// A bad line: to the callback when there is one (and skipped), else thrown.
void malformed(const Error& error, const MalformedLineCallback& on_malformed, EventReadStatistics& stats) {
    if (!on_malformed) throw error;
    ++stats.malformed_lines;
    on_malformed(error.what());
}

RecordingEvent tobii_event(const std::string& line, const GzipLines& lines) {
    const auto fail = [&](const std::string& problem) { return Error(lines.path() + ":" + std::to_string(lines.line_number()) + ": " + problem); };
    const nlohmann::json entry = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (entry.is_discarded() || !entry.is_object()) throw fail("not a JSON object");
    if (!entry.contains("timestamp") || !entry["timestamp"].is_number() || !std::isfinite(entry["timestamp"].get<double>())) {
        throw fail("no numeric \"timestamp\"");
    }
    if (!entry.contains("type") || !entry["type"].is_string()) throw fail("no \"type\" string");
    RecordingEvent event;
    event.time = entry["timestamp"].get<double>();
    event.type = entry["type"].get<std::string>();
    event.name = event.type;
    const nlohmann::json data = entry.value("data", nlohmann::json::object());
    if (event.type == "syncport") {
        if (!data.is_object() || !data.contains("direction") || !data["direction"].is_string() || !data.contains("value") ||
            !data["value"].is_number()) {
            throw fail("a syncport event without \"direction\" and a numeric \"value\"");
        }
        event.name = data["direction"].get<std::string>();
        event.value = data["value"].get<double>();
        if (!std::isfinite(*event.value)) throw fail("a syncport value that is not finite");
    } else if (!data.is_null() && !(data.is_object() && data.empty())) {
        event.detail = data.dump();
        // An API event (sent to the glasses by a study's software) is named by its tag.
        if (data.is_object() && data.contains("tag") && data["tag"].is_string() && !data["tag"].get<std::string>().empty()) {
            event.name = data["tag"].get<std::string>();
        }
    }
    return event;
}

}  // namespace

EventReadStatistics read_tobii_events(const std::string& path, const EventCallback& callback, const MalformedLineCallback& on_malformed) {
    GzipLines lines(path);
    EventReadStatistics stats;
    std::string line;
    while (lines.next(line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        ++stats.lines;
        RecordingEvent event;
        try {
            event = tobii_event(line, lines);
        } catch (const Error& error) {
            if (lines.last_line_unterminated()) {
                stats.truncated_last_line = true;
                break;
            }
            malformed(error, on_malformed, stats);
            continue;
        }
        ++stats.events;
        callback(event);
    }
    return stats;
}

EventReadStatistics read_pupil_events(const std::string& path, std::int64_t start_time_ns, const EventCallback& callback,
                                      const MalformedLineCallback& on_malformed) {
    CsvRows rows(path);
    const std::size_t time = rows.column("timestamp [ns]"), name = rows.column("name"), type = rows.column("type", /*required=*/false);
    EventReadStatistics stats;
    std::vector<std::string> fields;
    for (;;) {
        RecordingEvent event;
        try {
            if (!rows.next(fields)) break;
            ++stats.lines;
            event.time = rows.seconds_after(fields, time, start_time_ns);
            event.name = fields[name];
            event.type = type == CsvRows::kMissing ? std::string("event") : fields[type];
        } catch (const Error& error) {
            ++stats.lines;
            malformed(error, on_malformed, stats);
            continue;
        }
        ++stats.events;
        callback(event);
    }
    return stats;
}

}  // namespace a4d
