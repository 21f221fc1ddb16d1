#include "attention4d/recordings/neon_streams.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/device_imu.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

std::size_t type_size(const std::string& type) {
    static const std::pair<const char*, std::size_t> sizes[] = {{"int8", 1},   {"uint8", 1},  {"int16", 2},  {"uint16", 2},  {"int32", 4},
                                                                {"uint32", 4}, {"int64", 8},  {"uint64", 8}, {"float32", 4}, {"float64", 8}};
    for (const auto& [name, size] : sizes)
        if (type == name) return size;
    return 0;
}

std::uint64_t file_size(const std::string& path, const char* what) {
    std::error_code error;
    const auto size = fs::file_size(path, error);
    if (error) throw Error(path + ": cannot read the " + what + " (" + error.message() + ")");
    return size;
}

std::ifstream open_binary(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot be opened");
    return in;
}

// Little-endian values (the files are written on little-endian Android devices; so is every
// machine this builds for, which a static_assert would not tell: the bytes are assembled).
std::int64_t int64_at(const unsigned char* p) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
    return static_cast<std::int64_t>(v);
}
float float32_at(const unsigned char* p) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
    float f;
    std::memcpy(&f, &v, 4);
    return f;
}
double float64_at(const unsigned char* p) {
    const std::int64_t bits = int64_at(p);
    double d;
    std::memcpy(&d, &bits, 8);
    return d;
}

// Seconds from the start to a UTC nanosecond time; a time so far from the start that the
// difference overflows is an error naming where it was read.
double seconds_after(std::int64_t t, std::int64_t start_ns, const std::string& where) {
    std::int64_t difference = 0;
    if (__builtin_sub_overflow(t, start_ns, &difference)) {
        throw Error(where + ": timestamp " + std::to_string(t) + " ns is too far from the recording's start (" + std::to_string(start_ns) + " ns)");
    }
    return static_cast<double>(difference) * 1e-9;
}

// One record of `layout` at a time, with its time from the .time file beside it.
class RecordReader {
public:
    RecordReader(const std::string& raw, std::size_t record_size) : path_(raw), in_(open_binary(raw)), record_(record_size) {
        if (record_size == 0) throw Error(raw + ": its records have no fields");
        const std::uint64_t size = file_size(raw, "stream");
        records_ = size / record_size;
        truncated_ = size % record_size != 0;
    }
    std::uint64_t records() const { return records_; }
    bool truncated() const { return truncated_; }
    // The next whole record, or null after the last.
    const unsigned char* next() {
        if (read_ == records_) return nullptr;
        if (!in_.read(reinterpret_cast<char*>(record_.data()), static_cast<std::streamsize>(record_.size()))) {
            throw Error(path_ + ": cannot read record " + std::to_string(read_));
        }
        ++read_;
        return record_.data();
    }

private:
    std::string path_;
    std::ifstream in_;
    std::vector<unsigned char> record_;
    std::uint64_t records_ = 0, read_ = 0;
    bool truncated_ = false;
};

// A .time file for a .raw's records: one int64 each (no fewer; a partial last one is the same cut).
RecordReader times_for(const std::string& time, const RecordReader& raw, const std::string& raw_path) {
    RecordReader times(time, 8);
    if (times.records() < raw.records()) {
        throw Error(time + ": " + std::to_string(times.records()) + " timestamps for the " + std::to_string(raw.records()) + " records of " + raw_path +
                    " (the files do not belong together, or one was cut short)");
    }
    return times;
}

}  // namespace

std::size_t NeonRecordLayout::offset_of(const std::string& name, const std::string& type, const std::string& dtype_file) const {
    for (const Field& f : fields)
        if (f.name == name) {
            if (f.type != type) throw Error(dtype_file + ": field \"" + name + "\" is " + f.type + ", not " + type);
            return f.offset;
        }
    throw Error(dtype_file + ": no field \"" + name + "\"");
}

