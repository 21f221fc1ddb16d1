// process(): the pipeline run in-process in the background (background_run.hpp), its progress
// handed to the callback on the calling thread.
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "attention4d/core/json_file.hpp"
#include "attention4d/pipeline/process_arguments.hpp"
#include "background_run.hpp"
#include "bindings.hpp"
#include "json_conversion.hpp"

namespace py = pybind11;

namespace a4d::python {

namespace {

py::object process(const std::vector<std::string>& arguments, const py::object& progress) {
    ProcessOptions options = parse_process_arguments(arguments);
    run_in_background(
        [&](const std::atomic<bool>& stop, const ProgressReport& report) {
            options.stop = &stop;
            options.on_progress = report;
            run_process(options);
        },
        progress);
    return to_python(read_json_file(options.out + "/summary.json", "run summary"));
}

}  // namespace

void bind_process(py::module_& m) {
    m.def("process", &process, py::arg("arguments"), py::arg("progress"),
          "Runs a4d process with these command-line arguments; returns summary.json's object.");
}

}  // namespace a4d::python
