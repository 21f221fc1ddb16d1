#include "attention4d/pipeline/report_libraries.hpp"

#include <string>
#include <vector>

#include "attention4d/core/error.hpp"

// The embedded files (pipeline/CMakeLists.txt names them).
#define A4D_EMBEDDED(symbol) extern "C" const char symbol[], symbol##_end[];
A4D_EMBEDDED(a4d_report_page_html)
A4D_EMBEDDED(a4d_report_js)
A4D_EMBEDDED(a4d_report_css)
A4D_EMBEDDED(a4d_three_core_js)
A4D_EMBEDDED(a4d_three_module_js)
A4D_EMBEDDED(a4d_three_gltf_loader_js)
A4D_EMBEDDED(a4d_three_buffer_geometry_utils_js)
A4D_EMBEDDED(a4d_three_skeleton_utils_js)
A4D_EMBEDDED(a4d_three_orbit_controls_js)
A4D_EMBEDDED(a4d_three_license)
A4D_EMBEDDED(a4d_uplot_js)
A4D_EMBEDDED(a4d_uplot_css)
A4D_EMBEDDED(a4d_uplot_license)
#undef A4D_EMBEDDED

namespace a4d {

namespace {

#define A4D_VIEW(symbol) std::string_view(symbol, std::size_t(symbol##_end - symbol))

struct ModuleFile {
    const char* name;  // its name in the import map
    std::string_view text;
    // Its relative imports and the names they become.
    std::vector<std::pair<std::string, std::string>> imports;
};

std::vector<ModuleFile> three_modules() {
    return {
        {"three/core", A4D_VIEW(a4d_three_core_js), {}},
        {"three", A4D_VIEW(a4d_three_module_js), {{"./three.core.js", "three/core"}}},
        {"three/addons/utils/BufferGeometryUtils.js", A4D_VIEW(a4d_three_buffer_geometry_utils_js), {}},
        {"three/addons/utils/SkeletonUtils.js", A4D_VIEW(a4d_three_skeleton_utils_js), {}},
        {"three/addons/loaders/GLTFLoader.js",
         A4D_VIEW(a4d_three_gltf_loader_js),
         {{"../utils/BufferGeometryUtils.js", "three/addons/utils/BufferGeometryUtils.js"},
          {"../utils/SkeletonUtils.js", "three/addons/utils/SkeletonUtils.js"}}},
        {"three/addons/controls/OrbitControls.js", A4D_VIEW(a4d_three_orbit_controls_js), {}},
    };
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
}

// Text that cannot end the HTML comment it goes in.
std::string comment_text(std::string_view text) {
    std::string out(text);
    replace_all(out, "-->", "- ->");
    return out;
}

}  // namespace

std::string script_text(std::string_view text, const std::string& name) {
    std::string out(text);
    replace_all(out, "</", "<\\/");  // inside JavaScript strings and regular expressions, the same text
    if (out.find("<!--") != std::string::npos) throw Error("report.html: " + name + " holds \"<!--\", which would change how the page's <script> ends");
    return out;
}

std::string_view report_page_template() { return A4D_VIEW(a4d_report_page_html); }
std::string_view report_app_script() { return A4D_VIEW(a4d_report_js); }
std::string_view report_style() { return A4D_VIEW(a4d_report_css); }

std::string base64(std::string_view bytes) {
    static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 3 <= bytes.size(); i += 3) {
        const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 | std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 | std::uint8_t(bytes[i + 2]);
        out += kDigits[v >> 18];
        out += kDigits[(v >> 12) & 63];
        out += kDigits[(v >> 6) & 63];
        out += kDigits[v & 63];
    }
    if (const std::size_t rest = bytes.size() - i; rest > 0) {
        std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
        if (rest == 2) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
        out += kDigits[v >> 18];
        out += kDigits[(v >> 12) & 63];
        out += rest == 2 ? kDigits[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

std::string report_libraries_html() {
    // Each module's text as it is (base64 would add a third for the page to parse), in an inert
    // <script type="text/plain">; a classic script turns them into blob: URLs and declares the
    // import map before any module loads.
    std::string html;
    for (const ModuleFile& module : three_modules()) {
        std::string text(module.text);
        for (const auto& [from, to] : module.imports) {
            for (const char quote : {'\'', '"'}) replace_all(text, std::string("from ") + quote + from + quote, "from '" + to + "'");
        }
        for (const char* relative : {"from './", "from '../", "from \"./", "from \"../"}) {
            if (text.find(relative) != std::string::npos)
                throw Error(std::string("report.html: three.js module ") + module.name + " imports a file the report does not carry (" + relative +
                            "…): pipeline/src/report_libraries.cpp must list it");
        }
        html += "<script type=\"text/plain\" data-module=\"" + std::string(module.name) + "\">" + script_text(text, module.name) + "</script>\n";
    }
    html += R"(<script>{
  const imports = {};
  for (const element of document.querySelectorAll('script[data-module]'))
    imports[element.dataset.module] = URL.createObjectURL(new Blob([element.textContent], { type: 'text/javascript' }));
  const map = document.createElement('script');
  map.type = 'importmap';
  map.textContent = JSON.stringify({ imports });
  document.currentScript.after(map);
}</script>
)";
    html += "<style>" + script_text(A4D_VIEW(a4d_uplot_css), "uPlot.min.css") + "</style>\n";
    html += "<script>" + script_text(A4D_VIEW(a4d_uplot_js), "uPlot.iife.min.js") + "</script>\n";
    html += "<!-- three.js: " + comment_text(A4D_VIEW(a4d_three_license)) + "\n     uPlot: " + comment_text(A4D_VIEW(a4d_uplot_license)) + " -->\n";
    return html;
}

}  // namespace a4d
