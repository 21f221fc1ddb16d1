#include "attention4d/objects/tag_board_model.hpp"

#include "attention4d/core/error.hpp"
#include "attention4d/engine/procedural_scenes.hpp"

namespace a4d {

TagBoardModel make_tag_board_model(const TagFamily& family, double size_m, int first_id) {
    if (!(size_m > 0)) throw Error("tag board: the size must be positive");
    if (first_id < 0 || first_id + 4 > family.code_count())
        throw Error("tag board: ids " + std::to_string(first_id) + "-" + std::to_string(first_id + 3) + " are not all in " + family.name());
    const int cell = 12;  // texture pixels a cell: the print stays sharp at a few pixels a cell in view
    const int cells = family.total_cells();
    TagBoardModel board;
    board.model = std::make_shared<SceneData>(make_textured_quad(size_m / 2, 64));
    board.model->source = "procedural:tag_board";
    TextureImage texture;
    texture.name = "board";
    texture.width = texture.height = static_cast<std::uint32_t>(2 * cells * cell);
    texture.rgba.assign(std::size_t(texture.width) * texture.height * 4, 255);
    const double cell_m = size_m / (2 * cells);
    board.layout.tag_size = family.border_cells() * cell_m;
    for (int k = 0; k < 4; ++k) {
        const int column = k % 2, row = k / 2;
        const TextureImage tag = family.image(first_id + k, cell);
        for (std::uint32_t y = 0; y < tag.height; ++y)
            for (std::uint32_t x = 0; x < tag.width; ++x)
                for (int c = 0; c < 4; ++c)
                    texture.rgba[((std::size_t(row) * tag.height + y) * texture.width + std::size_t(column) * tag.width + x) * 4 + c] =
                        tag.rgba[(std::size_t(y) * tag.width + x) * 4 + c];
        // The quad's x and y follow the texture's columns and rows, z points away from the
        // printed side: the tag frame's axes.
        Pose board_from_tag = Pose::Identity();
        board_from_tag.translation() = Eigen::Vector3d((column - 0.5) * size_m / 2, (row - 0.5) * size_m / 2, 0);
        board.layout.board_from_tag[first_id + k] = board_from_tag;
    }
    board.model->textures[0] = std::move(texture);
    return board;
}

}  // namespace a4d
