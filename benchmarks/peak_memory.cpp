#include "peak_memory.hpp"

#include <malloc.h>

#include <fstream>
#include <sstream>
#include <string>

namespace a4d {

bool reset_peak_memory() {
    malloc_trim(0);
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";  // 5: reset the peak resident set size to the present one
    clear.flush();
    return static_cast<bool>(clear);
}

std::optional<double> peak_memory_mb(const std::string& status_file) {
    std::ifstream status(status_file);
    for (std::string line; std::getline(status, line);) {
        if (line.rfind("VmHWM:", 0) != 0) continue;
        std::istringstream fields(line.substr(6));
        double kilobytes = 0;
        if (fields >> kilobytes) return kilobytes * 1024 / 1e6;
    }
    return std::nullopt;
}

}  // namespace a4d
