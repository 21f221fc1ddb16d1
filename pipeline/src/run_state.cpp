#include "attention4d/pipeline/run_state.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace a4d {

void RunState::warn(const ProcessOptions& options, const std::string& message, std::uint64_t count) {
    if (count <= 20) notes.push_back(message);
    if (count <= 3 && !options.quiet) std::fprintf(stderr, "a4d: warning: %s\n", message.c_str());
}

double RunState::seconds_since_start() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); }

void report_progress(const ProcessOptions& o, const char* stage, std::uint64_t done, std::uint64_t total, double elapsed_s, bool last) {
    if (o.on_progress) o.on_progress(stage, done, total);
    if (o.quiet) return;
    static const bool terminal = isatty(fileno(stdout)) != 0;
    const double rate = elapsed_s > 0 ? done / elapsed_s : 0;
    const double eta = rate > 0 && total > done ? (total - done) / rate : 0;
    if (terminal) {
        const int width = 30;
        const int filled = total > 0 ? static_cast<int>(width * std::min(1.0, double(done) / double(total))) : 0;
        std::printf("\r%-6s [%s%s] %llu/%llu  %.1f/s  ETA %.0f s   ", stage, std::string(static_cast<std::size_t>(filled), '#').c_str(),
                    std::string(static_cast<std::size_t>(width - filled), '.').c_str(), static_cast<unsigned long long>(done),
                    static_cast<unsigned long long>(total), rate, eta);
        if (last) std::printf("\n");
    } else {
        std::printf("%s: %llu/%llu (%.1f/s, ETA %.0f s)\n", stage, static_cast<unsigned long long>(done),
                    static_cast<unsigned long long>(total), rate, eta);
    }
    std::fflush(stdout);
}

}  // namespace a4d
