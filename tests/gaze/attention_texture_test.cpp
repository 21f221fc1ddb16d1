// The attention store: what it holds after shares go in, that small shares are not lost to float
// rounding, that its size follows the texels looked at and not how often, and that the outputs'
// destructive visit leaves nothing behind.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "attention4d/gaze/attention_texture.hpp"

namespace a4d {
namespace {

TEST(AttentionTexture, HoldsEachTexelsSecondsAndBalancesTheBooks) {
    AttentionAccumulator attention;
    const std::vector<AttentionShare> shares{{0, 5, 0.25}, {0, 5, 0.5}, {0, 9000, 0.125}, {3, 5, 1.0}};
    attention.add_shares(shares);
    GazeHit missed;
    missed.status = GazeStatus::miss;
    attention.add(missed, 0.0625);
    EXPECT_EQ(attention.object_ids(), (std::vector<std::uint32_t>{0, 3}));
    EXPECT_DOUBLE_EQ(attention.texel(0, 5), 0.75);
    EXPECT_DOUBLE_EQ(attention.texel(0, 9000), 0.125);
    EXPECT_DOUBLE_EQ(attention.texel(3, 5), 1.0);
    EXPECT_EQ(attention.texel(0, 6), 0.0);
    EXPECT_EQ(attention.texel(7, 5), 0.0);
    EXPECT_EQ(attention.texels_attended(0), 2u);
    EXPECT_DOUBLE_EQ(attention.object_seconds(0), 0.875);
    EXPECT_DOUBLE_EQ(attention.attributed(), 1.875);
    EXPECT_DOUBLE_EQ(attention.unattributed(), 0.0625);
}

TEST(AttentionTexture, KeepsSmallSharesOfALongFixation) {
    // A texel looked at for an hour in shares of 10 µs (a 100 Hz sample's sliver of a foveal
    // window): added to a float one by one, each share would be below half the float's step at
    // a few seconds and the total would stall. Other texels between them force the store to
    // move its pending sums into the floats again and again.
    AttentionAccumulator attention;
    std::vector<AttentionShare> others(150'000);
    double expected = 0;
    for (int round = 0; round < 40; ++round) {
        for (int i = 0; i < 10'000; ++i) attention.add_shares(std::vector<AttentionShare>{{1, 42, 1e-5}});
        expected += 10'000 * 1e-5;
        for (std::size_t i = 0; i < others.size(); ++i) others[i] = {1, static_cast<std::uint32_t>(100'000 + i + round), 1e-6};
        attention.add_shares(others);  // more distinct texels than the store keeps pending
    }
    EXPECT_NEAR(attention.texel(1, 42), expected, 1e-6 * expected);
    double total = 0;
    attention.for_each_texel(1, [&](std::uint32_t, double seconds) { total += seconds; });
    EXPECT_NEAR(total, attention.attributed(), 1e-6 * attention.attributed());
}

TEST(AttentionTexture, SizeFollowsTheTexelsLookedAtNotTheRecordingsLength) {
    // A million texels looked at once, then nine times more: the store does not grow.
    AttentionAccumulator attention;
    std::vector<AttentionShare> shares(1'000'000);
    for (std::uint32_t i = 0; i < shares.size(); ++i) shares[i] = {0, 3 * i, 1e-3};  // a sparse lattice, as on a minified texture
    attention.add_shares(shares);
    attention.texel(0, 0);  // all pending moved into the floats
    const std::size_t once = attention.bytes();
    for (int again = 0; again < 9; ++again) attention.add_shares(shares);
    attention.texel(0, 0);
    EXPECT_EQ(attention.bytes(), once);
    // 4 bytes a texel of the 3-million-texel range the lattice spans, and the pending sums' index.
    EXPECT_LT(once, std::size_t(3'000'000) * 4 + (std::size_t(2) << 20));
    EXPECT_NEAR(attention.texel(0, 3 * 777), 10e-3, 1e-9);
}

TEST(AttentionTexture, TakingAnObjectLeavesTheOthers) {
    AttentionAccumulator attention;
    attention.add_shares(std::vector<AttentionShare>{{0, 1, 0.5}, {0, 70'000, 0.25}, {2, 1, 1.0}});
    double taken = 0;
    std::size_t texels = 0;
    attention.take_each_texel(0, [&](std::uint32_t, double seconds) { taken += seconds, ++texels; });
    EXPECT_DOUBLE_EQ(taken, 0.75);
    EXPECT_EQ(texels, 2u);
    EXPECT_FALSE(attention.has_object(0));
    EXPECT_EQ(attention.texel(0, 1), 0.0);
    EXPECT_DOUBLE_EQ(attention.texel(2, 1), 1.0);
    EXPECT_DOUBLE_EQ(attention.attributed(), 1.75);  // the books are the shares', not the store's
}

}  // namespace
}  // namespace a4d
