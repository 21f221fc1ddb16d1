// Stage "imu": the error-state filter's throughput on one thread, case "default" (200 Hz IMU):
//   propagations_per_s   IMU samples absorbed per second (propagation, checkpoint, trim)
//   updates_per_s        visual pose updates per second (gating, Kalman update, injection)
//   dense_propagations_per_s  baseline: the same propagation with a dense 15×15 F·P·Fᵀ
//   speedup_vs_dense     propagations_per_s / dense_propagations_per_s
#pragma once

#include <vector>

#include "bench_record.hpp"

namespace a4d::bench {

std::vector<BenchRecord> run_imu_stage(const BenchOptions& options);

}  // namespace a4d::bench
