// 64-bit message layouts (issue 17 item 4): the counts of a 3 x 10^9-particle
// run, built on paper (no particle is allocated), must come out exact where
// an int would have wrapped.

#include <gtest/gtest.h>

#include <climits>
#include <cstdint>
#include <vector>

#include "mpsph/core/error.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/domain/collectives.hpp"

using namespace mpsph;
using namespace mpsph::domain;

namespace {

constexpr std::uint64_t kGas = 1'000'000'000, kDark = 2'000'000'000;  // 3 x 10^9 particles

// Record sizes of a store with the columns a gas run carries: the core
// fields plus a few gas and star fields, as exchange and replica pack them.
std::array<std::uint64_t, 2> record_bytes() {
  ParticleStore s;
  s.reset({1, 1, 0, 0, 0, 0});
  s.add<double>("Density", Family::Gas);
  s.add<double>("Entropy", Family::Gas);
  s.add<Vec3>("Acceleration", Family::All);
  s.add<std::uint8_t>("TimeBin", Family::All);
  return {s.packed_size(0), s.packed_size(1)};
}

// The check every layout below must pass: offsets are the exact running sums
// (computed here in 128-bit arithmetic), the pieces tile [0, total) in order,
// and each piece fits the int of an MPI-3 call.
__extension__ typedef unsigned __int128 u128;

void expect_exact(const Blocks& b, const std::vector<std::uint64_t>& count) {
  u128 run = 0;
  ASSERT_EQ(b.count, count);
  for (std::size_t r = 0; r < count.size(); ++r) {
    ASSERT_TRUE(u128(b.offset[r]) == run) << "offset of block " << r << " wrapped";
    run += count[r];
  }
  ASSERT_TRUE(u128(b.total) == run) << "total wrapped";
}

void expect_tiling(std::uint64_t n) {
  const auto p = pieces_of(n);
  std::uint64_t next = 0;
  for (const Piece& q : p) {
    ASSERT_EQ(q.begin, next);
    ASSERT_GT(q.size, 0u);
    ASSERT_LE(q.size, kMessageLimit);
    ASSERT_LE(q.size, std::uint64_t(INT_MAX));
    next += q.size;
  }
  EXPECT_EQ(next, n);
  EXPECT_EQ(p.size(), (n + kMessageLimit - 1) / kMessageLimit);
}

}  // namespace

TEST(LargeCounts, GatheringAThreeBillionParticleRunOnOneRankIsLaidOutExactly) {
  // collect_particles on one rank of a 3e9 run: one type byte per particle,
  // then the records.
  const auto rec = record_bytes();
  const std::uint64_t types = kGas + kDark, bytes = kGas * rec[0] + kDark * rec[1];
  ASSERT_GT(types, std::uint64_t(INT_MAX));
  for (std::uint64_t n : {types, bytes}) {
    const Blocks b = blocks_of(std::vector<std::uint64_t>{n});
    expect_exact(b, {n});
    EXPECT_FALSE(fits_native(b)) << n << " bytes must not go through an int-counted call";
    expect_tiling(n);
  }
}

TEST(LargeCounts, ThreeBillionParticlesOver2And256RanksKeepEveryOffsetExact) {
  const auto rec = record_bytes();
  for (std::uint64_t P : {2u, 256u}) {
    std::vector<std::uint64_t> n(P), bytes(P);
    for (std::uint64_t r = 0; r < P; ++r) {
      // Uneven on purpose: the last rank takes the remainder.
      const std::uint64_t g = kGas / P + (r + 1 == P ? kGas % P : 0), d = kDark / P + (r + 1 == P ? kDark % P : 0);
      n[r] = g + d;
      bytes[r] = g * rec[0] + d * rec[1];
    }
    const Blocks bn = blocks_of(n), bb = blocks_of(bytes);
    expect_exact(bn, n);
    expect_exact(bb, bytes);
    EXPECT_EQ(bn.total, kGas + kDark);
    EXPECT_EQ(bb.total, kGas * rec[0] + kDark * rec[1]);
    EXPECT_GT(bb.offset.back(), std::uint64_t(INT_MAX)) << "the test must reach past an int";
    EXPECT_FALSE(fits_native(bb));
    for (std::uint64_t c : bytes) expect_tiling(c);
  }
}

TEST(LargeCounts, SmallLayoutsTakeTheNativePathAndOverflowIsRefused) {
  EXPECT_TRUE(fits_native(blocks_of(std::vector<std::uint64_t>{10, 0, 20})));
  EXPECT_FALSE(fits_native(blocks_of(std::vector<std::uint64_t>{10, 0, 20}), 29));
  EXPECT_TRUE(fits_native(blocks_of(std::vector<std::uint64_t>{10, 0, 20}), 30));
  EXPECT_THROW(blocks_of(std::vector<std::uint64_t>{UINT64_MAX, 1}), Error);
  EXPECT_TRUE(pieces_of(0).empty());
  EXPECT_THROW(pieces_of(5, 0), Error);
  const auto p = pieces_of(10, 4);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[2].begin, 8u);
  EXPECT_EQ(p[2].size, 2u);
}
