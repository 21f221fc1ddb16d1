#include "json_conversion.hpp"

namespace a4d::python {

pybind11::object to_python(const nlohmann::json& value) {
    // Through the text: Python's json module maps it exactly as the files read (ints stay ints).
    return pybind11::module_::import("json").attr("loads")(value.dump());
}

}  // namespace a4d::python
