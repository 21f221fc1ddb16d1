// gaze_hits.csv: one row per sample whatever its status, 21 columns every row, numbers that read
// back to the same doubles, names quoted only when they must be, and a disk that refuses a write
// reported with the file.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/gaze/gaze_hits_writer.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

TEST(GazeHitsCsv, HasARowForEverySampleWithItsStatus) {
    const std::string path = test::temporary_folder("gaze_hits") + "/gaze_hits.csv";
    {
        GazeHitsWriter writer(path, [](std::uint32_t id) { return id == 7 ? std::string("mug") : std::to_string(id); },
                              [](std::uint32_t c) { return c == 2 ? std::string("object") : std::to_string(c); });
        GazeQuery query{{812.25, 402.0625}, true, true, Pose::Identity()};
        GazeHit hit;
        hit.status = GazeStatus::hit;
        hit.object_id = 7;
        hit.category = 2;
        hit.aoi = "handle";
        hit.part = 1;
        hit.primitive = 1234;
        hit.source_triangle = 77;
        hit.texel = 99999;
        hit.world_point = {0.1, -0.2, 1.0 / 3.0};
        hit.model_point = {0.01, 0.02, 0.03};
        hit.distance = 1.2345678901234567;
        writer.write(0.01, query, hit, "tracked", "predicted");
        for (GazeStatus status : {GazeStatus::miss, GazeStatus::no_pose, GazeStatus::outside_image}) {
            GazeHit other;
            other.status = status;
            writer.write(0.02, query, other, "imu");
        }
        GazeQuery blink{{std::nan(""), std::nan("")}, false, true, Pose::Identity()};
        GazeHit invalid;
        invalid.status = GazeStatus::invalid_gaze;
        writer.write(0.05, blink, invalid, "none");
        EXPECT_EQ(writer.rows(), 5u);
    }
    CsvRows rows(path);
    const std::size_t status = rows.column("status"), object = rows.column("object"), distance = rows.column("distance_m"),
                      world_z = rows.column("world_z_m"), x = rows.column("gaze_x_px"), aoi = rows.column("aoi"),
                      object_pose = rows.column("object_pose_source");
    std::vector<std::string> fields;
    std::vector<std::string> statuses;
    while (rows.next(fields)) {
        EXPECT_EQ(fields.size(), 21u) << "line " << rows.line_number();
        statuses.push_back(fields[status]);
        if (fields[status] == "hit") {
            EXPECT_EQ(fields[object], "mug");
            EXPECT_EQ(fields[aoi], "handle");
            EXPECT_EQ(fields[object_pose], "predicted");
            EXPECT_EQ(rows.number(fields, distance), 1.2345678901234567);  // exact round trip
            EXPECT_EQ(rows.number(fields, world_z), 1.0 / 3.0);
            EXPECT_EQ(rows.number(fields, x), 812.25);
        } else {
            EXPECT_TRUE(fields[object].empty());
            EXPECT_TRUE(fields[object_pose].empty());
        }
    }
    EXPECT_EQ(statuses, (std::vector<std::string>{"hit", "miss", "no_pose", "outside_image", "invalid_gaze"}));
}

TEST(GazeHitsCsv, QuotesNamesThatNeedItAndReportsARefusedWrite) {
    const std::string path = test::temporary_folder("gaze_hits_quotes") + "/gaze_hits.csv";
    {
        GazeHitsWriter writer(path, [](std::uint32_t) { return std::string("cup, \"blue\""); });
        GazeHit hit;
        hit.status = GazeStatus::hit;
        writer.write(0, {{1, 1}, true, true, Pose::Identity()}, hit, "tracked");
    }
    std::ifstream in(path);
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    EXPECT_NE(row.find(",\"cup, \"\"blue\"\"\","), std::string::npos) << row;
    EXPECT_NE(test::error_message([] { GazeHitsWriter("/nonexistent/folder/gaze_hits.csv"); }).find("/nonexistent/folder/gaze_hits.csv: cannot create"),
              std::string::npos);
    // A full disk: /dev/full accepts the open and refuses the writes.
    if (std::ifstream("/dev/full").good()) {
        const std::string message = test::error_message([] {
            GazeHitsWriter writer("/dev/full");
            GazeHit hit;
            for (int i = 0; i < 100000; ++i) writer.write(i, {{1, 1}, true, true, Pose::Identity()}, hit, "tracked");
            writer.flush();
        });
        EXPECT_NE(message.find("/dev/full"), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace a4d
