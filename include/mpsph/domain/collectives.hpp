#pragma once
// Collectives with 64-bit counts and offsets. The MPI-3 calls take `int`
// counts and displacements, and the Open MPI we build against (4.1) has no
// MPI-4 large-count (_c) variants, so a block of more than 2^31 - 1 bytes, or
// a buffer offset past that, cannot go through MPI_Alltoallv or
// MPI_Allgatherv. These calls use the native collective when every number is
// small and otherwise send each block point to point in pieces of at most
// `limit` bytes. Both paths deliver the same bytes to the same places, so a
// result never depends on which one ran.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mpsph/core/comm.hpp"

namespace mpsph::domain {

// Bytes in one piece on the chunked path (and the largest total the native
// path is trusted with).
inline constexpr std::uint64_t kMessageLimit = std::uint64_t(1) << 30;

// Blocks laid back to back: offset[r] = count[0] + ... + count[r - 1].
struct Blocks {
  std::vector<std::uint64_t> count, offset;
  std::uint64_t total = 0;
};

// Throws if the total does not fit 64 bits.
Blocks blocks_of(std::span<const std::uint64_t> count);

// Whether an int-counted MPI-3 collective can carry these blocks: the total
// (hence every count and offset) is at most `limit` and at most INT_MAX.
bool fits_native(const Blocks& b, std::uint64_t limit = kMessageLimit);

// [begin, begin + size) pieces of at most `limit` (> 0) covering [0, n) in
// order; none for n = 0.
struct Piece {
  std::uint64_t begin = 0, size = 0;
};
std::vector<Piece> pieces_of(std::uint64_t n, std::uint64_t limit = kMessageLimit);

// Collective: every rank's `mine`, back to back in rank order, on every rank
// (all_ranks) or on rank 0 only (the others get an empty buffer). `layout`,
// if given, receives every rank's block on every rank.
std::vector<std::byte> gather_bytes(std::span<const std::byte> mine, const Comm& comm, bool all_ranks,
                                    Blocks* layout = nullptr, std::uint64_t limit = kMessageLimit);

// Collective: send[offset r .. + send_count[r]) goes to rank r (the blocks
// back to back in rank order); returns what arrived, back to back in source
// rank order. `received`, if given, receives that layout.
std::vector<std::byte> exchange_bytes(std::span<const std::byte> send, std::span<const std::uint64_t> send_count,
                                      const Comm& comm, Blocks* received = nullptr,
                                      std::uint64_t limit = kMessageLimit);

}  // namespace mpsph::domain
