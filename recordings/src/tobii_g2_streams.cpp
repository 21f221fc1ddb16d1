#include "attention4d/recordings/tobii_g2_streams.hpp"

#include <cmath>
#include <deque>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/device_imu.hpp"
#include "attention4d/recordings/gzip_lines.hpp"
#include "json_line_fields.hpp"

namespace a4d {

namespace {

using json_lines::fail;
using json_lines::vector3;

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

// The line as a JSON object with a numeric "ts" and "s"; discarded (not an object) when it does
// not parse, which the caller tells apart from a cut-short last line.
nlohmann::json parse_line(const std::string& line, const GzipLines& lines) {
    nlohmann::json entry = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (entry.is_discarded()) return entry;
    if (!entry.is_object()) fail(lines, "not a JSON object");
    if (!entry.contains("ts") || !entry["ts"].is_number() || !std::isfinite(entry["ts"].get<double>())) fail(lines, "no numeric \"ts\"");
    if (!entry.contains("s") || !entry["s"].is_number()) fail(lines, "no numeric \"s\"");
    return entry;
}

double seconds_on_video_clock(const nlohmann::json& entry, std::int64_t video_offset_us) {
    // Integral µs subtract exactly in doubles (they stay far below 2^53).
    return (entry["ts"].get<double>() - static_cast<double>(video_offset_us)) * 1e-6;
}

bool status_ok(const nlohmann::json& entry) { return entry["s"].get<double>() == 0; }

struct TimedVector {
    double time;
    Eigen::Vector3d value;
};

// Pairs the two IMU streams as they come (in blocks of a few dozen lines each, interleaved):
// each gyroscope sample is delivered once an accelerometer sample at or after its time has
// arrived. Only the accelerometer samples a later gyroscope sample can still need are kept, so
// memory stays a few blocks long.
class ImuPairing {
public:
    ImuPairing(const ImuCallback& callback, ImuReadStatistics& stats) : callback_(callback), stats_(stats) {}

    void add_accelerometer(double time, const Eigen::Vector3d& value) {
        if (!accel_.empty() && time <= accel_.back().time) return;  // out of order: the interpolation needs rising times
        accel_.push_back({time, value});
        // Without any gyroscope sample yet, keep about a minute (the streams never lag that far).
        if (gyro_.empty() && accel_.size() > kMaxWaiting) accel_.pop_front();
        deliver_ready();
    }
    void add_gyroscope(double time, const Eigen::Vector3d& value) {
        if (!gyro_.empty() && time <= gyro_.back().time) {
            ++stats_.skipped;
            return;
        }
        gyro_.push_back({time, value});
        if (gyro_.size() > kMaxWaiting) {  // no accelerometer for a minute: these cannot be paired
            gyro_.pop_front();
            ++stats_.skipped;
        }
        deliver_ready();
    }
    // At the end: gyroscope samples after the last accelerometer sample are not delivered.
    void finish() {
        stats_.skipped += gyro_.size();
        gyro_.clear();
    }

private:
    static constexpr std::size_t kMaxWaiting = 6000;

    void deliver_ready() {
        const ImuUnits units = tobii_g2_imu_units();
        while (!gyro_.empty() && !accel_.empty() && accel_.back().time >= gyro_.front().time) {
            const TimedVector& gyro = gyro_.front();
            if (gyro.time < accel_.front().time) {
                ++stats_.skipped;  // before the first accelerometer sample kept
            } else {
                // The accelerometer samples on either side: drop those before the pair.
                while (accel_.size() > 1 && accel_[1].time <= gyro.time) accel_.pop_front();
                Eigen::Vector3d accel = accel_.front().value;
                if (accel_.size() > 1 && gyro.time > accel_.front().time) {
                    const double w = (gyro.time - accel_.front().time) / (accel_[1].time - accel_.front().time);
                    accel = (1 - w) * accel_.front().value + w * accel_[1].value;
                }
                callback_(units.to_si(gyro.time, gyro.value, accel));
                ++stats_.samples;
            }
            gyro_.pop_front();
        }
    }

