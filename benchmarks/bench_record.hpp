// One measured figure of a benchmark stage. Every stage reports in this shape so that results of
// different runs and machines can be compared and plotted: {"stage","case","metric","value","unit"}.
#pragma once

#include <string>
#include <vector>

namespace a4d::bench {

struct BenchRecord {
    std::string stage, case_name, metric;
    double value = 0;
    std::string unit;
};

struct BenchOptions {
    int iterations = 10;   // timed repetitions per case (medians are reported)
    int warmup = 2;
    bool quick = false;    // fewer, smaller cases (tests of the harness itself)
    std::string photos;    // bench process's field case: its photographs (empty: the shared data's, if found)
};

std::string to_json(const std::vector<BenchRecord>& records);
std::string to_table(const std::vector<BenchRecord>& records);

// Median of the samples (0 when there are none).
double median(std::vector<double> samples);

}  // namespace a4d::bench
