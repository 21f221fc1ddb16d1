// report.html: a run's results (or a study's) as one page a browser opens from disk, with no
// server and no network — the attention-baked world in 3D with the head's path, the camera's
// frustum, the gaze hits and the objects where they were; the overlay video scrubbed together
// with a timeline of what was looked at and how the camera was tracked; the AOI figures as
// sortable tables and charts. Everything but the video is inside the file (docs/report.md).
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "attention4d/pipeline/report_models.hpp"

namespace a4d {

// The browser copies of the models a run's report draws (report_models.hpp), by file: a4d
// process makes them while its overlay video is still being written, so that the report costs
// little once the video is done.
using DisplayModels = std::map<std::string, DisplayModel>;
DisplayModels run_display_models(const std::string& out);

// A run's report into `out`, beside the outputs; `summary`: the run's summary.json object;
// `ready`: copies made before (a model missing from them is made now). Throws a4d::Error naming
// a file it needs and cannot read, or report.html when it cannot write it.
void write_run_report(const std::string& out, const nlohmann::json& summary, const DisplayModels* ready = nullptr);

// A study's report into its output folder; `study_summary`: its study_summary.json object.
void write_study_report(const std::string& out, const nlohmann::json& study_summary);

// A joint recording's report into its folder (OUT/joint/ID); `joint_summary`: its joint_summary.json.
void write_joint_report(const std::string& folder, const nlohmann::json& joint_summary);

// `a4d report OUT`: the report of whatever `out` holds (study_summary.json: a study's;
// joint_summary.json: a joint recording's; else summary.json: a run's). Returns the report's path.
std::string write_report(const std::string& out);

}  // namespace a4d
