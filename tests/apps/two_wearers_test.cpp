// Two wearers in one world end to end: `a4d synth --scenario two-wearers` (A walks up to B, they
// look at each other, B turns to the poster and A follows), `a4d study run` on the study it
// writes (each recording tracked, then each wearer's gaze mapped with the other in the world), and
// `a4d eval --joint` against the truth; then the same with B's tracking lost for a stretch.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "attention4d/core/json_file.hpp"
#include "attention4d/core/table_reader.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace a4d {
namespace {

class TwoWearers : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        root_ = new std::string(test::temporary_folder("two_wearers"));
        std::string output;
        ASSERT_EQ(test::run_a4d("synth --scenario two-wearers --duration 13 --size 480x270 --quiet --out '" + *root_ + "/synth'", output), 0) << output;
        ASSERT_EQ(test::run_a4d("study run '" + *root_ + "/synth/study.json' --out '" + *root_ + "/out'", output), 0) << output;
        EXPECT_NE(output.find("joint pair: finished"), std::string::npos) << output;
        EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
        log_ = new std::string(output);
    }
    static void TearDownTestSuite() {
        delete root_;
        delete log_;
    }
    static std::string* root_;
    static std::string* log_;
};
std::string* TwoWearers::root_ = nullptr;
std::string* TwoWearers::log_ = nullptr;

// Every device a4d made said the validation layer was silent.
void expect_validation_silent(const std::string& output) {
    for (std::size_t at = output.find("[validation]"); at != std::string::npos; at = output.find("[validation]", at + 1))
        EXPECT_EQ(output.compare(at, 34, "[validation] 0 errors, 0 warnings\n"), 0) << output.substr(at, 80);
}

TEST_F(TwoWearers, TheirGazeOnEachOtherAndTheirEpisodesMeetTheTruth) {
    expect_validation_silent(*log_);
    std::string output;
    ASSERT_EQ(test::run_a4d("eval --joint '" + *root_ + "/out/joint/pair' --truth '" + *root_ + "/synth' --json", output), 0) << output;
    const nlohmann::json e = nlohmann::json::parse(output.substr(output.find('{')));
    ASSERT_EQ(e["hits"].size(), 2u);
    for (const nlohmann::json& h : e["hits"]) {
        std::printf("%s on %s: %d of the floor's %d samples, %d of ours\n", h["wearer"].get<std::string>().c_str(), h["other"].get<std::string>().c_str(),
                    h["agreed"].get<int>(), h["floor_on_other"].get<int>(), h["ours_on_other"].get<int>());
        EXPECT_GT(h["floor_on_other"].get<int>(), 300) << "the story has each look at the other for seconds";
        EXPECT_GE(h["agreement"].get<double>(), 0.98) << h.dump();
    }
    for (const nlohmann::json& c : e["clocks"]) EXPECT_LE(std::abs(c["error_s"].get<double>()), c["frame_period_s"].get<double>()) << c.dump();
    // The episodes: ours as the floor's (the written gaze with every true pose) — precision, recall,
    // onsets within 80 ms; against the truth (the exact gaze) every true episode found, and no
    // worse than the floor: where a look skirts an AOI's edge the eye tracker's noise alone makes
    // or moves an episode, for the floor as for us.
    std::map<std::string, std::map<std::string, nlohmann::json>> by;  // kind → of → score
    for (const nlohmann::json& s : e["episodes"]) {
        std::printf("%s %s: %d true, %d found, precision %.3f, recall %.3f, onset error max %.0f ms\n", s["kind"].get<std::string>().c_str(),
                    s["of"].get<std::string>().c_str(), s["truth"].get<int>(), s["found"].get<int>(), s["precision"].get<double>(),
                    s["recall"].get<double>(), 1e3 * s["onset_error_max_s"].get<double>());
        by[s["kind"].get<std::string>()][s["of"].get<std::string>()] = s;
    }
    for (const char* kind : {"mutual_gaze", "joint_attention"}) {
        const nlohmann::json& to_floor = by[kind]["ours_to_floor"];
        EXPECT_GE(to_floor["truth"].get<int>(), 1) << to_floor.dump();
        EXPECT_GE(to_floor["precision"].get<double>(), 0.95) << to_floor.dump();
        EXPECT_GE(to_floor["recall"].get<double>(), 0.95) << to_floor.dump();
        EXPECT_LE(to_floor["onset_error_max_s"].get<double>(), 0.08) << to_floor.dump();
        const nlohmann::json &ours = by[kind]["ours"], &floor = by[kind]["floor"];
        EXPECT_GE(ours["truth"].get<int>(), 1) << ours.dump();
        EXPECT_GE(ours["recall"].get<double>(), 0.95) << ours.dump();
        EXPECT_GE(ours["precision"].get<double>(), floor["precision"].get<double>() - 0.05) << ours.dump() << floor.dump();
        EXPECT_LE(ours["onset_error_max_s"].get<double>(), floor["onset_error_max_s"].get<double>() + 0.08) << ours.dump() << floor.dump();
    }
    // The pair's table: both ordered pairs, B leading to the poster, A beginning the mutual gaze.
    TableReader table(*root_ + "/out/joint/pair/social_metrics.csv", "social metrics");
    const std::size_t looker = table.column("looker"), led = table.column("joint_attention_led"), initiated = table.column("mutual_gaze_initiated"),
                      looks = table.column("face_looks"), first = table.column("time_to_first_face_look_ms");
    std::vector<std::string> row;
    int rows = 0;
    while (table.next(row)) {
        ++rows;
        EXPECT_GE(std::stoi(row[looks]), 1);
        EXPECT_GT(table.number(row[first]), 4000.0) << "A walks in first";
        if (row[looker] == "B") EXPECT_GE(std::stoi(row[led]), 1) << "B turned to the poster first";
        if (row[looker] == "A") EXPECT_EQ(std::stoi(row[initiated]), 1) << "A looked at B's face first";
    }
    EXPECT_EQ(rows, 2);
    const nlohmann::json summary = read_json_file(*root_ + "/out/joint/pair/joint_summary.json", "joint summary");
    EXPECT_EQ(summary["state"], "finished");
    EXPECT_EQ(summary["wearers"][1]["clock"], "event");
    // Run again: nothing changed, nothing redone.
    ASSERT_EQ(test::run_a4d("study run '" + *root_ + "/synth/study.json' --out '" + *root_ + "/out'", output), 0) << output;
    EXPECT_NE(output.find("joint pair: finished before with the same wearers' runs: not redone"), std::string::npos) << output;
}

