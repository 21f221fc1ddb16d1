// The recordings alone (no Vulkan): a Pupil Cloud export written here is opened and its gaze read.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <attention4d/recordings/recording.hpp>

int main() {
    const auto folder = std::filesystem::temp_directory_path() / "a4d_recordings_consumer";
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "info.json") << R"({"start_time": 1000000000, "duration": 2000000000})";
    std::ofstream(folder / "gaze.csv") << "timestamp [ns],gaze x [px],gaze y [px],worn\n1500000000,800.5,600.5,1.0\n";
    const auto recording = a4d::open_recording(folder.string());
    std::uint64_t valid = 0;
    const auto read = recording->read_gaze([&](const a4d::GazeSample& s) { valid += s.valid && std::abs(s.time - 0.5) < 1e-9; });
    std::printf("%s: %llu gaze samples, %llu valid at 0.5 s\n", recording->device().c_str(), static_cast<unsigned long long>(read.samples),
                static_cast<unsigned long long>(valid));
    return read.samples == 1 && valid == 1 ? 0 : 1;
}
