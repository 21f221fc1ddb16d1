// AOI metrics on a hand-made session whose every figure is worked out in the comments.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/gaze/aoi_metrics.hpp"
#include "attention4d/gaze/event_tables.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

// 2 s at 100 Hz; five fixations: F0 0.10–0.40 s and F1 0.50–0.70 s on object 1's "poster",
// F2 0.80–1.10 s on object 2 (no labels), F3 1.20–1.50 s on object 1's "frame", F4 1.60–1.80 s
// on the poster again. Samples inside a fixation hit its target, the others hit nothing.
struct Session {
    IvtResult fixations;
    std::vector<Target> samples;
    std::vector<double> durations;
};

Session make_session() {
    Session s;
    const std::vector<std::tuple<int, int, Target>> plan{{10, 39, {true, 1, "poster"}},
                                                        {50, 69, {true, 1, "poster"}},
                                                        {80, 109, {true, 2, ""}},
                                                        {120, 149, {true, 1, "frame"}},
                                                        {160, 179, {true, 1, "poster"}}};
    s.samples.assign(200, Target{});
    s.durations.assign(200, 0.01);
    s.fixations.fixation_of_sample.assign(200, -1);
    for (const auto& [first, last, target] : plan) {
        Fixation f;
        f.first = static_cast<std::size_t>(first);
        f.last = static_cast<std::size_t>(last);
        f.start = 0.01 * first;
        f.end = 0.01 * last;
        f.duration = f.end - f.start + 0.01;
        for (int k = first; k <= last; ++k) {
            s.samples[static_cast<std::size_t>(k)] = target;
            s.fixations.fixation_of_sample[static_cast<std::size_t>(k)] = static_cast<int>(s.fixations.fixations.size());
        }
        s.fixations.fixations.push_back(f);
    }
    return s;
}

const AoiMetrics& row(const std::vector<AoiMetrics>& rows, std::uint32_t object, const std::string& aoi) {
    for (const AoiMetrics& m : rows)
        if (m.object_id == object && m.aoi == aoi) return m;
    throw Error("no row for object " + std::to_string(object) + " '" + aoi + "'");
}

TEST(AoiMetrics, AreTheDefinitionsWorkedOutByHand) {
    const Session s = make_session();
    const std::vector<Target> targets = fixation_targets(s.fixations, s.samples);
    ASSERT_EQ(targets.size(), 5u);
    EXPECT_EQ(targets[3].aoi, "frame");
    const auto rows = aoi_metrics(s.fixations, targets, s.samples, s.durations, 0.0, 2.0);
    ASSERT_EQ(rows.size(), 4u);  // object 1 as a whole, its poster and frame; object 2 as a whole

    // The poster: first fixated at 0.10 s for 0.30 s; 3 fixations (0.3 + 0.2 + 0.2 s); F0 and F1
    // are one visit (0.10–0.70 s), F4 a revisit (1.60–1.80 s); 70 samples of 10 ms = 35% of 2 s.
    const AoiMetrics& poster = row(rows, 1, "poster");
    EXPECT_NEAR(poster.time_to_first_fixation_s, 0.10, 1e-12);
    EXPECT_NEAR(poster.first_fixation_duration_s, 0.30, 1e-12);
    EXPECT_EQ(poster.fixation_count, 3u);
    EXPECT_NEAR(poster.total_fixation_duration_s, 0.70, 1e-12);
    EXPECT_NEAR(poster.average_fixation_duration_s, 0.70 / 3, 1e-12);
    EXPECT_EQ(poster.visits, 2u);
    EXPECT_EQ(poster.revisits, 1u);
    EXPECT_NEAR(poster.total_visit_duration_s, 0.60 + 0.20, 1e-12);
    EXPECT_NEAR(poster.percent_time_seen, 35.0, 1e-9);

    // Object 1 as a whole: F0, F1 | F2 elsewhere | F3, F4: 4 fixations, 2 visits of 0.6 s each.
    const AoiMetrics& one = row(rows, 1, "*");
    EXPECT_EQ(one.fixation_count, 4u);
    EXPECT_NEAR(one.total_fixation_duration_s, 1.0, 1e-12);
    EXPECT_EQ(one.visits, 2u);
    EXPECT_NEAR(one.total_visit_duration_s, 1.2, 1e-12);
    EXPECT_NEAR(one.percent_time_seen, 50.0, 1e-9);

    const AoiMetrics& frame = row(rows, 1, "frame");
    EXPECT_NEAR(frame.time_to_first_fixation_s, 1.20, 1e-12);
    EXPECT_EQ(frame.visits, 1u);
    EXPECT_EQ(frame.revisits, 0u);
    const AoiMetrics& two = row(rows, 2, "*");
    EXPECT_EQ(two.fixation_count, 1u);
    EXPECT_NEAR(two.percent_time_seen, 15.0, 1e-9);
    // Relative to a later interval start.
    EXPECT_NEAR(row(aoi_metrics(s.fixations, targets, s.samples, s.durations, 0.05, 2.0), 1, "poster").time_to_first_fixation_s, 0.05, 1e-12);
}

