// `a4d study` end to end on a study of three synthetic recordings (two participants, one with two
// recordings, labels for two conditions): the group tables against numbers computed here from the
// per-recording files, summed and normalised attention against the recordings' own pages, a kill
// mid-study resumed, a recording with a damaged video failing alone.
#include <sys/stat.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "attention4d/core/json_file.hpp"
#include "attention4d/core/table_text.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace a4d {
namespace {

// A table as text fields, with its header.
struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::size_t column(const std::string& name) const {
        const auto it = std::find(header.begin(), header.end(), name);
        EXPECT_NE(it, header.end()) << name;
        return static_cast<std::size_t>(it - header.begin());
    }
};

Table read_table(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    Table table;
    read_csv_record(in, table.header);
    for (std::vector<std::string> row; read_csv_record(in, row);) table.rows.push_back(row);
    return table;
}

// Every device a4d made reported the validation layer silent.
void expect_validation_silent(const std::string& output) {
    std::size_t devices = 0;
    for (std::size_t at = output.find("[validation]"); at != std::string::npos; at = output.find("[validation]", at + 1)) {
        EXPECT_EQ(output.compare(at, 34, "[validation] 0 errors, 0 warnings\n"), 0) << output.substr(at, 80);
        ++devices;
    }
    EXPECT_GT(devices, 0u) << output;
}

double number(const std::string& text) { return text.empty() ? std::nan("") : std::stod(text); }

struct Recording {
    std::string participant, name, folder, condition;
};

class StudyCommand : public ::testing::Test {
protected:
    // Three 3 s recordings of the field scenario (a tag board carried about), seeds 1-3.
    void SetUp() override {
        root_ = test::temporary_folder("study");
        recordings_ = {{"P01", "s1", root_ + "/rec1", "A"}, {"P01", "s2", root_ + "/rec2", "A"}, {"P02", "s1", root_ + "/rec3", "B"}};
        for (std::size_t i = 0; i < recordings_.size(); ++i) {
            std::string output;
            ASSERT_EQ(test::run_a4d("synth --scenario field --duration 3 --size 640x360 --seed " + std::to_string(i + 1) + " --quiet --out '" +
                                        recordings_[i].folder + "'",
                                    output),
                      0)
                << output;
            expect_validation_silent(output);
        }
        nlohmann::json participants = nlohmann::json::array();
        for (const Recording& r : recordings_) {
            std::string pose;
            std::getline(std::ifstream(r.folder + "/truth/initial_pose.txt"), pose);
            nlohmann::json entry = {{"id", r.name}, {"folder", fs::path(r.folder).filename().string()}, {"initial_pose", pose}};
            if (participants.empty() || participants.back()["id"] != r.participant) {
                participants.push_back({{"id", r.participant}, {"labels", {{"condition", r.condition}}}, {"recordings", nlohmann::json::array()}});
            }
            participants.back()["recordings"].push_back(entry);
        }
        study_ = root_ + "/study.json";
        test::write_text_file(study_, nlohmann::json{{"name", "three"},
                                                     {"map", "rec1/map.glb"},
                                                     {"objects", "rec1/objects.json"},
                                                     {"options", {{"no-overlay", true}}},
                                                     {"participants", participants}}
                                          .dump(2));
    }

    std::string recording_out(const std::string& out, const Recording& r) const { return out + "/recordings/" + r.participant + "/" + r.name; }

    std::string root_, study_;
    std::vector<Recording> recordings_;
};

