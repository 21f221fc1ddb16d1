#include "attention4d/pipeline/report.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/pipeline/report_data.hpp"
#include "attention4d/pipeline/report_libraries.hpp"
#include "attention4d/pipeline/report_models.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

void fill(std::string& page, const std::string& marker, const std::string& text) {
    const std::string tag = "<!--a4d:" + marker + "-->";
    const std::size_t at = page.find(tag);
    if (at == std::string::npos) throw Error("report.html: the page template has no " + tag);
    page.replace(at, tag.size(), text);
}

std::string html_text(const std::string& text) {
    std::string out;
    for (const char c : text) {
        if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '&') out += "&amp;";
        else out += c;
    }
    return out;
}

// The page from its template, then written whole or not at all (a temporary file renamed).
void write_page(const std::string& out, ReportData data, const std::string& title, const DisplayModels* ready = nullptr) {
    // The models as a browser gets them (report_models.hpp), and what the copies left out.
    std::string models;
    for (std::size_t i = 0; i < data.models.size(); ++i) {
        const std::string& file = data.models[i].glb;
        const auto made = ready ? ready->find(file) : DisplayModels::const_iterator();
        DisplayModel made_now;  // the copies made before are used where they are, not copied
        if (!ready || made == ready->end()) made_now = display_model(file);
        const DisplayModel& shown = ready && made != ready->end() ? made->second : made_now;
        nlohmann::json& entry = data.page["models"][i];
        entry["triangles"] = shown.triangles;
        entry["shown_triangles"] = shown.shown_triangles;
        entry["textures_resized"] = shown.textures_resized;
        models += "<script type=\"application/octet-stream\" id=\"a4d-model-" + std::to_string(i) + "\">" + base64(shown.glb) + "</script>\n";
    }
    std::string page(report_page_template());
    fill(page, "title", html_text(title));
    fill(page, "style", "<style>" + script_text(report_style(), "report.css") + "</style>");
    fill(page, "libraries", report_libraries_html());
    fill(page, "data", "<script type=\"application/json\" id=\"a4d-data\">" + script_text(data.page.dump(), "the report's data") + "</script>");
    fill(page, "models", models);
    fill(page, "app", "<script type=\"module\">" + script_text(report_app_script(), "report.js") + "</script>");
    const std::string path = out + "/report.html", temporary = path + ".partial";
    {
        std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
        if (!file || !file.write(page.data(), std::streamsize(page.size())) || !file.flush()) {
            fs::remove(temporary);
            throw Error(path + ": could not write (disk full?)");
        }
    }
    std::error_code error;
    fs::rename(temporary, path, error);
    if (error) throw Error(path + ": could not write (" + error.message() + ")");
}

}  // namespace

DisplayModels run_display_models(const std::string& out) {
    DisplayModels models;
    for (const ReportModel& model : run_report_models(out)) models.emplace(model.glb, display_model(model.glb));
    return models;
}

void write_run_report(const std::string& out, const nlohmann::json& summary, const DisplayModels* ready) {
    const std::string recording = summary.value("recording", std::string());
    write_page(out, run_report_data(out, summary), "attention4d: " + (recording.empty() ? out : fs::path(recording).filename().string()), ready);
}

void write_study_report(const std::string& out, const nlohmann::json& study_summary) {
    write_page(out, study_report_data(out, study_summary), "attention4d study: " + study_summary.value("study", std::string("study")));
}

void write_joint_report(const std::string& folder, const nlohmann::json& joint_summary) {
    write_page(folder, joint_report_data(folder, joint_summary),
               "attention4d joint recording: " + joint_summary.value("joint_recording", nlohmann::json::object()).value("id", std::string("joint")));
}

std::string write_report(const std::string& out) {
    if (fs::exists(out + "/study_summary.json")) {
        write_study_report(out, read_json_file(out + "/study_summary.json", "study summary"));
    } else if (fs::exists(out + "/joint_summary.json")) {
        const nlohmann::json summary = read_json_file(out + "/joint_summary.json", "joint recording summary");
        if (summary.value("state", "") != "finished") throw Error(out + "/joint_summary.json: the joint recording there is " + summary.value("state", "") + ": a report needs a finished one");
        write_joint_report(out, summary);
    } else if (fs::exists(out + "/summary.json")) {
        const nlohmann::json summary = read_json_file(out + "/summary.json", "run summary");
        if (summary.value("state", "") == "running" || summary.value("state", "") == "failed")
            throw Error(out + "/summary.json: the run there is " + summary.value("state", "") + ": a report needs a finished or interrupted run");
        write_run_report(out, summary);
    } else {
        throw Error(out + ": neither summary.json (a4d process), study_summary.json (a4d study) nor joint_summary.json (a joint recording) is there");
    }
    return out + "/report.html";
}

}  // namespace a4d
