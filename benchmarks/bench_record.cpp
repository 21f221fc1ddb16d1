#include "bench_record.hpp"

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace a4d::bench {

std::string to_json(const std::vector<BenchRecord>& records) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : records) {
        out.push_back({{"stage", r.stage}, {"case", r.case_name}, {"metric", r.metric}, {"value", r.value}, {"unit", r.unit}});
    }
    return out.dump(1);
}

std::string to_table(const std::vector<BenchRecord>& records) {
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "%-10s %-22s %-26s %14s %s\n", "stage", "case", "metric", "value", "unit");
    out += line;
    for (const auto& r : records) {
        std::snprintf(line, sizeof line, "%-10s %-22s %-26s %14.4f %s\n", r.stage.c_str(), r.case_name.c_str(),
                      r.metric.c_str(), r.value, r.unit.c_str());
        out += line;
    }
    return out;
}

double median(std::vector<double> samples) {
    if (samples.empty()) return 0;
    std::sort(samples.begin(), samples.end());
    const std::size_t n = samples.size();
    return n % 2 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
}

}  // namespace a4d::bench
