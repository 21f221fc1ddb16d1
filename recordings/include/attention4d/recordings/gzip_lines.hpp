// Reads a gzip-compressed (or plain) text file line by line, streaming: an hour of eye-tracker
// data is never held in memory whole.
#pragma once

#include <cstdint>
#include <string>

namespace a4d {

class GzipLines {
public:
    // Throws a4d::Error naming the file when it cannot be opened.
    explicit GzipLines(const std::string& path);
    ~GzipLines();
    GzipLines(const GzipLines&) = delete;
    GzipLines& operator=(const GzipLines&) = delete;

    // The next line without its newline; false at the end. Throws a4d::Error on a damaged stream.
    bool next(std::string& line);
    // 1-based number of the line last returned.
    std::uint64_t line_number() const { return line_number_; }
    // Whether the line last returned ended the file without a newline (a recording cut short).
    bool last_line_unterminated() const { return unterminated_; }
    const std::string& path() const { return path_; }

private:
    std::string path_;
    void* file_ = nullptr;  // gzFile
    std::uint64_t line_number_ = 0;
    bool unterminated_ = false;
};

}  // namespace a4d
