// report.html end to end: a4d process writes it for a recording with a carried tag board and a
// walking person, Debian's Chromium and Firefox open it (tests/tools/report_in_browser.mjs: no console error,
// no request outside the folder, a drawn 3D view, the AOI table as the file, the timeline
// seeking the video and the frustum, clicks naming gaze hits' objects); the page's data against
// the files it came from; `a4d report` writing the same page again; --no-report; errors.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "attention4d/core/json_file.hpp"
#include "attention4d/core/table_text.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace a4d {
namespace {

std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The JSON the page was given (its a4d-data script, "<\/" as written).
nlohmann::json page_data(const std::string& html) {
    const std::string open = "<script type=\"application/json\" id=\"a4d-data\">";
    const std::size_t from = html.find(open);
    EXPECT_NE(from, std::string::npos);
    const std::size_t to = html.find("</script>", from);
    return nlohmann::json::parse(html.substr(from + open.size(), to - from - open.size()));
}

std::vector<std::vector<std::string>> rows_of(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    for (std::vector<std::string> row; read_csv_record(in, row);) rows.push_back(row);
    return rows;
}

class ReportCommand : public ::testing::Test {
protected:
    // One recording for every test: 4 s of the field scenario (a tag board carried about) with
    // the project's figure walking, and sync-port events, processed once.
    static void SetUpTestSuite() {
        root_ = new std::string(test::temporary_folder("report"));
        out_ = new std::string(*root_ + "/out");
        std::string output;
        ASSERT_EQ(test::run_a4d("synth --scenario field --duration 4 --size 640x360 --person figure --quiet --out '" + *root_ + "/rec'", output), 0)
            << output;
        test::write_gzip_file(*root_ + "/rec/eventdata.gz", R"({"type":"syncport","timestamp":0.5,"data":{"direction":"in","value":1}}
{"type":"syncport","timestamp":1.5,"data":{"direction":"in","value":0}}
{"type":"event","timestamp":2.25,"data":{"tag":"stimulus","object":{"id":3}}}
)");
        ASSERT_EQ(test::run_a4d("process --recording '" + *root_ + "/rec' --map '" + *root_ + "/rec/map.glb' --objects '" + *root_ +
                                    "/rec/objects.json' --initial-pose \"$(cat '" + *root_ + "/rec/truth/initial_pose.txt')\" --quiet --out '" +
                                    *out_ + "'",
                                output),
                  0)
            << output;
    }
    static void TearDownTestSuite() {
        fs::remove_all(*root_);
        delete root_;
        delete out_;
    }
    static std::string* root_;
    static std::string* out_;
};
std::string* ReportCommand::root_ = nullptr;
std::string* ReportCommand::out_ = nullptr;

TEST_F(ReportCommand, ChromiumShowsTheRun) {
    ASSERT_TRUE(fs::exists(*out_ + "/report.html"));
    std::string output;
    EXPECT_EQ(test::check_report_in_browser(*out_, output), 0) << output;
    std::printf("%s", output.c_str());
    // Every check ran (the script stops at the first failure).
    for (const char* check : {"no console error", "3D canvas drawn", "AOI table equals the file", "timeline click", "named their objects"})
        EXPECT_NE(output.find(check), std::string::npos) << check << " is missing from:\n" << output;
    // The carried board was clicked on where the gaze hit it (not the map alone).
    EXPECT_NE(output.find("(board"), std::string::npos) << output;
}

TEST_F(ReportCommand, FirefoxShowsTheRun) {
    std::string output;
    EXPECT_EQ(test::check_report_in_browser(*out_, output, "firefox"), 0) << output;
    std::printf("%s", output.c_str());
    for (const char* check : {"no console error", "3D canvas drawn", "AOI table equals the file", "timeline click", "named their objects"})
        EXPECT_NE(output.find(check), std::string::npos) << check << " is missing from:\n" << output;
}

TEST_F(ReportCommand, ThePageHoldsTheFilesItCameFrom) {
    const std::string html = file_text(*out_ + "/report.html");
    // Nothing from the network: no element loads a URL with a scheme of its own.
    EXPECT_FALSE(std::regex_search(html, std::regex(R"((src|href)\s*=\s*["']?(https?:|//))", std::regex::icase)));
    const nlohmann::json data = page_data(html);
    EXPECT_EQ(data["kind"], "run");
    EXPECT_EQ(data["summary"], read_json_file(*out_ + "/summary.json", "summary"));
    EXPECT_EQ(data["aoi_metrics_csv"].get<std::string>(), file_text(*out_ + "/aoi_metrics.csv"));
    // One sample per gaze row, with its status and time; hit points for the hits.
    const auto hits = rows_of(*out_ + "/gaze_hits.csv");
    const nlohmann::json& samples = data["samples"];
    ASSERT_EQ(samples["t"].size(), hits.size() - 1);
    std::size_t hit_rows = 0;
    for (std::size_t r = 1; r < hits.size(); ++r) {
        EXPECT_DOUBLE_EQ(samples["t"][r - 1].get<double>(), std::stod(hits[r][0]));
        EXPECT_EQ(samples["status_names"][samples["status"][r - 1].get<std::size_t>()], hits[r][3]);
        if (hits[r][3] == "hit") {
            const nlohmann::json& label = data["labels"][samples["label"][r - 1].get<std::size_t>()];
            EXPECT_EQ(label["object"], hits[r][6]);
            EXPECT_EQ(label["aoi"], hits[r][8]);
            EXPECT_NEAR(samples["hit_point"][3 * hit_rows].get<double>(), std::stod(hits[r][13]), 0.6e-4);
            ++hit_rows;
        }
    }
    EXPECT_EQ(samples["hit_point"].size(), 3 * hit_rows);
    // The map, the board and the person; the board and person along their trajectories, the
    // person with its joints.
    std::set<std::string> names;
    for (const nlohmann::json& model : data["models"]) names.insert(model["name"].get<std::string>());
    EXPECT_EQ(names, (std::set<std::string>{"map", "board", "person"}));
    for (const nlohmann::json& model : data["models"]) {
        if (model["name"] == "map") continue;
        EXPECT_EQ(model["trajectory"]["t"].size(), rows_of(*out_ + "/objects/" + model["name"].get<std::string>() + "_sources.csv").size() - 1);
        EXPECT_EQ(model["shown_triangles"], model["triangles"]) << "small models are shown whole";
    }
    const auto person = std::find_if(data["models"].begin(), data["models"].end(), [](const nlohmann::json& m) { return m["name"] == "person"; });
    ASSERT_TRUE(person->contains("joints"));
    EXPECT_GE((*person)["joints"]["names"].size(), 10u);
    EXPECT_EQ(data["video"]["plays_in_browsers"], true) << "overlay.mp4 is H.264";
    // The events on the timeline, as events.csv has them.
    const auto events = rows_of(*out_ + "/events.csv");
    ASSERT_EQ(events.size(), 4u);
    ASSERT_EQ(data["events"]["t"].size(), 3u);
    for (std::size_t r = 1; r < events.size(); ++r) EXPECT_DOUBLE_EQ(data["events"]["t"][r - 1].get<double>(), std::stod(events[r][0]));
    EXPECT_EQ(data["events"]["name"][0], "syncport in 1");
}

TEST_F(ReportCommand, AgainFromTheFolderIsTheSamePage) {
    const std::string before = file_text(*out_ + "/report.html");
    std::string output;
    ASSERT_EQ(test::run_a4d("report '" + *out_ + "'", output), 0) << output;
    EXPECT_TRUE(file_text(*out_ + "/report.html") == before) << "a4d report wrote another page than a4d process did";
}

TEST_F(ReportCommand, ErrorsNameTheFolderAndFile) {
    std::string output;
    const std::string empty = *root_ + "/empty";
    fs::create_directories(empty);
    EXPECT_EQ(test::run_a4d("report '" + empty + "'", output), 1);
    EXPECT_NE(output.find(empty + ": neither summary.json"), std::string::npos) << output;
    // A folder whose gaze table is gone: the message names it, and no page is left behind.
    const std::string broken = *root_ + "/broken";
    fs::copy(*out_, broken, fs::copy_options::recursive);
    fs::remove(broken + "/gaze_hits.csv");
    fs::remove(broken + "/report.html");
    EXPECT_EQ(test::run_a4d("report '" + broken + "'", output), 1);
    EXPECT_NE(output.find(broken + "/gaze_hits.csv: cannot open the gaze table"), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(broken + "/report.html"));
    EXPECT_FALSE(fs::exists(broken + "/report.html.partial"));
}

TEST(ReportOption, NoReportWritesNone) {
    const std::string root = test::temporary_folder("no_report");
    std::string output;
    ASSERT_EQ(test::run_a4d("synth --scenario demo --duration 1 --size 320x180 --quiet --out '" + root + "/rec'", output), 0) << output;
    ASSERT_EQ(test::run_a4d("process --recording '" + root + "/rec' --map '" + root + "/rec/map.glb' --initial-pose \"$(cat '" + root +
                                "/rec/truth/initial_pose.txt')\" --no-report --no-overlay --quiet --out '" + root + "/out'",
                            output),
              0)
        << output;
    EXPECT_TRUE(fs::exists(root + "/out/summary.json"));
    EXPECT_FALSE(fs::exists(root + "/out/report.html"));
    fs::remove_all(root);
}

}  // namespace
}  // namespace a4d
