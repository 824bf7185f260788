#include "mpsph/domain/peano.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "mpsph/core/error.hpp"

namespace mpsph::domain {

BoundingCube bounding_cube(std::span<const Vec3> pos) {
  BoundingCube cube;
  if (pos.empty()) return cube;
  Vec3 lo = pos[0], hi = pos[0];
  for (std::size_t i = 0; i < pos.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = pos[i][k];
      if (!std::isfinite(v))
        throw Error("bounding_cube: particle " + std::to_string(i) + " has non-finite position component " +
                    std::to_string(k) + " = " + std::to_string(v));
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  }
  double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (side <= 0.0) {
    cube.side = 1.0;
    for (int k = 0; k < 3; ++k) cube.corner[k] = lo[k] - 0.5;
    return cube;
  }
  // Enlarge a little so that the maximum maps strictly inside the cube, and
  // centre the extent so both ends have the same margin.
  side *= 1.0 + 1e-9;
  side += 4.0 * std::numeric_limits<double>::epsilon() *
          std::max({std::abs(lo[0]), std::abs(lo[1]), std::abs(lo[2]), std::abs(hi[0]), std::abs(hi[1]),
                    std::abs(hi[2])});
  cube.side = side;
  for (int k = 0; k < 3; ++k) cube.corner[k] = 0.5 * (lo[k] + hi[k]) - 0.5 * side;
  return cube;
}

std::array<std::uint32_t, 3> cell_coords(const Vec3& x, const BoundingCube& cube) {
  const double scale = static_cast<double>(kPHCells) / cube.side;
  std::array<std::uint32_t, 3> c{};
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor((x[k] - cube.corner[k]) * scale);
    c[k] = f <= 0.0 ? 0u : f >= static_cast<double>(kPHCells - 1) ? kPHCells - 1 : static_cast<std::uint32_t>(f);
  }
  return c;
}

namespace {
// The bits of v (up to 21) spread to every third bit: bit b goes to bit 3b.
std::uint64_t spread_by_three(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

// Skilling (2004, AIP Conf. Proc. 707, 381): the Hilbert index in "transposed"
// form is obtained from the axes by undoing the curve's rotations/reflections
// from the most significant bit down, then Gray-encoding. Written without
// data-dependent branches (each step's choice is a mask), since a branch on
// a coordinate bit is a coin toss for the predictor: the tree builds compute
// a key for every particle (docs/performance.md).
PHKey peano_hilbert_key(std::array<std::uint32_t, 3> x, int bits) {
  const std::uint32_t top = 1u << (bits - 1);
  for (std::uint32_t q = top; q > 1; q >>= 1) {
    const std::uint32_t p = q - 1;
    for (int i = 0; i < 3; ++i) {
      // bit set: invert the low bits of x[0]; else exchange them with x[i]'s
      const std::uint32_t set = 0u - ((x[i] & q) != 0u);
      const std::uint32_t t = (x[0] ^ x[i]) & p & ~set;
      x[0] ^= (p & set) | t;
      if (i != 0) x[i] ^= t;
    }
  }
  x[1] ^= x[0];
  x[2] ^= x[1];
  std::uint32_t t = 0;
  for (std::uint32_t q = top; q > 1; q >>= 1) t ^= (q - 1) & (0u - ((x[2] & q) != 0u));
  for (auto& v : x) v ^= t;
  // interleave: bit b of x[0], x[1], x[2] becomes bit 3b + 2, 3b + 1, 3b of the key
  return (spread_by_three(x[0]) << 2) | (spread_by_three(x[1]) << 1) | spread_by_three(x[2]);
}

std::array<std::uint32_t, 3> peano_hilbert_coords(PHKey key, int bits) {
  std::array<std::uint32_t, 3> x{0, 0, 0};
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < 3; ++i) x[i] |= static_cast<std::uint32_t>((key >> (3 * b + (2 - i))) & 1u) << b;
  const std::uint32_t n = 2u << (bits - 1);
  std::uint32_t t = x[2] >> 1;
  x[2] ^= x[1];
  x[1] ^= x[0];
  x[0] ^= t;
  for (std::uint32_t q = 2; q != n; q <<= 1) {
    const std::uint32_t p = q - 1;
    for (int i = 2; i >= 0; --i) {
      if (x[i] & q) {
        x[0] ^= p;
      } else {
        t = (x[0] ^ x[i]) & p;
        x[0] ^= t;
        x[i] ^= t;
      }
    }
  }
  return x;
}

void compute_keys(std::span<const Vec3> pos, const BoundingCube& cube, std::span<PHKey> keys) {
  if (keys.size() != pos.size()) throw Error("compute_keys: keys and positions differ in length");
  for (std::size_t i = 0; i < pos.size(); ++i) keys[i] = peano_hilbert_key(cell_coords(pos[i], cube));
}

std::vector<std::size_t> key_order(std::span<const PHKey> keys) {
  std::vector<std::pair<PHKey, std::size_t>> kv(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) kv[i] = {keys[i], i};
  std::sort(kv.begin(), kv.end());
  std::vector<std::size_t> order(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) order[i] = kv[i].second;
  return order;
}

}  // namespace mpsph::domain
