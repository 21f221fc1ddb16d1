// Shared by the libFuzzer harnesses: our readers take paths (as users give them), so each input
// is written to a file of this process's own, then read back through the real entry point. A
// reader may refuse the input with a4d::Error (bad input, named); anything else that escapes —
// another exception, a crash, a sanitizer report — is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace a4d::fuzz {

// A folder of this process's own under the system's temporary folder (libFuzzer's -jobs run
// several processes side by side).
inline const std::filesystem::path& scratch_folder() {
    static const std::filesystem::path folder = [] {
        const std::filesystem::path p = std::filesystem::temp_directory_path() / ("a4d_fuzz_" + std::to_string(::getpid()));
        std::filesystem::create_directories(p);
        return p;
    }();
    return folder;
}

// Writes the input as `name` in the scratch folder; returns its path.
inline std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path path = scratch_folder() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path.string();
}

}  // namespace a4d::fuzz
