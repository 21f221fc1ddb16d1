// What every report.html carries inside it: the page's own code (pipeline/report/) and the npm
// libraries it runs on (three.js with its GLTFLoader and OrbitControls, uPlot), all linked into
// a4d at build time (cmake/EmbedFiles.cmake) from the versions scripts/setup pins.
//
// A page opened from disk (file://) may not load ES modules from files beside it, nor fetch()
// them: three.js's modules go in as text, become blob: URLs under an import map the page declares
// before any module loads, each one's relative imports rewritten to the names the map gives the others.
#pragma once

#include <string>
#include <string_view>

namespace a4d {

std::string_view report_page_template();  // report.html with <!--a4d:…--> markers
std::string_view report_app_script();      // the page's code (an ES module importing 'three', …)
std::string_view report_style();

// three.js's modules and the script that maps 'three' and its addons to them, uPlot as a classic script with its
// stylesheet, and the libraries' licence texts (MIT: their notices travel with them). Throws
// a4d::Error when a module imports a file the map does not hold (a library upgraded without
// updating the map here).
std::string report_libraries_html();

// `text` as it may stand inside <script> or <style>: "</" written "<\/" (the same text inside a
// JavaScript string, regular expression or JSON). Throws a4d::Error naming `name` when the text
// holds "<!--", which changes where a script element ends.
std::string script_text(std::string_view text, const std::string& name);

// RFC 4648 base64 (with padding), for data: URLs and the models inlined in the page.
std::string base64(std::string_view bytes);

}  // namespace a4d
