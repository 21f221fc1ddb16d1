#include "attention4d/recordings/gaze_readers.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <vector>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/gzip_lines.hpp"
#include "json_line_fields.hpp"

namespace a4d {

namespace {

using json_lines::fail;
using json_lines::line_type;

// A line that failed: rethrown without a handler; with one, reported and delivered as a
// malformed sample at the previous sample's time.
void malformed_line(const Error& error, std::uint64_t line, double previous_time, const MalformedLineCallback& on_malformed,
                    const GazeCallback& callback, GazeReadStatistics& stats) {
    if (!on_malformed) throw error;
    on_malformed(error.what());
    GazeSample sample;
    sample.time = previous_time;
    sample.source_line = line;
    sample.malformed = true;
    ++stats.malformed;
    ++stats.samples;
    callback(sample);
}

double pupil_of(const nlohmann::json& eye) {
    if (!eye.is_object() || !eye.contains("pupildiameter") || !eye["pupildiameter"].is_number()) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return eye["pupildiameter"].get<double>();
}

bool eye_present(const nlohmann::json& data, const char* eye) {
    return data.contains(eye) && data[eye].is_object() && !data[eye].empty();
}

// A sample read: counted and handed on; its time is the one a following malformed line takes.
void deliver(const GazeSample& sample, double& previous_time, const GazeCallback& callback, GazeReadStatistics& stats) {
    previous_time = sample.time;
    ++stats.samples;
    if (sample.valid) {
        ++stats.valid;
        stats.one_eye += sample.one_eye;
    } else {
        ++stats.empty;
    }
    callback(sample);
}

}  // namespace

GazeReadStatistics read_tobii_gaze(const std::string& path, std::uint32_t width, std::uint32_t height, const GazeCallback& callback,
                                   const MalformedLineCallback& on_malformed) {
    if (width == 0 || height == 0) throw Error(path + ": the scene video size is needed to place Tobii gaze2d in pixels");
    GzipLines lines(path);
    GazeReadStatistics stats;
    std::string line;
    double previous_time = 0;
    while (lines.next(line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        ++stats.lines;
        GazeSample sample;
        try {
            const nlohmann::json entry = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
            if (entry.is_discarded()) {
                if (lines.last_line_unterminated()) {
                    stats.truncated_last_line = true;
                    break;
                }
                fail(lines, "not a JSON object");
            }
            if (!entry.is_object() || !entry.contains("timestamp") || !entry["timestamp"].is_number() ||
                !std::isfinite(entry["timestamp"].get<double>())) {
                fail(lines, "no numeric \"timestamp\"");
            }
            if (line_type(entry, lines) != "gaze") {
                ++stats.other_lines;
                continue;
            }
            if (!entry.contains("data") || !entry["data"].is_object()) fail(lines, "\"data\" is not an object");
            const nlohmann::json& data = entry["data"];
            sample.time = entry["timestamp"].get<double>();
            sample.source_line = lines.line_number();
            if (data.contains("gaze2d")) {
                const nlohmann::json& g = data["gaze2d"];
                if (!g.is_array() || g.size() != 2 || !g[0].is_number() || !g[1].is_number()) fail(lines, "\"gaze2d\" is not [x, y]");
                // Normalized (0, 0) is the image's top-left corner; pixel centres sit half a pixel in.
                sample.pixel = {g[0].get<double>() * width - 0.5, g[1].get<double>() * height - 0.5};
                sample.valid = sample.pixel.allFinite();
                const bool left = eye_present(data, "eyeleft"), right = eye_present(data, "eyeright");
                sample.one_eye = left != right;
                sample.pupil_left_mm = left ? pupil_of(data["eyeleft"]) : sample.pupil_left_mm;
                sample.pupil_right_mm = right ? pupil_of(data["eyeright"]) : sample.pupil_right_mm;
            }
        } catch (const Error& error) {
            malformed_line(error, lines.line_number(), previous_time, on_malformed, callback, stats);
            continue;
        }
        deliver(sample, previous_time, callback, stats);
    }
    return stats;
}

GazeReadStatistics read_pupil_gaze(const std::string& path, std::int64_t start_time_ns, const GazeCallback& callback,
                                   const MalformedLineCallback& on_malformed) {
    CsvRows rows(path);
    const std::size_t time = rows.column("timestamp [ns]"), x = rows.column("gaze x [px]"), y = rows.column("gaze y [px]");
    const std::size_t worn = rows.column("worn", /*required=*/false), blink = rows.column("blink id", /*required=*/false);
    GazeReadStatistics stats;
    std::vector<std::string> fields;
    double previous_time = 0;
    while (true) {
        GazeSample sample;
        try {
            if (!rows.next(fields)) break;
            ++stats.lines;
            sample.source_line = rows.line_number();
            sample.time = rows.seconds_after(fields, time, start_time_ns);
            sample.pixel = {rows.number(fields, x), rows.number(fields, y)};
            const bool is_worn = worn == CsvRows::kMissing || fields[worn].empty() || rows.number(fields, worn) > 0.5;
            const bool in_blink = blink != CsvRows::kMissing && !fields[blink].empty();
            sample.valid = is_worn && !in_blink && sample.pixel.allFinite();
        } catch (const Error& error) {
            malformed_line(error, rows.line_number(), previous_time, on_malformed, callback, stats);
            continue;
        }
        deliver(sample, previous_time, callback, stats);
    }
    return stats;
}

GazeReadStatistics read_pupil_player_gaze(const std::string& path, double start_time_s, std::uint32_t width, std::uint32_t height,
                                          const GazeCallback& callback, const MalformedLineCallback& on_malformed) {
    if (width == 0 || height == 0) throw Error(path + ": the scene video size is needed to place Pupil norm_pos in pixels");
    CsvRows rows(path);
    const std::size_t time = rows.column("gaze_timestamp"), confidence = rows.column("confidence");
    const std::size_t x = rows.column("norm_pos_x"), y = rows.column("norm_pos_y");
    GazeReadStatistics stats;
    std::vector<std::string> fields;
    double previous_time = 0;
    while (true) {
        GazeSample sample;
        try {
            if (!rows.next(fields)) break;
            ++stats.lines;
            sample.source_line = rows.line_number();
            const double timestamp = rows.number(fields, time);
            if (!std::isfinite(timestamp)) throw Error(path + ":" + std::to_string(rows.line_number()) + ": gaze_timestamp is not finite");
            sample.time = timestamp - start_time_s;
            // norm_pos (0, 0) is the image's bottom-left corner, y up; pixel centres sit half a pixel in.
            sample.pixel = {rows.number(fields, x) * width - 0.5, (1.0 - rows.number(fields, y)) * height - 0.5};
            sample.valid = rows.number(fields, confidence) >= kPupilMinimumConfidence && sample.pixel.allFinite();
        } catch (const Error& error) {
            malformed_line(error, rows.line_number(), previous_time, on_malformed, callback, stats);
            continue;
        }
        deliver(sample, previous_time, callback, stats);
    }
    return stats;
}

}  // namespace a4d