NeonRecordLayout read_neon_dtype(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot be opened (the stream's record layout)");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.size() > 1 << 16) throw Error(path + ": too large for a record layout");
    NeonRecordLayout layout;
    static const std::regex entry(R"re(\(\s*"([A-Za-z0-9_]+)"\s*,\s*"([a-z0-9]+)"\s*\))re");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it) {
        NeonRecordLayout::Field field{(*it)[1].str(), (*it)[2].str(), layout.record_size, type_size((*it)[2].str())};
        if (field.size == 0) throw Error(path + ": field \"" + field.name + "\" has type \"" + field.type + "\", which is not read here");
        layout.record_size += field.size;
        layout.fields.push_back(std::move(field));
    }
    if (layout.fields.empty()) throw Error(path + ": no (\"name\", \"type\") fields");
    return layout;
}

GazeReadStatistics read_neon_gaze(const std::string& raw, const std::string& time, const std::string& worn, const std::vector<NeonBlink>& blinks,
                                  std::int64_t start_time_ns, const GazeCallback& callback) {
    RecordReader gaze(raw, 8);  // x, y float32 (gaze.dtype)
    RecordReader times = times_for(time, gaze, raw);
    std::optional<RecordReader> worn_flags;
    if (!worn.empty()) {
        worn_flags.emplace(worn, 1);
        if (worn_flags->records() < gaze.records()) {
            throw Error(worn + ": " + std::to_string(worn_flags->records()) + " worn flags for the " + std::to_string(gaze.records()) + " samples of " + raw);
        }
    }
    GazeReadStatistics stats;
    stats.truncated_last_line = gaze.truncated();
    std::size_t blink = 0;
    for (const unsigned char* record = gaze.next(); record; record = gaze.next()) {
        ++stats.lines;
        GazeSample s;
        s.source_line = stats.lines;  // the record's number (1-based)
        s.time = seconds_after(int64_at(times.next()), start_time_ns, time + ": record " + std::to_string(stats.lines));
        s.pixel = Eigen::Vector2d(float32_at(record), float32_at(record + 4));
        const bool is_worn = !worn_flags || *worn_flags->next() != 0;
        while (blink < blinks.size() && blinks[blink].end < s.time) ++blink;
        const bool in_blink = blink < blinks.size() && blinks[blink].start <= s.time && s.time <= blinks[blink].end;
        s.valid = is_worn && !in_blink && s.pixel.allFinite();
        ++stats.samples;
        s.valid ? ++stats.valid : ++stats.empty;
        callback(s);
    }
    return stats;
}

std::vector<NeonBlink> read_neon_blinks(const std::string& raw, const std::string& dtype, std::int64_t start_time_ns) {
    const NeonRecordLayout layout = read_neon_dtype(dtype);
    const std::size_t start = layout.offset_of("start_timestamp_ns", "int64", dtype), end = layout.offset_of("end_timestamp_ns", "int64", dtype);
    RecordReader records(raw, layout.record_size);
    std::vector<NeonBlink> blinks;
    for (const unsigned char* r = records.next(); r; r = records.next()) {
        const std::string where = raw + ": blink " + std::to_string(blinks.size() + 1);
        blinks.push_back({seconds_after(int64_at(r + start), start_time_ns, where), seconds_after(int64_at(r + end), start_time_ns, where)});
        if (!(blinks.back().start <= blinks.back().end)) throw Error(where + " ends before it starts");
    }
    std::sort(blinks.begin(), blinks.end(), [](const NeonBlink& a, const NeonBlink& b) { return a.start < b.start; });
    return blinks;
}

