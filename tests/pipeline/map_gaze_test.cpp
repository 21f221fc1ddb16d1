// The pipeline's stages run on their own, as a user with their own tracking would run them:
// map_gaze with a given trajectory (the synthetic recording's true poses at the gaze samples'
// times) gives what the recording's floor says — the written gaze looked up with the true poses —
// to the millimetre (the poses are interpolated from the TUM file's rounded numbers).
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "attention4d/pipeline/map_gaze.hpp"
#include "attention4d/pipeline/synthetic_recording.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

TEST(PipelineStages, MapGazeWithTheTruePosesGivesTheFloor) {
    const std::string folder = test::temporary_folder("map_gaze_stage");
    SynthOptions synth;
    synth.scenario = "static-walk";
    synth.out = folder + "/recording";
    synth.duration_s = 2.0;
    synth.width = 480, synth.height = 270;
    synth.quiet = true;
    // No B-frames: the frame times a4d process reads from OpenCV are 0 for a B-frame video's last
    // frames until the reader takes the container's presentation timestamps.
    synth.codec = SynthCodec::mpeg4;
    const SynthSummary made = write_synthetic_recording(synth);

    ::setenv("A4D_VALIDATION", "1", 1);
    std::shared_ptr<ValidationLog> log;
    {
        const std::unique_ptr<Recording> recording = open_recording(synth.out);
        RunState run;
        RunScene scene(synth.out + "/map.glb", "", &run.trace);
        log = scene.context().validation_log();
        ProcessOptions options;
        options.out = folder + "/out";
        options.quiet = true;
        std::filesystem::create_directories(options.out);
        FrameTrack frames;
        frames.tracked = read_tum(synth.out + "/truth/camera_at_gaze.tum");
        run.last_frame_time = frames.tracked.back().time;
        const GazeMapping gaze = map_gaze(*recording, scene, frames, options, run);

        // Every sample in, one row out, in the stream's order.
        EXPECT_EQ(run.summary.gaze_samples, made.gaze_samples);
        EXPECT_EQ(run.summary.rows, made.gaze_samples);
        ASSERT_EQ(gaze.targets.size(), made.gaze_samples);
        const auto rows_of = [&](const char* status) {
            const auto found = gaze.rows_by_status.find(status);
            return found == gaze.rows_by_status.end() ? std::uint64_t(0) : found->second;
        };
        EXPECT_EQ(rows_of("hit"), made.valid_gaze_samples) << "inside the room every valid sample hits";
        EXPECT_EQ(rows_of("invalid_gaze"), made.gaze_samples - made.valid_gaze_samples);

        // Against the floor, sample by sample.
        CsvRows truth(synth.out + "/truth/gaze.csv");
        const std::size_t status = truth.column("floor_status"), object = truth.column("floor_object"), x = truth.column("floor_x_m");
        CsvRows rows(options.out + "/gaze_hits.csv");
        const std::size_t row_status = rows.column("status"), row_object = rows.column("object"), row_x = rows.column("world_x_m"),
                          pose_source = rows.column("pose_source");
        std::vector<std::string> t, r;
        std::size_t hits = 0, same_object = 0, within_1mm = 0;
        double worst_m = 0;
        while (truth.next(t)) {
            ASSERT_TRUE(rows.next(r)) << "gaze_hits.csv has fewer rows than the truth";
            if (t[status] != "hit") continue;
            ++hits;
            EXPECT_EQ(r[row_status], "hit");
            EXPECT_EQ(r[pose_source], "tracked");
            same_object += r[row_object] == t[object];
            const Eigen::Vector3d ours(rows.number(r, row_x), rows.number(r, row_x + 1), rows.number(r, row_x + 2));
            const Eigen::Vector3d floor(truth.number(t, x), truth.number(t, x + 1), truth.number(t, x + 2));
            within_1mm += (ours - floor).norm() < 1e-3;
            worst_m = std::max(worst_m, (ours - floor).norm());
        }
        std::printf("%zu hits: %zu on the floor's object, %zu within 1 mm of its point (worst %.2g m)\n", hits, same_object, within_1mm, worst_m);
        EXPECT_EQ(hits, made.valid_gaze_samples);
        EXPECT_EQ(same_object, hits);
        EXPECT_EQ(within_1mm, hits);
    }
    test::expect_no_validation_errors(*log);
    ::unsetenv("A4D_VALIDATION");
}

}  // namespace
}  // namespace a4d
