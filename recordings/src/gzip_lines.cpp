#include "attention4d/recordings/gzip_lines.hpp"

#include <zlib.h>

#include "attention4d/core/error.hpp"

namespace a4d {

GzipLines::GzipLines(const std::string& path) : path_(path) {
    // gzopen reads plain files transparently too.
    file_ = gzopen(path.c_str(), "rb");
    if (!file_) throw Error(path + ": cannot be opened (missing or unreadable)");
    gzbuffer(static_cast<gzFile>(file_), 1 << 17);
}

GzipLines::~GzipLines() {
    if (file_) gzclose(static_cast<gzFile>(file_));
}

bool GzipLines::next(std::string& line) {
    line.clear();
    char buffer[4096];
    auto* file = static_cast<gzFile>(file_);
    while (true) {
        if (!gzgets(file, buffer, sizeof buffer)) {
            int code = Z_OK;
            const char* message = gzerror(file, &code);
            if (code != Z_OK && code != Z_STREAM_END) {
                throw Error(path_ + ": the compressed stream is damaged after line " + std::to_string(line_number_) + " (" +
                            message + ")");
            }
            if (line.empty()) return false;
            unterminated_ = true;
            ++line_number_;
            return true;
        }
        line += buffer;
        if (!line.empty() && line.back() == '\n') {
            line.pop_back();
            if (!line.empty() && line.back() == '\r') line.pop_back();
            unterminated_ = false;
            ++line_number_;
            return true;
        }
    }
}

}  // namespace a4d
