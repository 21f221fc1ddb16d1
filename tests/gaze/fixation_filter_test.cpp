// I-VT fixations: a synthetic scan path with known fixations, saccades, a blink to fill and a
// gap not to; head-motion compensation with world-frame directions; and the real Pupil Invisible
// recording against the device's own fixation detection.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/gaze/fixation_filter.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/recording.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) / kDegree;
}

Eigen::Vector3d direction(double yaw_deg, double pitch_deg) {
    return Eigen::Vector3d(std::tan(yaw_deg * kDegree), std::tan(pitch_deg * kDegree), 1.0).normalized();
}

TEST(Ivt, FindsTheFixationsOfAKnownScanPath) {
    // 100 Hz. Fixation A at (0°, 0°) 0–0.30 s; saccade to (12°, 0°) in 40 ms; fixation B until
    // 0.80 s with a 50 ms blink inside (filled); then 200 ms of tracking loss (not filled);
    // fixation C at (12.3°, 0°) until 1.30 s (after the gap, so not merged with B); a 40 ms
    // glance at (-5°, 5°) (discarded); fixation D at (0°, 0°) to 1.80 s, interrupted at 1.50 s by
    // a 30 ms glitch 0.3° away (merged).
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0, 0.03);
    std::vector<FixationInput> samples;
    for (int i = 0; i < 180; ++i) {
        const double t = 0.01 * i;
        double yaw = 0, pitch = 0;
        bool valid = true;
        if (t < 0.295) {
        } else if (t < 0.335) {
            yaw = 12.0 * (t - 0.295) / 0.04;
        } else if (t < 0.795) {
            yaw = 12.0;
            valid = !(t > 0.5 && t < 0.555);
        } else if (t < 0.995) {
            valid = false;
        } else if (t < 1.295) {
            yaw = 12.3;
        } else if (t < 1.335) {
            yaw = -5, pitch = 5;
        } else {
            yaw = t > 1.495 && t < 1.525 ? 0.3 : 0.0;
        }
        samples.push_back({t, valid, direction(yaw + noise(rng), pitch + noise(rng))});
    }
    const IvtResult r = detect_fixations(samples);
    for (const Fixation& f : r.fixations) std::printf("fixation %.2f–%.2f s (%.0f ms), dispersion %.2f°\n", f.start, f.end, 1e3 * f.duration, f.dispersion_deg);
    ASSERT_EQ(r.fixations.size(), 4u);
    EXPECT_NEAR(r.fixations[0].start, 0.0, 0.011);
    EXPECT_NEAR(r.fixations[0].end, 0.28, 0.021);
    EXPECT_NEAR(r.fixations[1].start, 0.35, 0.021);
    EXPECT_NEAR(r.fixations[1].end, 0.79, 0.011);  // through the filled blink
    EXPECT_NEAR(r.fixations[2].start, 1.0, 0.011);
    EXPECT_NEAR(r.fixations[3].end, 1.79, 0.011);
    EXPECT_LT(r.fixations[3].start, 1.40);          // the glitch did not split D
    EXPECT_NEAR(angle_between(r.fixations[1].direction, direction(12, 0)), 0, 0.05);
    EXPECT_EQ(r.movement[31], GazeMovement::saccade);
    EXPECT_EQ(r.movement[90], GazeMovement::unknown);  // in the long gap
    EXPECT_EQ(r.fixation_of_sample[52], 1);            // a filled blink sample belongs to B
}

TEST(Ivt, WorldFrameDirectionsCompensateHeadMotion) {
    // The head turns at 60°/s while the eyes hold a point in the world (the vestibulo-ocular
    // reflex): in the head frame the gaze sweeps at 60°/s, in the world it stands still.
    std::vector<FixationInput> head, world;
    const Eigen::Vector3d target = direction(0, 0);
    for (int i = 0; i < 100; ++i) {
        const double t = 0.01 * i;
        const Eigen::Matrix3d world_from_head = Eigen::AngleAxisd(-30 * kDegree + 60 * kDegree * t, Eigen::Vector3d::UnitY()).toRotationMatrix();
        head.push_back({t, true, world_from_head.transpose() * target});
        world.push_back({t, true, target});
    }
    EXPECT_EQ(detect_fixations(head).fixations.size(), 0u);
    ASSERT_EQ(detect_fixations(world).fixations.size(), 1u);
    EXPECT_NEAR(detect_fixations(world).fixations[0].duration, 1.0, 0.011);
}

// The scan path of the test above sampled at `rate_hz`.
std::vector<FixationInput> scan_path(double rate_hz, double jitter_s = 0) {
    std::mt19937 rng(2);
    std::normal_distribution<double> noise(0, 0.03);
    std::uniform_real_distribution<double> late(-jitter_s, jitter_s);
    std::vector<FixationInput> samples;
    for (int i = 0; i / rate_hz < 1.8 - 1e-9; ++i) {
        const double t = i / rate_hz + late(rng);
        double yaw = 0;
        bool valid = true;
        if (t >= 0.295 && t < 0.335) yaw = 12.0 * (t - 0.295) / 0.04;
        else if (t >= 0.335 && t < 0.795) yaw = 12.0;
        else if (t >= 0.795 && t < 0.995) valid = false;
        else if (t >= 0.995 && t < 1.295) yaw = 12.3;
        else if (t >= 1.295 && t < 1.335) yaw = -5;
        samples.push_back({t, valid, direction(yaw + noise(rng), noise(rng))});
    }
    return samples;
}

