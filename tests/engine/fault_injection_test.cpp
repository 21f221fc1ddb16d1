// The failure hooks fail where and when they are told to, the engine reports each with the
// Vulkan result a driver would give, and a context that saw one still tears down cleanly (no
// hang on a fence that was never submitted, no validation message). RowFile keeps only whole
// rows whatever the disk does.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/command_runner.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/core/fault_injection.hpp"
#include "attention4d/core/row_file.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

std::string numbered_row(int i) { return std::to_string(i) + ",row number " + std::to_string(i) + "\n"; }

class FaultInjection : public test::ValidatedTest {
protected:
    void TearDown() override {
        fault_injection::arm("");
        ValidatedTest::TearDown();
    }
};

TEST_F(FaultInjection, TheNthAllocationFailsAsOutOfDeviceMemory) {
    // 16 MiB each: more than a quarter of the allocator's 32 MiB blocks, so each is a device
    // allocation of its own (smaller buffers share one).
    constexpr VkDeviceSize kSize = 16ull << 20;
    fault_injection::arm("allocation=3");
    Buffer first(context(), kSize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::device_local);
    Buffer second(context(), kSize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::device_local);
    try {
        Buffer third(context(), kSize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::device_local);
        FAIL() << "the third allocation was to fail";
    } catch (const VulkanError& e) {
        EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
        EXPECT_NE(std::string(e.what()).find("injected by A4D_FAULT_INJECTION"), std::string::npos) << e.what();
    }
    // Only the third: the fourth is served again.
    Buffer fourth(context(), kSize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::device_local);
}

TEST_F(FaultInjection, ASubmissionReportsDeviceLostAndTheContextStillTearsDown) {
    CommandRunner runner(context());
    Buffer buffer(context(), 4096, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::readback);
    const auto fill = [&](VkCommandBuffer cmd) { context().vk().vkCmdFillBuffer(cmd, buffer.handle(), 0, VK_WHOLE_SIZE, 7u); };
    fault_injection::arm("submit=2");
    runner.run(fill);
    try {
        runner.run(fill);
        FAIL() << "the second submission was to fail";
    } catch (const VulkanError& e) {
        EXPECT_EQ(e.result(), VK_ERROR_DEVICE_LOST);
    }
    // The runner is usable again (its fence was never waited on unsignalled).
    runner.run(fill);
}

TEST_F(FaultInjection, AMalformedPlanIsNamed) {
    for (const char* plan : {"allocation", "allocation=x", "allocation=0", "disk_full=5", "teleport=3"}) {
        const std::string message = test::error_message([&] { fault_injection::arm(plan); });
        EXPECT_NE(message.find("A4D_FAULT_INJECTION"), std::string::npos) << plan << ": " << message;
    }
    // …and every later use says so too, rather than running without the fault.
    EXPECT_NE(test::error_message([] { fault_injection::fail_now(fault_injection::Site::video_frame); }).find("A4D_FAULT_INJECTION"),
              std::string::npos);
}

TEST(RowFile, AFullDiskLeavesOnlyWholeRows) {
    const std::string folder = test::temporary_folder("row_file_full");
    const std::string path = folder + "/table.csv";
    fault_injection::arm("disk_full=table.csv:100000");
    std::string message;
    int appended = 0;
    {
        RowFile table(path, "index,text\n");
        message = test::error_message([&] {
            for (;; ++appended) table.append(numbered_row(appended));
        });
    }
    fault_injection::arm("");
    EXPECT_NE(message.find(path + ": the disk refused a write (No space left on device)"), std::string::npos) << message;
    EXPECT_NE(message.find("ends at its last whole row"), std::string::npos) << message;
    const std::string text = test::read_text_file(path);
    ASSERT_LE(text.size(), 100000u);
    EXPECT_GT(text.size(), 100000u - 64u) << "as many whole rows as fit";
    ASSERT_EQ(text.back(), '\n');
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "index,text");
    int row = 0;
    while (std::getline(lines, line)) EXPECT_EQ(line + "\n", numbered_row(row++));
    EXPECT_LT(row, appended + 1);
    EXPECT_GT(row, 0);
}

TEST(RowFile, ResumingCutsAPartRowAndAppends) {
    const std::string path = test::temporary_folder("row_file_resume") + "/table.csv";
    {
        RowFile table(path, "index,text\n");
        for (int i = 0; i < 3; ++i) table.append(numbered_row(i));
    }
    {
        std::ofstream killed(path, std::ios::app);  // what a kill in mid-write leaves
        killed << "3,row num";
    }
    {
        RowFile table = RowFile::resume(path, "index,text\n");
        for (int i = 3; i < 5; ++i) table.append(numbered_row(i));
    }
    std::string expected = "index,text\n";
    for (int i = 0; i < 5; ++i) expected += numbered_row(i);
    EXPECT_EQ(test::read_text_file(path), expected);
    EXPECT_NE(test::error_message([&] { RowFile::resume(path, "frame,time_s\n"); }).find(path + ": its first line is not the header"),
              std::string::npos);
    EXPECT_NE(test::error_message([&] { RowFile::resume(path + ".absent", "index,text\n"); }).find(".absent: cannot open to resume"),
              std::string::npos);
}

TEST(RowFile, ARealFullDiskIsNamed) {
    if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
    const std::string message = test::error_message([] {
        RowFile table("/dev/full", "index,text\n");
        for (int i = 0; i < 10000; ++i) table.append(numbered_row(i));
        table.flush();
    });
    EXPECT_NE(message.find("/dev/full: the disk refused a write (No space left on device)"), std::string::npos) << message;
}

}  // namespace
}  // namespace a4d