// The group tables hold what the recordings' own files say: the long tables are theirs row for
// row with the participant, recording and condition first; the summary's per-AOI statistics are
// those of each participant's mean over their recordings; summed attention is the sum of the
// recordings' pages, the mean that of each participant's pages over their attended seconds.
TEST_F(StudyCommand, GroupOutputsAreTheRecordingsOwn) {
    const std::string out = root_ + "/out";
    std::string output;
    ASSERT_EQ(test::run_a4d("study run '" + study_ + "' --out '" + out + "'", output), 0) << output;
    EXPECT_NE(output.find("[3/3] P02/s1: finished"), std::string::npos) << output;
    EXPECT_NE(output.find("study three: 3 processed, 0 unchanged, 0 failed"), std::string::npos) << output;
    expect_validation_silent(output);

    const nlohmann::json summary = read_json_file(out + "/study_summary.json", "study summary");
    EXPECT_EQ(summary["recordings_aggregated"], 3);
    EXPECT_EQ(summary["participants_aggregated"], 2);
    ASSERT_EQ(summary["recordings"].size(), 3u);
    for (std::size_t i = 0; i < recordings_.size(); ++i) {
        const nlohmann::json& entry = summary["recordings"][i];
        const nlohmann::json own = read_json_file(recording_out(out, recordings_[i]) + "/summary.json", "summary");
        EXPECT_EQ(entry["participant"], recordings_[i].participant);
        EXPECT_EQ(entry["state"], "finished");
        EXPECT_EQ(entry["tracking_success_rate"], own["tracking_success_rate"]);
        EXPECT_EQ(entry["gaze_samples"], own["gaze_samples"]);
        EXPECT_GT(own["tracking_success_rate"].get<double>(), 0.9);
    }

    // Long tables: each recording's rows, in order, behind its ids and label.
    for (const char* name : {"aoi_metrics.csv", "fixations.csv"}) {
        const Table group = read_table(out + "/" + name);
        ASSERT_GE(group.header.size(), 3u);
        EXPECT_EQ(std::vector<std::string>(group.header.begin(), group.header.begin() + 3),
                  (std::vector<std::string>{"participant", "recording", "condition"}));
        std::size_t row = 0;
        for (const Recording& r : recordings_) {
            const Table own = read_table(recording_out(out, r) + "/" + name);
            ASSERT_EQ(std::vector<std::string>(group.header.begin() + 3, group.header.end()), own.header) << name;
            for (const auto& fields : own.rows) {
                ASSERT_LT(row, group.rows.size()) << name;
                std::vector<std::string> expected{r.participant, r.name, r.condition};
                expected.insert(expected.end(), fields.begin(), fields.end());
                EXPECT_EQ(group.rows[row++], expected) << name;
            }
        }
        EXPECT_EQ(row, group.rows.size()) << name;
    }
    const Table files = read_table(out + "/gaze_hits_files.csv");
    ASSERT_EQ(files.rows.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_TRUE(fs::exists(out + "/" + files.rows[i][files.column("file")]));
        EXPECT_EQ(std::stoull(files.rows[i][files.column("rows")]), summary["recordings"][i]["gaze_samples"].get<std::uint64_t>());
    }

    // The summary: per participant the mean over their recordings (0 where an AOI was not in a
    // recording's table; time to first fixation only where fixated), then mean, SD and median.
    using Key = std::tuple<std::string, std::string>;  // object, aoi
    std::map<std::string, std::map<Key, std::vector<std::vector<double>>>> per_participant;  // participant → key → recordings' [dwell, ttff]
    std::set<Key> keys;
    for (const Recording& r : recordings_) {
        const Table own = read_table(recording_out(out, r) + "/aoi_metrics.csv");
        for (const auto& fields : own.rows) keys.insert({fields[own.column("object")], fields[own.column("aoi")]});
    }
    ASSERT_FALSE(keys.empty());
    for (const Recording& r : recordings_) {
        const Table own = read_table(recording_out(out, r) + "/aoi_metrics.csv");
        for (const Key& key : keys) {
            std::vector<double> values{0, std::nan("")};
            for (const auto& fields : own.rows) {
                if (Key{fields[own.column("object")], fields[own.column("aoi")]} != key) continue;
                values = {number(fields[own.column("total_fixation_duration_ms")]), number(fields[own.column("time_to_first_fixation_ms")])};
            }
            per_participant[r.participant][key].push_back(values);
        }
    }
    const Table group = read_table(out + "/aoi_metrics_summary.csv");
    std::size_t checked = 0;
    for (const auto& fields : group.rows) {
        const std::string by = fields[group.column("group_by")], value = fields[group.column("group")];
        const Key key{fields[group.column("object")], fields[group.column("aoi")]};
        std::vector<double> dwell, first;
        for (const auto& [participant, by_key] : per_participant) {
            const std::string condition = participant == "P01" ? "A" : "B";
            if (by == "condition" && condition != value) continue;
            double dwell_sum = 0, first_sum = 0;
            int first_n = 0;
            for (const auto& v : by_key.at(key)) {
                dwell_sum += v[0];
                if (std::isfinite(v[1])) first_sum += v[1], ++first_n;
            }
            dwell.push_back(dwell_sum / double(by_key.at(key).size()));
            if (first_n) first.push_back(first_sum / first_n);
        }
        ASSERT_TRUE(by == "all" || by == "condition") << by;
        EXPECT_EQ(std::stoul(fields[group.column("participants")]), dwell.size());
        EXPECT_EQ(std::stoul(fields[group.column("participants_fixated")]), first.size());
        const auto mean = [](const std::vector<double>& v) {
            double s = 0;
            for (double x : v) s += x;
            return v.empty() ? std::nan("") : s / double(v.size());
        };
        EXPECT_NEAR(number(fields[group.column("total_fixation_duration_ms_mean")]), mean(dwell), 1e-6 * (1 + mean(dwell)));
        if (dwell.size() == 2) {
            const double sd = std::abs(dwell[0] - dwell[1]) / std::sqrt(2.0);
            EXPECT_NEAR(number(fields[group.column("total_fixation_duration_ms_sd")]), sd, 1e-6 * (1 + sd));
            EXPECT_NEAR(number(fields[group.column("total_fixation_duration_ms_median")]), mean(dwell), 1e-6 * (1 + mean(dwell)));
        } else {
            EXPECT_EQ(fields[group.column("total_fixation_duration_ms_sd")], "");  // one participant: no SD
        }
        if (!first.empty()) {
            EXPECT_NEAR(number(fields[group.column("time_to_first_fixation_ms_mean")]), mean(first), 1e-6 * (1 + mean(first)));
        } else {
            EXPECT_EQ(fields[group.column("time_to_first_fixation_ms_mean")], "");
        }
        ++checked;
    }
    EXPECT_EQ(checked, keys.size() * 3);  // all, condition A, condition B

    // Attention: the sum page for page; the mean of each participant's pages over their attended seconds.
    std::map<std::string, double> attended;
    for (const Recording& r : recordings_) {
        attended[r.participant] +=
            read_json_file(recording_out(out, r) + "/summary.json", "summary")["attention_attributed_s"].get<double>();
    }
    std::size_t pages = 0;
    for (const auto& entry : fs::directory_iterator(out + "/attention/sum")) {
        if (entry.path().extension() != ".tiff") continue;
        const std::string file = entry.path().filename().string();
        const cv::Mat sum = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
        const cv::Mat mean = cv::imread(out + "/attention/mean/" + file, cv::IMREAD_UNCHANGED);
        ASSERT_EQ(sum.type(), CV_32FC1) << file;
        ASSERT_EQ(mean.type(), CV_32FC1) << file;
        cv::Mat expected_sum = cv::Mat::zeros(sum.size(), CV_64FC1), expected_mean = expected_sum.clone();
        for (const Recording& r : recordings_) {
            const std::string own = recording_out(out, r) + "/attention/" + file;
            if (!fs::exists(own)) continue;
            cv::Mat page;
            cv::imread(own, cv::IMREAD_UNCHANGED).convertTo(page, CV_64FC1);
            ASSERT_EQ(page.size(), sum.size()) << own;
            expected_sum += page;
            expected_mean += page / attended[r.participant] / 2.0;  // two participants
        }
        cv::Mat got;
        sum.convertTo(got, CV_64FC1);
        double max_sum = 0, max_mean = 0;
        cv::minMaxLoc(expected_sum, nullptr, &max_sum);
        cv::minMaxLoc(expected_mean, nullptr, &max_mean);
        EXPECT_GT(max_sum, 0) << file;
        EXPECT_LE(cv::norm(got, expected_sum, cv::NORM_INF), 1e-6 * max_sum) << file;
        mean.convertTo(got, CV_64FC1);
        EXPECT_LE(cv::norm(got, expected_mean, cv::NORM_INF), 1e-6 * max_mean) << file;
        EXPECT_TRUE(fs::exists(out + "/attention/sum/" + entry.path().stem().string() + ".png")) << file;
        ++pages;
    }
    EXPECT_GE(pages, 2u);  // the map's and the board's
    EXPECT_EQ(test::validate_gltf({out + "/attention/sum/attention.glb", out + "/attention/mean/attention.glb",
                                   out + "/attention/sum/board_attention.glb", out + "/attention/mean/map_attention.glb"}),
              0);

    // The study's report in Chromium: the summary table as the file, each recording linked to
    // its own report.
    std::string browser;
    EXPECT_EQ(test::check_report_in_browser(out, browser), 0) << browser;
    EXPECT_NE(browser.find("each finished recording linked to its report"), std::string::npos) << browser;

    // aggregate alone writes the same again.
    const std::string before = test::read_text_file(out + "/aoi_metrics_summary.csv");
    output.clear();
    ASSERT_EQ(test::run_a4d("study aggregate '" + study_ + "' --out '" + out + "' --quiet", output), 0) << output;
    EXPECT_EQ(test::read_text_file(out + "/aoi_metrics_summary.csv"), before);
}