TEST(Ivt, FindsFixationsAt50Hz) {
    // At 50 Hz the 20 ms window holds a single sample: without widening no velocity is known.
    const IvtResult r = detect_fixations(scan_path(50));
    EXPECT_NEAR(r.velocity_window_s, 0.060, 1e-9);  // 3 periods: the neighbours on either side
    EXPECT_TRUE(r.no_velocity_reason.empty());
    ASSERT_EQ(r.fixations.size(), 4u);  // A, B, C, D (the 40 ms glance is two samples, not a fixation)
    EXPECT_NEAR(r.fixations[0].start, 0.0, 1e-9);
    EXPECT_NEAR(r.fixations[1].end, 0.78, 0.021);
    EXPECT_NEAR(r.fixations[2].start, 1.0, 0.021);
    // At 100 Hz and above the window stays what was asked for.
    EXPECT_NEAR(detect_fixations(scan_path(100)).velocity_window_s, 0.030, 1e-9);
    EXPECT_NEAR(detect_fixations(scan_path(200)).velocity_window_s, 0.020, 1e-9);
}

TEST(Ivt, JitteredTimestampsKeepTheirNeighbours) {
    // 100 Hz with ±2 ms of timestamp jitter: a ±10 ms half window would lose a neighbour now and
    // then, and the sample would have no velocity.
    const std::vector<FixationInput> samples = scan_path(100, 0.002);
    const IvtResult r = detect_fixations(samples);
    std::size_t unknown_valid = 0;
    for (std::size_t i = 1; i + 1 < samples.size(); ++i) unknown_valid += samples[i].valid && samples[i - 1].valid && !std::isfinite(r.velocity_deg_s[i]);
    EXPECT_EQ(unknown_valid, 0u);
    EXPECT_EQ(r.fixations.size(), 4u);
}

TEST(Ivt, SaysWhyNoVelocityIsKnown) {
    std::vector<FixationInput> samples = scan_path(100);
    for (FixationInput& s : samples) s.valid = false;
    samples[10].valid = true;
    const IvtResult r = detect_fixations(samples);
    EXPECT_TRUE(r.fixations.empty());
    EXPECT_EQ(r.no_velocity_reason, "1 of 180 samples have a gaze direction (valid gaze with a camera pose): a velocity needs two");
    samples[100].valid = true;  // two, a second apart
    EXPECT_EQ(detect_fixations(samples).no_velocity_reason, "no two of the 2 samples with a gaze direction lie within 30 ms of each other");
    EXPECT_EQ(detect_fixations({}).no_velocity_reason, "there are no gaze samples");
}

TEST(Ivt, BadSettingsAreRefused) {
    IvtSettings s;
    s.median_window = 2;
    EXPECT_THROW(detect_fixations({}, s), Error);
    s = {};
    s.threshold_deg_s = 0;
    EXPECT_THROW(detect_fixations({}, s), Error);
}

// The real Pupil Invisible export: our I-VT on its gaze (head frame, through its rational lens
// model) against the fixations Pupil Cloud detected. Different detectors (Pupil's compensates
// head motion with optical flow and uses its own thresholds), so this measures agreement.
TEST(Ivt, AgreesWithPupilCloudsFixationsOnARealRecording) {
    A4D_REQUIRE_DATA("pupil-cloud-export", folder);
    const std::unique_ptr<Recording> r = open_recording(folder);
    std::vector<FixationInput> samples;
    r->read_gaze([&](const GazeSample& s) {
        samples.push_back({s.time, s.valid, s.valid ? pixel_to_ray(r->camera(), s.pixel) : Eigen::Vector3d::UnitZ()});
    });
    // Their fixations are in UTC nanoseconds; ours are seconds after info.json's start.
    const std::int64_t start_time_ns = read_json_file(folder + "/info.json", "recording info")["start_time"].get<std::int64_t>();
    IvtSettings settings;
    settings.threshold_deg_s = 100;  // Tobii's "Attention" filter for head-worn trackers
    const IvtResult ours = detect_fixations(samples, settings);
    // Theirs, as intervals.
    CsvRows rows(folder + "/fixations.csv");
    const std::size_t start = rows.column("start timestamp [ns]"), end = rows.column("end timestamp [ns]");
    std::vector<std::pair<double, double>> theirs;
    std::vector<std::string> fields;
    while (rows.next(fields)) {
        theirs.emplace_back((rows.integer(fields, start) - start_time_ns) * 1e-9, (rows.integer(fields, end) - start_time_ns) * 1e-9);
    }
    // Per sample: in a fixation by ours, by theirs.
    std::size_t both = 0, either = 0, only_ours = 0, only_theirs = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        while (k < theirs.size() && theirs[k].second < samples[i].time) ++k;
        const bool in_theirs = k < theirs.size() && samples[i].time >= theirs[k].first;
        const bool in_ours = ours.fixation_of_sample[i] >= 0;
        both += in_ours && in_theirs;
        either += in_ours || in_theirs;
        only_ours += in_ours && !in_theirs;
        only_theirs += in_theirs && !in_ours;
    }
    const double agreement = double(both) / double(either);
    std::printf("Pupil Cloud: %zu fixations, ours (I-VT 100 deg/s) %zu; samples in a fixation by both %zu, only ours %zu, only "
                "theirs %zu: agreement (intersection over union) %.3f\n",
                theirs.size(), ours.fixations.size(), both, only_ours, only_theirs, agreement);
    EXPECT_EQ(theirs.size(), 193u);
    EXPECT_GT(agreement, 0.85);  // measured 0.879, 191 fixations
    EXPECT_NEAR(double(ours.fixations.size()), double(theirs.size()), 0.1 * theirs.size());
}

}  // namespace
}  // namespace a4d
