#include "attention4d/core/fault_injection.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>

#include "attention4d/core/error.hpp"

namespace a4d::fault_injection {

namespace {

constexpr std::array<const char*, 3> kSiteNames{"allocation", "submit", "frame"};

struct Plan {
    std::array<std::uint64_t, kSiteNames.size()> fail_at{};  // 0: never
    std::map<std::string, std::uint64_t> disk_space;
    bool report = false;
};

std::uint64_t parse_count(const std::string& text, const std::string& item) {
    std::size_t used = 0;
    unsigned long long value = 0;
    try {
        value = std::stoull(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size() || text[0] == '-') {
        throw Error("A4D_FAULT_INJECTION: '" + item + "': expected a whole number after '='");
    }
    return value;
}

Plan parse(const char* text) {
    Plan plan;
    if (!text) return plan;
    std::istringstream items(text);
    for (std::string item; std::getline(items, item, ',');) {
        if (item.empty()) continue;
        if (item == "report") {
            plan.report = true;
            continue;
        }
        const std::size_t equals = item.find('=');
        if (equals == std::string::npos) throw Error("A4D_FAULT_INJECTION: '" + item + "': expected NAME=VALUE");
        const std::string name = item.substr(0, equals), value = item.substr(equals + 1);
        bool known = false;
        for (std::size_t s = 0; s < kSiteNames.size(); ++s) {
            if (name != kSiteNames[s]) continue;
            plan.fail_at[s] = parse_count(value, item);
            if (plan.fail_at[s] == 0) throw Error("A4D_FAULT_INJECTION: '" + item + "': calls are counted from 1");
            known = true;
        }
        if (name == "disk_full") {
            const std::size_t colon = value.rfind(':');
            if (colon == std::string::npos || colon == 0) throw Error("A4D_FAULT_INJECTION: '" + item + "': expected disk_full=FILE:BYTES");
            plan.disk_space[value.substr(0, colon)] = parse_count(value.substr(colon + 1), item);
            known = true;
        }
        if (!known) throw Error("A4D_FAULT_INJECTION: '" + item + "': unknown site (allocation, submit, frame, disk_full, report)");
    }
    return plan;
}

// The plan: A4D_FAULT_INJECTION's, parsed at first use, or the one a test armed. A malformed
// plan throws at every use, not only the first. A mutex, not atomics: the sites are per
// allocation and per submission, never per pixel.
struct State {
    std::mutex mutex;
    bool loaded = false;
    Plan plan;
    std::string problem;
    std::array<std::uint64_t, kSiteNames.size()> calls{};
};

State& state() {
    static State s;
    return s;
}

void print_report() {
    State& s = state();
    std::lock_guard lock(s.mutex);
    if (!s.plan.report) return;
    std::fprintf(stderr, "[fault injection]");
    for (std::size_t i = 0; i < kSiteNames.size(); ++i) std::fprintf(stderr, " %s=%llu", kSiteNames[i], static_cast<unsigned long long>(s.calls[i]));
    std::fprintf(stderr, "\n");
}

void load(State& s, const char* text) {
    s.plan = Plan{};
    s.problem.clear();
    s.calls = {};
    try {
        s.plan = parse(text);
    } catch (const Error& e) {
        s.problem = e.what();
    }
    s.loaded = true;
    static bool registered = false;
    if (s.plan.report && !registered) registered = std::atexit(print_report) == 0;
}

const Plan& loaded_plan(State& s) {
    if (!s.loaded) load(s, std::getenv("A4D_FAULT_INJECTION"));
    if (!s.problem.empty()) throw Error(s.problem);
    return s.plan;
}

}  // namespace

bool fail_now(Site site) {
    State& s = state();
    std::lock_guard lock(s.mutex);
    const std::uint64_t at = loaded_plan(s).fail_at[static_cast<std::size_t>(site)];
    const std::uint64_t call = ++s.calls[static_cast<std::size_t>(site)];
    return at != 0 && call == at;
}

std::optional<std::uint64_t> disk_space(const std::string& file_name) {
    State& s = state();
    std::lock_guard lock(s.mutex);
    const auto& space = loaded_plan(s).disk_space;
    const auto found = space.find(file_name);
    if (found == space.end()) return std::nullopt;
    return found->second;
}

void arm(const std::string& plan) {
    State& s = state();
    std::lock_guard lock(s.mutex);
    load(s, plan.c_str());
    if (!s.problem.empty()) throw Error(s.problem);
}

}  // namespace a4d::fault_injection
