// Shared by the engine tests: a Vulkan context with the Khronos validation layer (and its
// synchronization validation) on, whose messages fail the test, and the location of the real
// data in ../shared/data.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/validation_log.hpp"

namespace a4d::test {

// A fixture whose context is created with validation on; TearDown destroys the context first
// (the layer reports leaks while the device is destroyed) and then fails on any validation error.
class ValidatedTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;
    Context& context() { return *context_; }
    // Destroys the context now (for tests that check what happens at teardown).
    void destroy_context() { context_.reset(); }

    std::shared_ptr<ValidationLog> log_ = std::make_shared<ValidationLog>();
    std::unique_ptr<Context> context_;
};

// A validated test with an OffscreenRenderer on its context, destroyed before the context.
class RenderingTest : public ValidatedTest {
protected:
    void SetUp() override;
    void TearDown() override;
    std::unique_ptr<OffscreenRenderer> renderer_;
};

// Checks a validation log: prints its counts, fails on any error or warning.
void expect_no_validation_errors(const ValidationLog& log);

// The real data folder (A4D_DATA_DIR, else ../shared/data beside the source tree), or nullopt.
std::optional<std::string> data_dir();

// The triangles of a side × side grid of quads whose (side + 1)² vertices are stored row by row,
// two a quad, counter-clockwise seen from where u × v points (u along a row, v across rows).
std::vector<std::uint32_t> grid_triangles(std::uint32_t side);
// Whether a missing data folder fails the tests that need it instead of skipping them: in CI
// (CI=true), where ../shared/data is always laid beside the checkout.
bool data_required();
// Skips the test with a message naming the missing path when the data is absent (fails it
// when data_required()).
#define A4D_REQUIRE_DATA(relative_path, out_path)                                                           \
    auto out_path##_dir = ::a4d::test::data_dir();                                                          \
    if (!out_path##_dir || !std::filesystem::exists(*out_path##_dir + "/" + (relative_path))) {             \
        if (::a4d::test::data_required()) {                                                                 \
            FAIL() << "real data not found: ../shared/data/" << (relative_path)                             \
                   << " (CI=true: the data must be there; set A4D_DATA_DIR to the data folder)";            \
        }                                                                                                   \
        GTEST_SKIP() << "real data not found: ../shared/data/" << (relative_path)                          \
                     << " (set A4D_DATA_DIR to the data folder to run this test)";                         \
    }                                                                                                       \
    const std::string out_path = *out_path##_dir + "/" + (relative_path)

// A fresh, empty temporary folder for one test, removed when the test process ends with every
// test passed (A4D_KEEP_TEST_FILES=1 keeps it either way).
std::string temporary_folder(const std::string& name);

// Writes `text` to a file (test inputs: JSON, JSON lines).
void write_text_file(const std::string& path, const std::string& text);
// A file's bytes, whole ("" when it cannot be read).
std::string read_text_file(const std::string& path);

// Writes `text` gzip-compressed (test inputs in the Tobii formats).
void write_gzip_file(const std::string& path, const std::string& text);

// Runs the Khronos glTF-Validator on the files (its report goes to the test log); 0 when none
// has errors.
int validate_gltf(const std::vector<std::string>& files);

// Runs tests/tools/report_in_browser.mjs on the report.html in `folder` through puppeteer-core:
// in Debian's Chromium, headless, or ("firefox") in Firefox ESR under xvfb-run. Its lines go to
// `output`. 0 when every check passed.
int check_report_in_browser(const std::string& folder, std::string& output, const std::string& browser = "chromium");

// Expects `load` to throw a SceneLoadError for `path` whose message names the file and contains
// `problem` (a map or model refused for what is wrong with it).
void expect_scene_load_error(const std::function<void()>& load, const std::string& path, const std::string& problem);

// The message of the a4d::Error that `f` throws; "" when it throws none.
std::string error_message(const std::function<void()>& f);

}  // namespace a4d::test
