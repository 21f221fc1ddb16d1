// Comma-separated rows with a header line, streamed (Pupil Cloud's exports: gaze.csv,
// world_timestamps.csv, imu.csv): columns found by name, fields parsed with errors that name the
// file, line and column.
#pragma once

#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace a4d {

class CsvRows {
public:
    static constexpr std::size_t kMissing = std::numeric_limits<std::size_t>::max();

    // Opens the file and reads its header; throws a4d::Error naming the file when it cannot.
    explicit CsvRows(const std::string& path);

    // The index of a column by its header name; kMissing when absent and not required, else
    // throws a4d::Error listing the columns there are.
    std::size_t column(const std::string& name, bool required = true) const;

    // The next row's fields; false at the end. Throws a4d::Error when a row has fewer fields
    // than the header.
    bool next(std::vector<std::string>& fields);

    double number(const std::vector<std::string>& fields, std::size_t column) const;
    std::int64_t integer(const std::vector<std::string>& fields, std::size_t column) const;
    // A column of integer nanoseconds (Pupil Cloud's UTC clock) as seconds after `start_ns`.
    // Throws a4d::Error naming the file, line and column when it is not an integer or the
    // difference does not fit in 64 bits (never read as a wrapped-around time).
    double seconds_after(const std::vector<std::string>& fields, std::size_t column, std::int64_t start_ns) const;
    std::uint64_t line_number() const { return line_number_; }
    const std::string& path() const { return path_; }

private:
    [[noreturn]] void fail(const std::string& problem) const;

    std::string path_;
    std::ifstream in_;
    std::vector<std::string> header_;
    std::uint64_t line_number_ = 0;
};

}  // namespace a4d
