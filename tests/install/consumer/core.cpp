// The core alone (no Vulkan): a camera model projects a point and a row file holds whole rows.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <attention4d/core/camera.hpp>
#include <attention4d/core/row_file.hpp>

int main() {
    const a4d::PinholeIntrinsics k{100, 100, 49.5, 49.5, 0, 100, 100};
    const Eigen::Vector2d pixel = a4d::project(k, Eigen::Vector3d(0.1, 0, 1));
    const std::string path = (std::filesystem::temp_directory_path() / "a4d_core_consumer.csv").string();
    a4d::RowFile rows(path, "a,b\n");
    rows.append("1,2\n");
    rows.flush();
    std::printf("(0.1, 0, 1) projects to (%.2f, %.2f); %s holds %llu bytes\n", pixel.x(), pixel.y(), path.c_str(),
                static_cast<unsigned long long>(std::filesystem::file_size(path)));
    return std::abs(pixel.x() - 59.5) < 1e-9 && std::filesystem::file_size(path) == 8 ? 0 : 1;
}
