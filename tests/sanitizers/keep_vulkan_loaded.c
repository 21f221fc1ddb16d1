/* `scripts/test --sanitize` preloads this shim (built there, without sanitizers). The Vulkan loader
 * unloads the driver and the validation layer when an instance is destroyed, after which
 * LeakSanitizer can name the memory they keep for the process's life only "<unknown module>",
 * which no suppression matches. Opened once more here with RTLD_NODELETE (and RTLD_LOCAL: none of
 * their symbols interposes the loader's), they stay mapped until exit, their allocations keep
 * their library's name (suppressed by lsan.supp), and a leak in our code still names our code. */
#include <dlfcn.h>

__attribute__((constructor)) static void keep_vulkan_libraries_loaded(void) {
    static const char* const libraries[] = {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"};
    for (unsigned i = 0; i < sizeof libraries / sizeof libraries[0]; ++i) dlopen(libraries[i], RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
}