// Killed outright while the second recording is being tracked: run again, the first is not
// redone, the second resumes from its tracking.csv, the third is processed; a third run redoes
// nothing, and a recording whose input changed is done again alone.
TEST_F(StudyCommand, AKillMidStudyRedoesOnlyTheUnfinished) {
    const std::string out = root_ + "/out";
    const std::string second = recording_out(out, recordings_[1]);
    const int status = test::run_a4d_killed_when("study run '" + study_ + "' --out '" + out + "'", second + "/tracking.csv", 21, out + ".log");
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 128 + SIGKILL) << test::read_text_file(out + ".log");
    EXPECT_TRUE(fs::exists(recording_out(out, recordings_[0]) + "/study_job.json"));
    EXPECT_FALSE(fs::exists(second + "/study_job.json"));
    EXPECT_FALSE(fs::exists(recording_out(out, recordings_[2])));
    const auto first_written = fs::last_write_time(recording_out(out, recordings_[0]) + "/gaze_hits.csv");

    std::string output;
    ASSERT_EQ(test::run_a4d("study run '" + study_ + "' --out '" + out + "'", output), 0) << output;
    EXPECT_NE(output.find("[1/3] P01/s1: finished before with the same inputs and settings: not redone"), std::string::npos) << output;
    EXPECT_NE(output.find("[2/3] P01/s2: processing 3.0 s of video (resuming the run that stopped part-way)"), std::string::npos) << output;
    EXPECT_NE(output.find("[3/3] P02/s1: processing 3.0 s of video;"), std::string::npos) << output;
    EXPECT_NE(output.find("study three: 2 processed, 1 unchanged, 0 failed"), std::string::npos) << output;
    expect_validation_silent(output);
    EXPECT_EQ(fs::last_write_time(recording_out(out, recordings_[0]) + "/gaze_hits.csv"), first_written);
    const nlohmann::json summary = read_json_file(out + "/study_summary.json", "study summary");
    EXPECT_EQ(summary["recordings_aggregated"], 3);
    EXPECT_EQ(read_json_file(second + "/summary.json", "summary")["accounted"], true);

    output.clear();
    ASSERT_EQ(test::run_a4d("study run '" + study_ + "' --out '" + out + "'", output), 0) << output;
    EXPECT_NE(output.find("study three: 0 processed, 3 unchanged, 0 failed"), std::string::npos) << output;

    // A changed input (the third recording's gaze file rewritten) is done again, alone.
    const std::string gaze = recordings_[2].folder + "/gazedata.gz";
    const std::string bytes = test::read_text_file(gaze);
    fs::remove(gaze);
    std::ofstream(gaze, std::ios::binary) << bytes;
    fs::last_write_time(gaze, fs::last_write_time(gaze) + std::chrono::seconds(5));
    output.clear();
    ASSERT_EQ(test::run_a4d("study run '" + study_ + "' --out '" + out + "' --only P02", output), 0) << output;
    EXPECT_NE(output.find("[1/1] P02/s1: processing"), std::string::npos) << output;
    EXPECT_NE(output.find("1 processed, 0 unchanged"), std::string::npos) << output;
}

