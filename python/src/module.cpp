// _attention4d: the C++ library as Python sees it. The package around it (attention4d/) turns
// what these return into pandas DataFrames and documents the public names.
#include <pybind11/pybind11.h>

#include "attention4d/core/error.hpp"
#include "bindings.hpp"

PYBIND11_MODULE(_attention4d, m) {
    m.doc() = "attention4d's C++ library (use the attention4d package, which wraps it)";
    // Every a4d::Error (a bad file, a bad option: the message names it) as attention4d.Error.
    pybind11::register_exception<a4d::Error>(m, "Error", PyExc_RuntimeError);
    a4d::python::bind_recordings(m);
    a4d::python::bind_process(m);
    a4d::python::bind_render(m);
    a4d::python::bind_truth(m);
    a4d::python::bind_study(m);
}
