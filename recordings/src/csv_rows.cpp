#include "attention4d/recordings/csv_rows.hpp"

#include <cerrno>
#include <cstdlib>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

// Splits a line at commas (the exports quote no fields), dropping a trailing carriage return.
void split(const std::string& line, std::vector<std::string>& fields) {
    fields.clear();
    std::size_t start = 0;
    const std::size_t end = !line.empty() && line.back() == '\r' ? line.size() - 1 : line.size();
    while (true) {
        const std::size_t comma = line.find(',', start);
        if (comma == std::string::npos || comma >= end) {
            fields.push_back(line.substr(start, end - start));
            return;
        }
        fields.push_back(line.substr(start, comma - start));
        start = comma + 1;
    }
}

}  // namespace

CsvRows::CsvRows(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw Error(path + ": cannot open the file");
    std::string line;
    if (!std::getline(in_, line)) throw Error(path + ": empty file (a header line was expected)");
    line_number_ = 1;
    split(line, header_);
}

std::size_t CsvRows::column(const std::string& name, bool required) const {
    for (std::size_t i = 0; i < header_.size(); ++i)
        if (header_[i] == name) return i;
    if (!required) return kMissing;
    std::string known;
    for (const std::string& h : header_) known += (known.empty() ? "" : ", ") + ("'" + h + "'");
    throw Error(path_ + ": no column '" + name + "' (its columns: " + known + ")");
}

bool CsvRows::next(std::vector<std::string>& fields) {
    std::string line;
    while (std::getline(in_, line)) {
        ++line_number_;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        split(line, fields);
        if (fields.size() < header_.size()) {
            fail("has " + std::to_string(fields.size()) + " fields, the header " + std::to_string(header_.size()));
        }
        return true;
    }
    return false;
}

double CsvRows::number(const std::vector<std::string>& fields, std::size_t column) const {
    const std::string& text = fields[column];
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
        fail("column '" + header_[column] + "' holds '" + text + "', not a number");
    }
    return v;
}

std::int64_t CsvRows::integer(const std::vector<std::string>& fields, std::size_t column) const {
    const std::string& text = fields[column];
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
        fail("column '" + header_[column] + "' holds '" + text + "', not an integer");
    }
    return v;
}

double CsvRows::seconds_after(const std::vector<std::string>& fields, std::size_t column, std::int64_t start_ns) const {
    std::int64_t difference = 0;
    if (__builtin_sub_overflow(integer(fields, column), start_ns, &difference)) {
        fail("column '" + header_[column] + "' holds '" + fields[column] + "', too far from the recording's start (" +
             std::to_string(start_ns) + " ns) to be one of its times");
    }
    return static_cast<double>(difference) * 1e-9;
}

void CsvRows::fail(const std::string& problem) const {
    throw Error(path_ + ":" + std::to_string(line_number_) + ": " + problem);
}

}  // namespace a4d