TEST(AoiMetrics, AFixationTakesTheTargetMostOfItsSamplesHit) {
    Session s = make_session();
    // F2 (30 samples): 12 on object 3, 18 on nothing → no target. F3: 16 frame, 14 poster → frame.
    for (int k = 80; k < 98; ++k) s.samples[static_cast<std::size_t>(k)] = Target{};
    for (int k = 98; k <= 109; ++k) s.samples[static_cast<std::size_t>(k)] = {true, 3, ""};
    for (int k = 136; k <= 149; ++k) s.samples[static_cast<std::size_t>(k)] = {true, 1, "poster"};
    const auto targets = fixation_targets(s.fixations, s.samples);
    EXPECT_FALSE(targets[2].hit);
    EXPECT_EQ(targets[3].aoi, "frame");
    // With F2 on nothing, F1 and F3 are not consecutive on object 1 either way: a fixation on
    // nothing still ends a visit.
    const auto rows = aoi_metrics(s.fixations, targets, s.samples, s.durations, 0.0, 2.0);
    EXPECT_EQ(row(rows, 1, "*").visits, 2u);
    EXPECT_EQ(row(rows, 3, "*").fixation_count, 0u);  // seen (samples) but never fixated
    EXPECT_TRUE(std::isnan(row(rows, 3, "*").time_to_first_fixation_s));
    EXPECT_NEAR(row(rows, 3, "*").percent_time_seen, 6.0, 1e-9);
    EXPECT_THROW(aoi_metrics(s.fixations, targets, s.samples, s.durations, 0.0, 0.0), Error);
}

// The tables as files: one row per fixation and per AOI, the figures above in milliseconds.
TEST(AoiMetrics, AreWrittenAsTablesWithUnitsInTheHeader) {
    const Session s = make_session();
    const auto targets = fixation_targets(s.fixations, s.samples);
    const std::string folder = test::temporary_folder("event_tables");
    std::vector<Eigen::Vector3d> points(targets.size(), Eigen::Vector3d(1.5, 0.25, 3));
    points[2] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    auto name = [](std::uint32_t id) { return id == 1 ? std::string("wall") : std::string("cup"); };
    write_fixations_csv(folder + "/fixations.csv", s.fixations, targets, points, name);
    write_aoi_metrics_csv(folder + "/aoi_metrics.csv", aoi_metrics(s.fixations, targets, s.samples, s.durations, 0.0, 2.0), name);
    CsvRows fixations(folder + "/fixations.csv");
    std::vector<std::string> f;
    int count = 0;
    while (fixations.next(f)) {
        ++count;
        EXPECT_EQ(f.size(), 15u);
        if (count == 1) {
            EXPECT_EQ(f[fixations.column("object")], "wall");
            EXPECT_EQ(f[fixations.column("aoi")], "poster");
            EXPECT_NEAR(fixations.number(f, fixations.column("duration_ms")), 300, 1e-9);
            EXPECT_EQ(fixations.number(f, fixations.column("point_x_m")), 1.5);
        }
        if (count == 3) {
            EXPECT_TRUE(f[fixations.column("point_x_m")].empty());
        }
    }
    EXPECT_EQ(count, 5);
    CsvRows metrics(folder + "/aoi_metrics.csv");
    std::vector<std::string> m;
    bool poster = false;
    while (metrics.next(m)) {
        EXPECT_EQ(m.size(), 12u);
        if (m[metrics.column("aoi")] != "poster") continue;
        poster = true;
        EXPECT_EQ(m[metrics.column("object")], "wall");
        EXPECT_NEAR(metrics.number(m, metrics.column("time_to_first_fixation_ms")), 100, 1e-9);
        EXPECT_NEAR(metrics.number(m, metrics.column("total_fixation_duration_ms")), 700, 1e-9);
        EXPECT_EQ(metrics.integer(m, metrics.column("revisits")), 1);
        EXPECT_NEAR(metrics.number(m, metrics.column("percent_time_seen")), 35, 1e-9);
    }
    EXPECT_TRUE(poster);
    EXPECT_NE(test::error_message([&] { write_aoi_metrics_csv("/nonexistent/aoi_metrics.csv", {}, name); }).find("/nonexistent/aoi_metrics.csv"),
              std::string::npos);
}

}  // namespace
}  // namespace a4d
