// The library's JSON objects (summary.json, inspect, evaluation) as Python dicts and lists.
#pragma once

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace a4d::python {

pybind11::object to_python(const nlohmann::json& value);

}  // namespace a4d::python
