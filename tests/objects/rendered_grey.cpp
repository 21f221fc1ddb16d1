#include "rendered_grey.hpp"

namespace a4d::test {

cv::Mat grey_image(const IdPatch& patch) {
    cv::Mat grey(static_cast<int>(patch.rect.height), static_cast<int>(patch.rect.width), CV_8UC1);
    for (std::size_t i = 0; i < patch.colour.size(); ++i) {
        const std::uint32_t rgba = patch.colour[i];
        grey.data[i] = (rgba >> 24) == 0 ? 255 : static_cast<std::uint8_t>(rgba & 0xFF);
    }
    return grey;
}

}  // namespace a4d::test