ImuReadStatistics read_neon_imu(const std::string& raw, const std::string& dtype, std::int64_t start_time_ns, const ImuCallback& callback) {
    const NeonRecordLayout layout = read_neon_dtype(dtype);
    const std::size_t time = layout.offset_of("timestamp_ns", "int64", dtype);
    std::size_t gyro[3], accel[3];
    for (int a = 0; a < 3; ++a) {
        const std::string axis(1, static_cast<char>('x' + a));
        gyro[a] = layout.offset_of("gyro_" + axis, "float32", dtype);
        accel[a] = layout.offset_of("accel_" + axis, "float32", dtype);
    }
    const ImuUnits units = pupil_cloud_imu_units();  // the same sensor as Cloud's imu.csv: deg/s and g
    RecordReader records(raw, layout.record_size);
    ImuReadStatistics stats;
    stats.truncated_last_line = records.truncated();
    for (const unsigned char* r = records.next(); r; r = records.next()) {
        ++stats.lines;
        const double t = seconds_after(int64_at(r + time), start_time_ns, raw + ": record " + std::to_string(stats.lines));
        const Eigen::Vector3d g(float32_at(r + gyro[0]), float32_at(r + gyro[1]), float32_at(r + gyro[2]));
        const Eigen::Vector3d a(float32_at(r + accel[0]), float32_at(r + accel[1]), float32_at(r + accel[2]));
        if (!g.allFinite() || !a.allFinite()) {
            ++stats.other_lines;  // a record the sensor left empty
            continue;
        }
        ++stats.samples;
        callback(units.to_si(t, g, a));
    }
    return stats;
}

std::vector<double> read_neon_times(const std::string& path, std::int64_t start_time_ns) {
    RecordReader records(path, 8);
    std::vector<double> times;
    times.reserve(records.records());
    for (const unsigned char* r = records.next(); r; r = records.next()) {
        times.push_back(seconds_after(int64_at(r), start_time_ns, path + ": record " + std::to_string(times.size() + 1)));
    }
    return times;
}

EventReadStatistics read_neon_events(const std::string& text, const std::string& time, std::int64_t start_time_ns, const EventCallback& callback) {
    std::ifstream names(text);
    if (!names) throw Error(text + ": cannot be opened");
    RecordReader times(time, 8);
    EventReadStatistics stats;
    for (std::string name; std::getline(names, name);) {
        ++stats.lines;
        const unsigned char* t = times.next();
        if (!t) throw Error(time + ": fewer timestamps than " + text + " has events (" + std::to_string(times.records()) + ")");
        RecordingEvent event;
        event.time = seconds_after(int64_at(t), start_time_ns, time + ": event " + std::to_string(stats.lines));
        event.type = "event";
        event.name = name;
        ++stats.events;
        callback(event);
    }
    return stats;
}

CalibratedCamera read_neon_calibration(const std::string& path, std::uint32_t width, std::uint32_t height) {
    constexpr std::size_t matrix = 7, distortion = matrix + 9 * 8, end = distortion + 8 * 8;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot be opened (the scene camera's calibration)");
    std::vector<unsigned char> bytes(end);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(end))) {
        throw Error(path + ": shorter than a calibration (" + std::to_string(end) + " bytes: version, serial, camera matrix, distortion)");
    }
    double k[9];
    for (int i = 0; i < 9; ++i) k[i] = float64_at(bytes.data() + matrix + 8 * i);
    CalibratedCamera camera;
    camera.intrinsics = {k[0], k[4], k[2], k[5], k[1], width, height};
    for (int i = 0; i < 8; ++i) camera.distortion.push_back(float64_at(bytes.data() + distortion + 8 * i));
    const bool sane = k[0] > 0 && k[4] > 0 && k[2] > 0 && k[2] < width && k[5] > 0 && k[5] < height && k[3] == 0 && k[6] == 0 && k[7] == 0 &&
                      k[8] == 1;
    bool finite = true;
    for (double d : camera.distortion) finite &= std::isfinite(d);
    if (!sane || !finite) throw Error(path + ": its scene camera matrix is not one of a " + std::to_string(width) + "x" + std::to_string(height) + " camera");
    return camera;
}

}  // namespace a4d
