// Text of the CSV tables the gaze module writes: fields quoted only when they must be (RFC 4180).
#pragma once

#include <string>

namespace a4d::csv_text {

inline std::string field(const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

}  // namespace a4d::csv_text
