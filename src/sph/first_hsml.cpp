#include "mpsph/sph/first_hsml.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace mpsph::sph {

std::size_t fill_missing_smoothing_lengths(const tree::Tree& gas_tree, std::span<double> hsml, double n_ngb) {
  const std::size_t n_gas = std::min(hsml.size(), gas_tree.n_gas());
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < n_gas; ++i)
    if (!(hsml[i] > 0.0) || !std::isfinite(hsml[i])) missing.push_back(i);
  if (missing.empty()) return 0;
  const auto& nodes = gas_tree.nodes();
  const auto& order = gas_tree.order();
  const double want = std::max(1.0, std::min(n_ngb, double(n_gas)));
  std::vector<double> guess(n_gas, 0.0);
  // Pre-order: a node comes before its children, so the deepest qualifying
  // node around a particle writes last.
  for (const tree::Node& nd : nodes) {
    if (double(nd.n_gas) < want) continue;
    double vol = 1.0;
    for (int k = 0; k < 3; ++k) vol *= std::max(nd.gas_hi[k] - nd.gas_lo[k], 1e-3 * nd.side);
    const double h = std::cbrt(3.0 * want * vol / (4.0 * std::numbers::pi * double(nd.n_gas)));
    for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k)
      if (order[k] < n_gas) guess[order[k]] = h;
  }
  for (std::size_t i : missing) hsml[i] = guess[i];
  return missing.size();
}

}  // namespace mpsph::sph
