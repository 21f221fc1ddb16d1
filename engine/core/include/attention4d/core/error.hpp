// The errors of attention4d. Everything that can fail because of the outside world (a file, a
// driver, a missing feature) throws one of these with a message a user can act on: it names the
// file (and line) or the option, and what is wrong with it.
#pragma once

#include <stdexcept>
#include <string>

namespace a4d {

// Base of every attention4d error.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A scene file could not be read; the message names the file and what is wrong with it.
class SceneLoadError : public Error {
public:
    SceneLoadError(const std::string& path, const std::string& problem);
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

}  // namespace a4d
