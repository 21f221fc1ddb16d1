#include "attention4d/core/table_text.hpp"

#include <cstdio>

namespace a4d {

std::string shortest_decimal(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    for (int precision = 6; precision < 17; ++precision) {
        char shorter[32];
        std::snprintf(shorter, sizeof shorter, "%.*g", precision, value);
        double back = 0;
        std::sscanf(shorter, "%lf", &back);
        if (back == value) return shorter;
    }
    return buffer;
}

std::string csv_field(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

}  // namespace a4d
