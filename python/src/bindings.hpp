// The parts of the _attention4d extension, each registered on the module by its own file.
#pragma once

#include <pybind11/pybind11.h>

namespace a4d::python {

void bind_recordings(pybind11::module_& m);  // inspect, trajectories, the status names
void bind_process(pybind11::module_& m);     // process
void bind_render(pybind11::module_& m);      // Renderer, gaze hits, id colours
void bind_truth(pybind11::module_& m);       // synth, evaluate
void bind_study(pybind11::module_& m);       // study_run, study_aggregate

}  // namespace a4d::python
