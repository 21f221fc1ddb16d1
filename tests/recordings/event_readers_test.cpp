// Events of both formats: the real Tobii sync-port stream and Pupil Cloud's events.csv read with
// their times on the gaze clock; damaged lines named with file and line and skipped (or thrown
// without a handler); a Pupil time too far from the start to be one refused, not wrapped.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/event_readers.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

std::vector<RecordingEvent> all_events(const std::string& path, std::vector<std::string>* malformed = nullptr,
                                       EventReadStatistics* statistics = nullptr) {
    std::vector<RecordingEvent> events;
    MalformedLineCallback on_malformed;
    if (malformed) on_malformed = [malformed](const std::string& m) { malformed->push_back(m); };
    const EventReadStatistics s = read_tobii_events(path, [&](const RecordingEvent& e) { events.push_back(e); }, on_malformed);
    if (statistics) *statistics = s;
    return events;
}

// The real recording's eventdata.gz: 18 sync-port level changes out, starting high — pulses of
// 0.5 s at first, then of 1 s every ~10 s (the times as zcat shows them).
TEST(TobiiEvents, TheRealSyncPortStream) {
    A4D_REQUIRE_DATA("tobii-g3-real/eventdata.gz", path);
    const std::vector<double> times{0.114832, 0.614680, 1.114680, 1.614667, 2.114667, 2.614667, 10.116495, 11.114664, 20.138125,
                                    21.138095, 30.169336, 31.169379, 40.200613, 41.200613, 50.231908, 51.231878, 60.263141, 61.263141};
    const std::vector<RecordingEvent> events = all_events(path);
    ASSERT_EQ(events.size(), times.size());
    for (std::size_t i = 0; i < events.size(); ++i) {
        EXPECT_DOUBLE_EQ(events[i].time, times[i]) << i;
        EXPECT_EQ(events[i].type, "syncport");
        EXPECT_EQ(events[i].name, "out");
        ASSERT_TRUE(events[i].value.has_value());
        EXPECT_EQ(*events[i].value, i % 2 == 0 ? 1.0 : 0.0) << i;
    }
}

TEST(TobiiEvents, DamagedLinesAreNamedAndSkipped) {
    const std::string path = test::temporary_folder("tobii_events") + "/eventdata.gz";
    test::write_gzip_file(path, R"({"type":"syncport","timestamp":0.5,"data":{"direction":"in","value":1}}
{"type":"syncport","timestamp":0.7,"data":{"direction":"in"}}
not json
{"type":"event","data":{"tag":"start"}}
{"type":"event","timestamp":1.25,"data":{"tag":"trial 1","object":{"n":3}}}
{"type":"syncport","timestamp":1.5,"data":{"direc)");
    std::vector<std::string> malformed;
    EventReadStatistics statistics;
    const std::vector<RecordingEvent> events = all_events(path, &malformed, &statistics);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].name, "in");
    EXPECT_EQ(events[1].type, "event");
    EXPECT_EQ(events[1].name, "trial 1") << "an API event is named by its tag (a joint recording's sync_event matches it)";
    EXPECT_EQ(events[1].detail, R"({"object":{"n":3},"tag":"trial 1"})");
    EXPECT_FALSE(events[1].value.has_value());
    ASSERT_EQ(malformed.size(), 3u);
    EXPECT_NE(malformed[0].find("eventdata.gz:2: a syncport event without"), std::string::npos) << malformed[0];
    EXPECT_NE(malformed[1].find("eventdata.gz:3: not a JSON object"), std::string::npos) << malformed[1];
    EXPECT_NE(malformed[2].find("eventdata.gz:4: no numeric \"timestamp\""), std::string::npos) << malformed[2];
    EXPECT_TRUE(statistics.truncated_last_line);
    EXPECT_EQ(statistics.malformed_lines, 3u);
    // Without a handler the first bad line is an error.
    EXPECT_NE(test::error_message([&] { all_events(path); }).find("eventdata.gz:2:"), std::string::npos);
}

// Pupil Cloud's events.csv: recording.begin at the start (info.json's start_time), .end at its
// duration (121.747 s).
TEST(PupilEvents, TheRealExportsBeginAndEnd) {
    A4D_REQUIRE_DATA("pupil-cloud-export/events.csv", path);
    std::vector<RecordingEvent> events;
    read_pupil_events(path, 1731061673794000000, [&](const RecordingEvent& e) { events.push_back(e); });
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].name, "recording.begin");
    EXPECT_EQ(events[0].type, "recording");
    EXPECT_DOUBLE_EQ(events[0].time, 0.0);
    EXPECT_EQ(events[1].name, "recording.end");
    EXPECT_NEAR(events[1].time, 121.747, 1e-9);
}

// A timestamp whose distance to the start does not fit in 64 bits of nanoseconds is refused with
// its line (it used to wrap round: signed overflow, undefined behaviour) — in every Pupil reader.
TEST(PupilEvents, ATimeTooFarFromTheStartIsRefusedNotWrapped) {
    const std::string folder = test::temporary_folder("pupil_far_times");
    test::write_text_file(folder + "/events.csv", "recording id,timestamp [ns],name,type\nx,-9000000000000000000,far,recording\nx,1636035062000000000,near,recording\n");
    std::vector<RecordingEvent> events;
    std::vector<std::string> malformed;
    read_pupil_events(folder + "/events.csv", 1636035061000000000, [&](const RecordingEvent& e) { events.push_back(e); },
                      [&](const std::string& m) { malformed.push_back(m); });
    ASSERT_EQ(events.size(), 1u);
    EXPECT_DOUBLE_EQ(events[0].time, 1.0);
    ASSERT_EQ(malformed.size(), 1u);
    EXPECT_NE(malformed[0].find("events.csv:2: column 'timestamp [ns]' holds '-9000000000000000000', too far from the recording's start"),
              std::string::npos)
        << malformed[0];
    test::write_text_file(folder + "/gaze.csv", "timestamp [ns],gaze x [px],gaze y [px]\n-9000000000000000000,1,1\n");
    EXPECT_NE(test::error_message([&] { read_pupil_gaze(folder + "/gaze.csv", 1636035061000000000, [](const GazeSample&) {}); })
                  .find("gaze.csv:2: column 'timestamp [ns]' holds '-9000000000000000000', too far"),
              std::string::npos);
}

}  // namespace
}  // namespace a4d