// A recording whose video is damaged fails; the others are done and aggregated, the exit code and
// study_summary.json say which failed and why.
TEST_F(StudyCommand, AFailingRecordingLeavesTheOthersDone) {
    const std::string video = recordings_[1].folder + "/scenevideo.mp4";
    {
        std::fstream file(video, std::ios::in | std::ios::out | std::ios::binary);
        const std::string garbage(4096, '\x5a');
        file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));  // the MP4's header is gone
    }
    const std::string out = root_ + "/out";
    std::string output;
    EXPECT_EQ(test::run_a4d("study run '" + study_ + "' --out '" + out + "'", output), 4) << output;
    EXPECT_NE(output.find("[2/3] P01/s2: failed"), std::string::npos) << output;
    EXPECT_NE(output.find("[3/3] P02/s1: finished"), std::string::npos) << output;
    const nlohmann::json summary = read_json_file(out + "/study_summary.json", "study summary");
    EXPECT_EQ(summary["recordings_aggregated"], 2);
    EXPECT_EQ(summary["recordings"][1]["state"], "failed");
    EXPECT_NE(summary["recordings"][1]["error"].get<std::string>().find("scenevideo.mp4"), std::string::npos) << summary.dump(2);
    ASSERT_EQ(summary["not_aggregated"].size(), 1u);
    EXPECT_EQ(summary["not_aggregated"][0].get<std::string>().rfind("P01/s2: failed", 0), 0u);
    const Table metrics = read_table(out + "/aoi_metrics.csv");
    for (const auto& row : metrics.rows) EXPECT_NE(row[0] + "/" + row[1], "P01/s2");
    EXPECT_EQ(read_json_file(recording_out(out, recordings_[1]) + "/study_job.json", "job")["state"], "failed");

    // For workflow engines: exit 0, the failure kept in the records.
    output.clear();
    EXPECT_EQ(test::run_a4d("study run '" + study_ + "' --out '" + out + "' --only P01/s2 --allow-failed", output), 0) << output;
    output.clear();
    EXPECT_EQ(test::run_a4d("study aggregate '" + study_ + "' --out '" + out + "'", output), 4) << output;
    EXPECT_NE(output.find("not aggregated: P01/s2: failed"), std::string::npos) << output;
}

