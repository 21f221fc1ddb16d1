#include "test_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <zlib.h>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"

namespace a4d::test {

void ValidatedTest::SetUp() {
    ContextOptions options;
    options.validation = true;
    options.synchronization_validation = true;
    options.validation_log = log_;
    context_ = Context::create(options);
}

void ValidatedTest::TearDown() {
    context_.reset();
    expect_no_validation_errors(*log_);
}

void RenderingTest::SetUp() {
    ValidatedTest::SetUp();
    renderer_ = std::make_unique<OffscreenRenderer>(context());
}

void RenderingTest::TearDown() {
    renderer_.reset();
    ValidatedTest::TearDown();
}

void expect_no_validation_errors(const ValidationLog& log) {
    std::printf("[validation] %u errors, %u warnings\n", log.error_count(), log.warning_count());
    for (const auto& message : log.messages()) std::printf("[validation] %s\n", message.c_str());
    EXPECT_EQ(log.error_count(), 0u) << "the Khronos validation layer reported errors (above)";
    // Warnings too (synchronization hazards and best-practice slips arrive as warnings): the
    // suite runs clean, and any message is a regression to look at.
    EXPECT_EQ(log.warning_count(), 0u) << "the Khronos validation layer reported warnings (above)";
}

std::vector<std::uint32_t> grid_triangles(std::uint32_t side) {
    std::vector<std::uint32_t> indices;
    indices.reserve(std::size_t(side) * side * 6);
    for (std::uint32_t j = 0; j < side; ++j) {
        for (std::uint32_t i = 0; i < side; ++i) {
            const std::uint32_t a = j * (side + 1) + i, c = a + side + 1;
            indices.insert(indices.end(), {a, a + 1, c, a + 1, c + 1, c});
        }
    }
    return indices;
}

std::optional<std::string> data_dir() {
    if (const char* env = std::getenv("A4D_DATA_DIR")) return std::string(env);
    const std::filesystem::path beside = std::filesystem::path(A4D_SOURCE_DIR).parent_path() / "shared" / "data";
    if (std::filesystem::exists(beside)) return beside.string();
    return std::nullopt;
}

bool data_required() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

namespace {

// The test process's temporary folders, removed when it ends with every test passed (a failing
// test's files stay for a look, and the message naming them is in its log). Without this each run
// of the suite left a few GB in /tmp.
class TemporaryFolders {
public:
    ~TemporaryFolders() {
        if (::testing::UnitTest::GetInstance()->Failed() || std::getenv("A4D_KEEP_TEST_FILES")) return;
        for (const std::filesystem::path& folder : folders_) {
            std::error_code ignored;
            std::filesystem::remove_all(folder, ignored);
        }
    }
    void add(const std::filesystem::path& folder) {
        const std::lock_guard lock(mutex_);
        folders_.push_back(folder);
    }

private:
    std::mutex mutex_;
    std::vector<std::filesystem::path> folders_;
};

}  // namespace

std::string temporary_folder(const std::string& name) {
    // gtest's UnitTest exists before this registry, so it outlives it.
    (void)::testing::UnitTest::GetInstance();
    static TemporaryFolders folders;
    const auto path = std::filesystem::temp_directory_path() / ("a4d_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    folders.add(path);
    return path.string();
}

void write_text_file(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error("cannot write the test file " + path);
}

std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void write_gzip_file(const std::string& path, const std::string& text) {
    gzFile file = gzopen(path.c_str(), "wb");
    if (!file) throw std::runtime_error("cannot create the test file " + path);
    const int written = gzwrite(file, text.data(), static_cast<unsigned>(text.size()));
    gzclose(file);
    if (written != static_cast<int>(text.size())) throw std::runtime_error("cannot write the test file " + path);
}

int validate_gltf(const std::vector<std::string>& files) {
    std::string command = "NODE_PATH='" A4D_GLTF_VALIDATOR_MODULES "' '" A4D_NODE "' '" A4D_VALIDATE_GLTF_SCRIPT "'";
    for (const std::string& file : files) command += " '" + file + "'";
    std::fflush(stdout);  // the validator's lines follow the test's own in the log
    return std::system(command.c_str());
}

int check_report_in_browser(const std::string& folder, std::string& output, const std::string& browser) {
    const std::string script = "'" A4D_NODE "' '" A4D_SOURCE_DIR "/tests/tools/report_in_browser.mjs' '" + folder + "' --browser " + browser;
    const std::string command = (browser == "firefox" ? "xvfb-run -a " + script : script) + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw std::runtime_error("cannot start " + command);
    output.clear();
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
    const int status = pclose(pipe);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

void expect_scene_load_error(const std::function<void()>& load, const std::string& path, const std::string& problem) {
    try {
        load();
        ADD_FAILURE() << path << " loaded, but should have been refused";
    } catch (const SceneLoadError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path), std::string::npos) << "the message does not name the file: " << message;
        EXPECT_NE(message.find(problem), std::string::npos) << "expected '" << problem << "' in: " << message;
        EXPECT_EQ(e.path(), path);
    }
}

std::string error_message(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace a4d::test
