// An output table that only ever holds whole rows. Rows are buffered and written at row
// boundaries; when the disk refuses a write (full, quota, EFBIG, an injected fault) the file is cut
// back to its last whole row before the error is thrown, so whatever stops a run — an error, a
// signal, the disk — the file reads as a valid table of the rows before it. A run killed outright
// (SIGKILL, power) can leave a part row at the end: `resume` cuts it off.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace a4d {

class RowFile {
public:
    // Creates (or empties) the file and writes `header` (one line, with its newline). Throws
    // a4d::Error naming the file when it cannot.
    RowFile(const std::string& path, const std::string& header);

    // Opens an existing table to append to: keeps its whole lines (a part line at the end is cut
    // off) and checks its first line is `header`. Throws a4d::Error naming the file otherwise.
    static RowFile resume(const std::string& path, const std::string& header);

    RowFile(RowFile&& other) noexcept;
    RowFile& operator=(RowFile&&) = delete;
    RowFile(const RowFile&) = delete;
    ~RowFile();  // writes what is buffered; an error then is dropped (call flush() to see it)

    // One row, ending in '\n'. Throws a4d::Error naming the file when the disk refuses it (or an
    // earlier buffered row); the file then ends at its last whole row.
    void append(std::string_view row);
    void flush();

    const std::string& path() const { return path_; }
    std::uint64_t bytes_on_disk() const { return on_disk_; }

private:
    RowFile(std::string path, int fd, std::uint64_t on_disk);
    void write_buffer();

    std::string path_;
    int fd_ = -1;
    std::uint64_t on_disk_ = 0;                 // bytes of whole rows in the file
    std::string buffer_;                        // whole rows not written yet
    std::optional<std::uint64_t> disk_space_;   // an injected full disk (fault_injection)
    bool failed_ = false;                       // the disk refused a write: every later one fails too
};

}  // namespace a4d