// The joint recording's report.html in Chromium: the pair's table and bars are the files', every
// episode listed, both paths drawn, each wearer where their trajectory has them at a clicked time.
TEST_F(TwoWearers, ItsReportShowsBothWearersOnOneClock) {
    const std::string folder = *root_ + "/out/joint/pair";
    ASSERT_TRUE(fs::exists(folder + "/report.html"));
    std::string browser;
    EXPECT_EQ(test::check_report_in_browser(folder, browser), 0) << browser;
    std::printf("%s", browser.c_str());
}

// B's tracking lost for 1.5 s: B is absent from A's world then, and A's samples say so.
TEST_F(TwoWearers, AWearerLostForAStretchIsAbsentAndTheSamplesSaySo) {
    const std::string out = *root_ + "/out_lost";
    fs::copy(*root_ + "/out", out, fs::copy_options::recursive);
    fs::remove_all(out + "/joint");
    const std::string tracking = out + "/recordings/B/joint/tracking.csv";
    std::vector<std::string> lines;
    {
        std::ifstream in(tracking);
        for (std::string line; std::getline(in, line);) lines.push_back(line);
    }
    // Frames at 5.9–7.4 s on B's clock (6.26–7.76 s on the joint clock, A's): lost, no pose.
    int lost = 0;
    for (std::size_t i = 1; i < lines.size(); ++i) {
        std::vector<std::string> f;
        std::stringstream fields(lines[i]);
        for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
        const double t = std::stod(f[1]);
        if (t < 5.9 || t > 7.4) continue;
        f[2] = "lost";
        for (std::size_t c = 9; c <= 15; ++c) f[c].clear();
        std::string joined;
        for (std::size_t c = 0; c < f.size(); ++c) joined += (c ? "," : "") + f[c];
        while (std::count(joined.begin(), joined.end(), ',') < std::count(lines[i].begin(), lines[i].end(), ',')) joined += ',';
        lines[i] = joined;
        ++lost;
    }
    ASSERT_GT(lost, 30);
    {
        std::ofstream rewritten(tracking);
        for (const std::string& line : lines) rewritten << line << '\n';
    }
    std::string output;
    ASSERT_EQ(test::run_a4d("study run '" + *root_ + "/synth/study.json' --out '" + out + "'", output), 0) << output;
    EXPECT_NE(output.find("B/joint: finished before"), std::string::npos) << output;
    TableReader hits(out + "/joint/pair/A/gaze_hits.csv", "gaze hits");
    const std::size_t time = hits.column("time_s"), object = hits.column("object"), absent = hits.column("absent_wearers");
    std::vector<std::string> row;
    int absent_in_stretch = 0, in_stretch = 0, on_b_while_absent = 0, before_b_started = 0;
    while (hits.next(row)) {
        const double t = hits.number(row[time]);
        if (row[absent] == "B" && row[object] == "B") ++on_b_while_absent;
        if (t > 6.30 && t < 7.72) {
            ++in_stretch;
            absent_in_stretch += row[absent] == "B";
        }
        if (t < 0.3) before_b_started += row[absent] == "B";
    }
    EXPECT_EQ(on_b_while_absent, 0);
    EXPECT_EQ(absent_in_stretch, in_stretch) << "every sample while B was lost says B is absent";
    EXPECT_GT(in_stretch, 100);
    EXPECT_GT(before_b_started, 25) << "B's recording starts 0.36 s after A's: absent before";
    // The mutual gaze of the full run (5.6–8.0 s) has no part inside B's lost stretch.
    TableReader episodes(out + "/joint/pair/social_episodes.csv", "social episodes");
    const std::size_t kind = episodes.column("kind"), start = episodes.column("start_s"), end = episodes.column("end_s");
    int mutual = 0;
    while (episodes.next(row)) {
        if (row[kind] != "mutual_gaze") continue;
        ++mutual;
        const double s = episodes.number(row[start]), e = episodes.number(row[end]);
        EXPECT_TRUE(e <= 6.31 || s >= 7.72) << s << " – " << e;
    }
    EXPECT_GE(mutual, 1);
}

}  // namespace
}  // namespace a4d
