#include "tag_board.hpp"

#include "attention4d/engine/procedural_scenes.hpp"

namespace a4d::test {

Board make_board(const TagFamily& family) {
    const int cell = 12;  // texture pixels a cell
    const int cells = family.total_cells();
    Board board;
    board.model = std::make_shared<SceneData>(make_textured_quad(0.12, 64));
    TextureImage texture;
    texture.name = "board";
    texture.width = texture.height = static_cast<std::uint32_t>(2 * cells * cell);
    texture.rgba.assign(std::size_t(texture.width) * texture.height * 4, 255);
    const double cell_m = 0.24 / (2 * cells);
    board.layout.tag_size = family.border_cells() * cell_m;
    for (int id = 0; id < 4; ++id) {
        const int column = id % 2, row = id / 2;
        const TextureImage tag = family.image(id, cell);
        for (std::uint32_t y = 0; y < tag.height; ++y)
            for (std::uint32_t x = 0; x < tag.width; ++x)
                for (int c = 0; c < 4; ++c)
                    texture.rgba[((std::size_t(row) * tag.height + y) * texture.width + std::size_t(column) * tag.width + x) * 4 + c] =
                        tag.rgba[(std::size_t(y) * tag.width + x) * 4 + c];
        // The quad's x and y follow the texture's columns and rows, z points away from the
        // printed side: the tag frame's axes.
        Pose board_from_tag = Pose::Identity();
        board_from_tag.translation() = Eigen::Vector3d((column - 0.5) * 0.12, (row - 0.5) * 0.12, 0);
        board.layout.board_from_tag[id] = board_from_tag;
    }
    board.model->textures[0] = std::move(texture);
    return board;
}

cv::Mat grey_image(const IdPatch& patch) {
    cv::Mat grey(static_cast<int>(patch.rect.height), static_cast<int>(patch.rect.width), CV_8UC1);
    for (std::size_t i = 0; i < patch.colour.size(); ++i) {
        const std::uint32_t rgba = patch.colour[i];
        grey.data[i] = (rgba >> 24) == 0 ? 255 : static_cast<std::uint8_t>(rgba & 0xFF);
    }
    return grey;
}

}  // namespace a4d::test
