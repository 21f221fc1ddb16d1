#include "attention4d/engine/decimal_text.hpp"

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

}  // namespace a4d
