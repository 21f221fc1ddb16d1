// study_run() and study_aggregate(): a study in-process (a4d study run / aggregate), in the
// background so that Ctrl-C stops it as on the command line; write_report(): a4d report.
#include <string>

#include "attention4d/pipeline/report.hpp"
#include "attention4d/pipeline/study_aggregate.hpp"
#include "attention4d/pipeline/study_run.hpp"
#include "background_run.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace a4d::python {

namespace {

py::dict study_run(const std::string& study_file, const std::string& out, const std::string& only, bool force, bool aggregate, bool quiet) {
    const Study study = read_study_file(study_file, true, only);
    StudyRunResult result;
    run_in_background(
        [&](const std::atomic<bool>& stop, const ProgressReport&) {
            StudyRunOptions options;
            options.out = out;
            options.only = only;
            options.force = force;
            options.aggregate = aggregate;
            options.quiet = quiet;
            options.stop = &stop;
            result = run_study(study, options);
        },
        py::none());
    py::list jobs;
    for (const StudyJobResult& job : result.jobs) {
        py::dict entry;
        entry["participant"] = job.recording->participant;
        entry["recording"] = job.recording->name;
        entry["state"] = job.state;
        entry["error"] = job.error;
        entry["resumed"] = job.resumed;
        jobs.append(entry);
    }
    py::list joint;
    for (const JointRunResult& run : result.joint) {
        py::dict entry;
        entry["id"] = run.id;
        entry["state"] = run.state;
        entry["error"] = run.error;
        joint.append(entry);
    }
    py::dict out_dict;
    out_dict["jobs"] = jobs;
    out_dict["joint_recordings"] = joint;
    out_dict["failed"] = result.failed;
    out_dict["interrupted"] = result.interrupted;
    out_dict["aggregated"] = result.aggregated;
    return out_dict;
}

py::dict study_aggregate(const std::string& study_file, const std::string& out, bool quiet) {
    const StudyAggregate result = aggregate_study(read_study_file(study_file, false), out, quiet);
    py::dict out_dict;
    out_dict["recordings"] = result.recordings;
    out_dict["aggregated"] = result.aggregated;
    out_dict["participants"] = result.participants;
    out_dict["not_aggregated"] = result.not_aggregated;
    return out_dict;
}

}  // namespace

void bind_study(py::module_& m) {
    m.def("study_run", &study_run, py::arg("study"), py::arg("out"), py::arg("only"), py::arg("force"), py::arg("aggregate"), py::arg("quiet"),
          "Runs a4d study run; returns each recording's state.");
    m.def("study_aggregate", &study_aggregate, py::arg("study"), py::arg("out"), py::arg("quiet"),
          "Runs a4d study aggregate; returns what was aggregated.");
    m.def("write_report", [](const std::string& out) { return write_report(out); }, py::arg("out"),
          "Writes report.html from an output folder of a4d process or a4d study (a4d report); returns its path.");
}

}  // namespace a4d::python