    const ImuCallback& callback_;
    ImuReadStatistics& stats_;
    std::deque<TimedVector> accel_, gyro_;
};

}  // namespace

std::optional<std::int64_t> read_tobii_g2_video_offset_us(const std::string& path) {
    GzipLines lines(path);
    std::string line;
    while (lines.next(line)) {
        if (line.find("\"vts\"") == std::string::npos) continue;
        const nlohmann::json entry = parse_line(line, lines);
        if (entry.is_discarded()) {
            if (lines.last_line_unterminated()) break;
            fail(lines, "not a JSON object");
        }
        if (!entry.contains("vts") || !entry["vts"].is_number_integer() || !entry["ts"].is_number_integer()) {
            fail(lines, "a \"vts\" line needs integer \"ts\" and \"vts\" (µs)");
        }
        std::int64_t offset = 0;
        if (__builtin_sub_overflow(entry["ts"].get<std::int64_t>(), entry["vts"].get<std::int64_t>(), &offset)) {
            fail(lines, "\"ts\" - \"vts\" is out of range");
        }
        return offset;
    }
    return std::nullopt;
}

GazeReadStatistics read_tobii_g2_gaze(const std::string& path, std::int64_t video_offset_us, std::uint32_t width,
                                      std::uint32_t height, const GazeCallback& callback, const MalformedLineCallback& on_malformed) {
    if (width == 0 || height == 0) throw Error(path + ": the scene video size is needed to place Tobii gp in pixels");
    GzipLines lines(path);
    GazeReadStatistics stats;
    std::string line;
    double previous_time = 0;
    while (lines.next(line)) {
        if (blank(line)) continue;
        ++stats.lines;
        GazeSample sample;
        try {
            const nlohmann::json entry = parse_line(line, lines);
            if (entry.is_discarded()) {
                if (lines.last_line_unterminated()) {
                    stats.truncated_last_line = true;
                    break;
                }
                fail(lines, "not a JSON object");
            }
            if (!entry.contains("gp")) {
                ++stats.other_lines;
                continue;
            }
            const nlohmann::json& g = entry["gp"];
            if (!g.is_array() || g.size() != 2 || !g[0].is_number() || !g[1].is_number()) fail(lines, "\"gp\" is not [x, y]");
            sample.time = seconds_on_video_clock(entry, video_offset_us);
            sample.source_line = lines.line_number();
            if (status_ok(entry)) {
                // Normalized (0, 0) is the image's top-left corner; pixel centres sit half a pixel in.
                sample.pixel = {g[0].get<double>() * width - 0.5, g[1].get<double>() * height - 0.5};
                sample.valid = sample.pixel.allFinite();
            }
        } catch (const Error& error) {
            if (!on_malformed) throw;
            on_malformed(error.what());
            sample = GazeSample{};
            sample.time = previous_time;
            sample.source_line = lines.line_number();
            sample.malformed = true;
            ++stats.malformed;
            ++stats.samples;
            callback(sample);
            continue;
        }
        previous_time = sample.time;
        ++stats.samples;
        if (sample.valid) {
            ++stats.valid;
        } else {
            ++stats.empty;
        }
        callback(sample);
    }
    return stats;
}

ImuReadStatistics read_tobii_g2_imu(const std::string& path, std::int64_t video_offset_us, const ImuCallback& callback) {
    GzipLines lines(path);
    ImuReadStatistics stats;
    ImuPairing pairing(callback, stats);
    std::string line;
    while (lines.next(line)) {
        if (blank(line)) continue;
        ++stats.lines;
        // A last line cut short is parsed whatever it holds, so that it is told as such.
        if (line.find("\"ac\"") == std::string::npos && line.find("\"gy\"") == std::string::npos && !lines.last_line_unterminated()) {
            ++stats.other_lines;
            continue;
        }
        const nlohmann::json entry = parse_line(line, lines);
        if (entry.is_discarded()) {
            if (lines.last_line_unterminated()) {
                stats.truncated_last_line = true;
                break;
            }
            fail(lines, "not a JSON object");
        }
        const bool accelerometer = entry.contains("ac"), gyroscope = entry.contains("gy");
        if (!accelerometer && !gyroscope) {
            ++stats.other_lines;
            continue;
        }
        const Eigen::Vector3d value = vector3(entry[accelerometer ? "ac" : "gy"], lines, accelerometer ? "ac" : "gy");
        if (!status_ok(entry)) {
            stats.skipped += gyroscope;
            continue;
        }
        const double time = seconds_on_video_clock(entry, video_offset_us);
        if (accelerometer) {
            pairing.add_accelerometer(time, value);
        } else {
            pairing.add_gyroscope(time, value);
        }
    }
    pairing.finish();
    return stats;
}

}  // namespace a4d
