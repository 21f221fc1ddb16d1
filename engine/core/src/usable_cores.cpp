#include "attention4d/core/usable_cores.hpp"

#include <sched.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace a4d {

namespace {

unsigned count_cores() {
    if (const char* given = std::getenv("A4D_THREADS")) {
        char* end = nullptr;
        const long threads = std::strtol(given, &end, 10);
        if (end != given && *end == '\0' && threads > 0) return static_cast<unsigned>(std::min(threads, 4096L));
        std::fprintf(stderr, "a4d: warning: A4D_THREADS='%s' is not a positive whole number: ignored\n", given);
    }
    cpu_set_t mask;
    CPU_ZERO(&mask);
    if (sched_getaffinity(0, sizeof mask, &mask) == 0 && CPU_COUNT(&mask) > 0) return static_cast<unsigned>(CPU_COUNT(&mask));
    return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace

unsigned usable_cores() {
    static const unsigned cores = count_cores();
    return cores;
}

}  // namespace a4d
