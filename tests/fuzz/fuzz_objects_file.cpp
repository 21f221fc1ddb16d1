// objects.json: models, categories, visibility, AOI files and every pose source's keys.
#include "attention4d/core/error.hpp"
#include "attention4d/objects/object_config.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = a4d::fuzz::write_input("objects.json", data, size);
    try {
        const std::vector<a4d::ObjectSpec> objects = a4d::read_objects_file(path);
        (void)objects;
    } catch (const a4d::Error&) {
    }
    return 0;
}