// Errors in a study file name the file, the participant and the key, before anything runs. (The
// folders need only be there: each error comes before any recording is read.)
TEST(StudyFile, ErrorsNameTheKeyAndParticipant) {
    const std::string root_ = test::temporary_folder("study_errors");
    for (const char* folder : {"rec1", "rec2", "rec3"}) fs::create_directories(root_ + "/" + folder);
    const nlohmann::json good = {
        {"map", "demo"},
        {"participants",
         {{{"id", "P01"}, {"recordings", {{{"id", "s1"}, {"folder", "rec1"}}, {{"id", "s2"}, {"folder", "rec2"}}}}},
          {{"id", "P02"}, {"recordings", {{{"id", "s1"}, {"folder", "rec3"}}}}}}}};
    const std::string study_ = root_ + "/study.json";
    test::write_text_file(study_, good.dump(2));
    const auto expect_error = [&](const nlohmann::json& study, const std::string& expected) {
        const std::string path = root_ + "/bad.json";
        test::write_text_file(path, study.dump(2));
        std::string output;
        EXPECT_EQ(test::run_a4d("study run '" + path + "' --out '" + root_ + "/bad_out'", output), 1) << output;
        EXPECT_NE(output.find(expected), std::string::npos) << "expected: " << expected << "\ngot: " << output;
        EXPECT_FALSE(fs::exists(root_ + "/bad_out/recordings")) << output;
    };
    nlohmann::json study = good;
    study["participants"][1]["recordings"][0]["folder"] = "rec9";
    expect_error(study, "bad.json: participants[1] (\"P02\"): recordings[0] (\"s1\"): recording folder " + root_ + "/rec9 does not exist");
    study = good;
    study["participants"][0]["recordings"][1]["options"] = {{"tracking-widht", 320}};
    expect_error(study, "participants[0] (\"P01\"): recordings[1] (\"s2\"): options: unknown option \"tracking-widht\"");
    study = good;
    study["participants"][1]["id"] = "P01";
    expect_error(study, "participants[1] (\"P01\"): participant \"P01\" is listed twice");
    study = good;
    study["options"]["map"] = "other.glb";
    expect_error(study, "bad.json: \"options\" cannot set \"map\"");
    study = good;
    study["participant"] = study["participants"];
    expect_error(study, "bad.json: unknown key \"participant\"");
    study = good;
    study["participants"][0]["id"] = "P 01";
    expect_error(study, "\"id\" must be letters, digits");
    study = good;
    study["participants"][0]["recordings"][0]["initial_pose"] = "1 2 3";
    expect_error(study, "participants[0] (\"P01\"): recordings[0] (\"s1\")");
    std::string output;
    EXPECT_EQ(test::run_a4d("study run '" + study_ + "' --out '" + root_ + "/o' --only P03", output), 1) << output;
    EXPECT_NE(output.find("no recording \"P03\""), std::string::npos) << output;
}

}  // namespace
}  // namespace a4d
