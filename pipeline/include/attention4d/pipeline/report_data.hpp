// What report.html shows, read from the files a run or a study left in its output folder (so
// `a4d report OUT` writes the same page as the run did): one JSON object for the page's code and
// the models it draws. Every key: docs/report.md#what-the-page-is-given.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace a4d {

struct ReportModel {
    std::string name;  // "map", an object's name, or the group's attention
    std::string glb;   // the file inlined for it
};

struct ReportData {
    nlohmann::json page;               // becomes the page's `a4d-data` script
    std::vector<ReportModel> models;   // in page["models"]'s order
};

// The models a run's report draws: attention/map_attention.glb, then (by name) every object's
// NAME_attention.glb that has a trajectory in objects/; the others' names into `not_shown`.
std::vector<ReportModel> run_report_models(const std::string& out, std::vector<std::string>* not_shown = nullptr);

// An a4d process output folder; `summary`: its summary.json's object. Throws a4d::Error naming
// a file that is missing (gaze_hits.csv, tracking.csv, aoi_metrics.csv, fixations.csv,
// attention/map_attention.glb) or cannot be read.
ReportData run_report_data(const std::string& out, const nlohmann::json& summary);

// An a4d study output folder; `study_summary`: its study_summary.json's object.
ReportData study_report_data(const std::string& out, const nlohmann::json& study_summary);

// A joint recording's folder (a4d study's OUT/joint/ID); `joint_summary`: its joint_summary.json.
ReportData joint_report_data(const std::string& folder, const nlohmann::json& joint_summary);

}  // namespace a4d
