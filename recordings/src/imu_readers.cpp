#include "attention4d/recordings/imu_readers.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/device_imu.hpp"
#include "attention4d/recordings/gzip_lines.hpp"
#include "json_line_fields.hpp"

namespace a4d {

namespace {

using json_lines::fail;
using json_lines::line_type;
using json_lines::vector3;

}  // namespace

ImuReadStatistics read_tobii_imu(const std::string& path, const ImuCallback& callback) {
    const ImuUnits units = tobii_g3_imu_units();
    GzipLines lines(path);
    ImuReadStatistics stats;
    std::string line;
    while (lines.next(line)) {
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        ++stats.lines;
        nlohmann::json entry = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
        if (entry.is_discarded()) {
            if (lines.last_line_unterminated()) {
                stats.truncated_last_line = true;
                break;
            }
            fail(lines, "not a JSON object");
        }
        if (!entry.is_object() || !entry.contains("timestamp") || !entry["timestamp"].is_number()) {
            fail(lines, "no numeric \"timestamp\"");
        }
        if (line_type(entry, lines) != "imu") {
            ++stats.other_lines;
            continue;
        }
        const auto& data = entry["data"];
        if (!data.is_object()) fail(lines, "\"data\" is not an object");
        if (!data.contains("accelerometer") || !data.contains("gyroscope")) {
            if (data.contains("magnetometer")) {
                ++stats.magnetometer_lines;
                continue;
            }
            fail(lines, "an imu line with neither accelerometer+gyroscope nor magnetometer");
        }
        const double time = entry["timestamp"].get<double>();
        callback(units.to_si(time, vector3(data["gyroscope"], lines, "gyroscope"),
                             vector3(data["accelerometer"], lines, "accelerometer")));
        ++stats.samples;
    }
    return stats;
}

ImuReadStatistics read_euroc_imu(const std::string& path, const ImuCallback& callback) {
    const ImuUnits units = euroc_imu_units();
    GzipLines lines(path);
    ImuReadStatistics stats;
    std::string line;
    while (lines.next(line)) {
        if (line.empty() || line[0] == '#') continue;
        ++stats.lines;
        std::istringstream in(line);
        std::string field;
        double values[7];
        int count = 0;
        while (count < 7 && std::getline(in, field, ',')) {
            try {
                std::size_t used = 0;
                values[count] = std::stod(field, &used);
            } catch (const std::exception&) {
                fail(lines, "field " + std::to_string(count + 1) + " ('" + field + "') is not a number");
            }
            ++count;
        }
        if (count != 7) fail(lines, "expected 7 comma-separated fields (timestamp [ns], gyro xyz, accel xyz)");
        const double time = values[0] * 1e-9;
        callback(units.to_si(time, {values[1], values[2], values[3]}, {values[4], values[5], values[6]}));
        ++stats.samples;
    }
    return stats;
}

ImuReadStatistics read_pupil_imu(const std::string& path, std::int64_t start_time_ns, const ImuCallback& callback) {
    const ImuUnits units = pupil_cloud_imu_units();
    CsvRows rows(path);
    const std::size_t time = rows.column("timestamp [ns]");
    const std::size_t gyro[3] = {rows.column("gyro x [deg/s]"), rows.column("gyro y [deg/s]"), rows.column("gyro z [deg/s]")};
    const std::size_t accel[3] = {rows.column("acceleration x [g]"), rows.column("acceleration y [g]"), rows.column("acceleration z [g]")};
    ImuReadStatistics stats;
    std::vector<std::string> fields;
    while (rows.next(fields)) {
        ++stats.lines;
        Eigen::Vector3d g, a;
        for (int c = 0; c < 3; ++c) {
            g[c] = rows.number(fields, gyro[c]);
            a[c] = rows.number(fields, accel[c]);
        }
        callback(units.to_si(rows.seconds_after(fields, time, start_time_ns), g, a));
        ++stats.samples;
    }
    return stats;
}

std::vector<ImuSample> read_all_imu(const std::string& path,
                                    ImuReadStatistics (*reader)(const std::string&, const ImuCallback&),
                                    ImuReadStatistics* statistics) {
    std::vector<ImuSample> samples;
    const ImuReadStatistics stats = reader(path, [&](const ImuSample& s) { samples.push_back(s); });
    if (statistics) *statistics = stats;
    return samples;
}

}  // namespace a4d
