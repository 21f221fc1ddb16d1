#include "attention4d/core/error.hpp"

namespace a4d {

SceneLoadError::SceneLoadError(const std::string& path, const std::string& problem) : Error(path + ": " + problem), path_(path) {}

}  // namespace a4d
