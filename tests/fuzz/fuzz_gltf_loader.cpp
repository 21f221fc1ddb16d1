// The glTF loader on arbitrary bytes: binary glTF when the input starts with the GLB magic,
// JSON glTF otherwise (external buffers and images resolve inside the scratch folder).
#include <cstring>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path = a4d::fuzz::write_input(binary ? "input.glb" : "input.gltf", data, size);
    try {
        const a4d::SceneData scene = a4d::load_gltf(path);
        (void)scene.bounds();
    } catch (const a4d::Error&) {
    }
    return 0;
}
