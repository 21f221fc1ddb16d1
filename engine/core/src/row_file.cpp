#include "attention4d/core/row_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>
#include <utility>

#include "attention4d/core/error.hpp"
#include "attention4d/core/fault_injection.hpp"

namespace a4d {

namespace {

// Rows are written in chunks of about this size: few system calls, little lost to a kill.
constexpr std::size_t kChunk = 64 * 1024;

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace

RowFile::RowFile(std::string path, int fd, std::uint64_t on_disk)
    : path_(std::move(path)), fd_(fd), on_disk_(on_disk), disk_space_(fault_injection::disk_space(file_name(path_))) {}

RowFile::RowFile(const std::string& path, const std::string& header) : RowFile(path, -1, 0) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(path + ": cannot create (" + std::strerror(errno) + ")");
    append(header);
    flush();
}

RowFile RowFile::resume(const std::string& path, const std::string& header) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) throw Error(path + ": cannot open to resume (" + std::strerror(errno) + ")");
    RowFile file(path, fd, 0);
    // Read it all: the header to check, and where the last whole line ends.
    std::string text;
    char chunk[kChunk];
    for (;;) {
        const ssize_t got = ::read(fd, chunk, sizeof chunk);
        if (got < 0) throw Error(path + ": cannot read to resume (" + std::strerror(errno) + ")");
        if (got == 0) break;
        text.append(chunk, static_cast<std::size_t>(got));
    }
    if (text.compare(0, header.size(), header) != 0) {
        throw Error(path + ": its first line is not the header this version writes: not a table to resume (rerun without --resume)");
    }
    const std::uint64_t whole = text.rfind('\n') + 1;
    if (::ftruncate(fd, static_cast<off_t>(whole)) != 0 || ::lseek(fd, static_cast<off_t>(whole), SEEK_SET) < 0) {
        throw Error(path + ": cannot cut off its last part line (" + std::strerror(errno) + ")");
    }
    file.on_disk_ = whole;
    return file;
}

RowFile::RowFile(RowFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)), on_disk_(other.on_disk_), buffer_(std::move(other.buffer_)),
      disk_space_(other.disk_space_), failed_(other.failed_) {}

RowFile::~RowFile() {
    if (fd_ < 0) return;
    try {
        flush();
    } catch (const Error&) {
        // The file already ends at its last whole row; the error was (or will be) reported by
        // whoever stopped the run.
    }
    ::close(fd_);
}

void RowFile::append(std::string_view row) {
    if (row.empty() || row.back() != '\n') throw Error(path_ + ": internal: a row must end with a newline");
    buffer_.append(row);
    if (buffer_.size() >= kChunk) write_buffer();
}

void RowFile::flush() { write_buffer(); }

void RowFile::write_buffer() {
    if (failed_) throw Error(path_ + ": not written: the disk refused an earlier write");
    std::size_t written = 0;
    int error = 0;
    while (written < buffer_.size()) {
        std::size_t want = buffer_.size() - written;
        if (disk_space_) {
            const std::uint64_t room = *disk_space_ > on_disk_ + written ? *disk_space_ - on_disk_ - written : 0;
            if (room == 0) {
                error = ENOSPC;
                break;
            }
            want = std::min<std::size_t>(want, room);
        }
        const ssize_t put = ::write(fd_, buffer_.data() + written, want);
        if (put < 0 && errno == EINTR) continue;
        if (put <= 0) {
            error = put < 0 ? errno : EIO;
            break;
        }
        written += static_cast<std::size_t>(put);
    }
    if (error == 0) {
        on_disk_ += buffer_.size();
        buffer_.clear();
        return;
    }
    // Keep the whole rows that made it; cut the part one.
    failed_ = true;
    const std::size_t last_newline = written == 0 ? std::string::npos : buffer_.rfind('\n', written - 1);
    const std::uint64_t whole = on_disk_ + (last_newline == std::string::npos ? 0 : last_newline + 1);
    const bool cut = ::ftruncate(fd_, static_cast<off_t>(whole)) == 0;
    on_disk_ = whole;
    std::string message = path_ + ": the disk refused a write (" + std::strerror(error) + ")" +
                          (disk_space_ ? fault_injection::kInjectedNote : "");
    message += cut ? ": the file ends at its last whole row" : ": and the part row at its end could not be cut off";
    throw Error(message);
}

}  // namespace a4d
