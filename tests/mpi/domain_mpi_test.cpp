// Decomposition, exchange and replica on several ranks (run by mpi.cmake
// under mpirun -np 4). Every rank runs every test; the process fails if any
// rank's test fails.

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "mpsph/core/comm.hpp"
#include "mpsph/domain/collectives.hpp"
#include "mpsph/domain/decomposition.hpp"
#include "mpsph/domain/exchange.hpp"
#include "mpsph/domain/replica.hpp"

using namespace mpsph;

namespace {

// A store with gas, halo and stars, a late module field of each family, and
// values that are functions of the particle ID, so that any field that
// fails to travel with its particle shows.
void fill(ParticleStore& s, std::size_t n_per_type, std::uint64_t first_id, std::uint64_t seed) {
  s.reset({n_per_type, n_per_type, 0, 0, n_per_type, 0});
  auto& rho = s.add<double>("Density", Family::Gas);
  auto& acc = s.add<Vec3>("Acceleration", Family::All);
  auto& age = s.add<float>("StellarAge", Family::Star);
  auto& bin = s.add<std::uint8_t>("TimeBin", Family::All);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t id = first_id + i;
    s.id()[i] = id;
    s.type()[i] = i < n_per_type ? 0 : i < 2 * n_per_type ? 1 : 4;
    s.pos()[i] = {u(rng), u(rng), u(rng)};
    s.vel()[i] = {double(id), -double(id), 0.5 * double(id)};
    s.mass()[i] = 1.0 + 1e-3 * double(id);
    acc[i] = {1.0 / double(id), 2.0, 3.0};
    bin[i] = std::uint8_t(id % 200);
  }
  for (std::size_t i = 0; i < s.n_gas(); ++i) rho[i] = 10.0 * double(s.id()[i]);
  for (std::size_t k = 0; k < s.n_star(); ++k) age[k] = float(s.id()[s.star_begin() + k]);
}

void expect_fields_follow_ids(ParticleStore& s) {
  const auto& rho = s.get<double>("Density");
  const auto& acc = s.get<Vec3>("Acceleration");
  const auto& age = s.get<float>("StellarAge");
  const auto& bin = s.get<std::uint8_t>("TimeBin");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t id = s.id()[i];
    ASSERT_EQ(s.vel()[i][0], double(id));
    ASSERT_EQ(s.mass()[i], 1.0 + 1e-3 * double(id));
    ASSERT_EQ(acc[i][0], 1.0 / double(id));
    ASSERT_EQ(bin[i], std::uint8_t(id % 200));
    if (i < s.n_gas()) {
      ASSERT_EQ(s.type()[i], 0);
      ASSERT_EQ(rho[i], 10.0 * double(id));
    }
    if (i >= s.star_begin()) {
      ASSERT_EQ(s.type()[i], 4);
      ASSERT_EQ(age[i - s.star_begin()], float(id));
    }
  }
  for (std::size_t i = 1; i < s.size(); ++i) ASSERT_LE(s.type()[i - 1], s.type()[i]) << "type order broken";
}

}  // namespace

TEST(DomainMpi, ExchangeMovesEveryFieldOfEveryTypeToItsDestination) {
  Comm comm;
  ParticleStore s;
  fill(s, 50 + 10 * std::size_t(comm.rank()), 1000000ull * std::uint64_t(comm.rank() + 1), 11 + comm.rank());
  const std::uint64_t n_before = comm.sum(std::uint64_t(s.size()));
  std::vector<int> dest(s.size());
  for (std::size_t i = 0; i < dest.size(); ++i) dest[i] = int(s.id()[i] % std::uint64_t(comm.size()));
  domain::exchange_particles(s, dest, comm);
  EXPECT_EQ(comm.sum(std::uint64_t(s.size())), n_before);
  for (std::size_t i = 0; i < s.size(); ++i)
    ASSERT_EQ(int(s.id()[i] % std::uint64_t(comm.size())), comm.rank()) << "particle on the wrong rank";
  expect_fields_follow_ids(s);
}

TEST(DomainMpi, DecompositionFromOneRankBalancesCountsInCurveOrder) {
  Comm comm;
  ParticleStore s;
  // Everything starts on rank 0, clumped: the case of the first decomposition.
  fill(s, comm.root() ? 3000 : 0, 1, 5);
  for (auto& x : s.pos()) x = {0.1 * x[0] * x[0] * x[0], 0.1 * x[1], 2.0 + x[2]};
  std::vector<double> cost(s.size(), 1.0);
  domain::Decomposition d;
  d.decompose(s.pos(), cost, comm, 16);
  for (std::size_t l = 1; l < d.n_leaves(); ++l) {
    ASSERT_GT(d.leaf_start()[l], d.leaf_start()[l - 1]);
    ASSERT_GE(d.leaf_rank()[l], d.leaf_rank()[l - 1]) << "ranks not contiguous along the curve";
  }
  std::vector<int> dest(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) dest[i] = d.owner(s.pos()[i]);
  domain::exchange_particles(s, dest, comm);
  const std::vector<double> ones(s.size(), 1.0);
  EXPECT_LT(domain::cost_imbalance(ones, comm), 1.15);
  EXPECT_GT(s.size(), 0u);
  for (const Vec3& x : s.pos()) ASSERT_EQ(d.owner(x), comm.rank());
  expect_fields_follow_ids(s);
}

TEST(DomainMpi, DecompositionFollowsMeasuredCost) {
  Comm comm;
  ParticleStore s;
  fill(s, 400, 1 + 100000ull * std::uint64_t(comm.rank()), 17 + comm.rank());
  // Particles with x > 0.5 cost 20 times more.
  std::vector<double> cost(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) cost[i] = s.pos()[i][0] > 0.5 ? 20.0 : 1.0;
  domain::Decomposition d;
  d.decompose(s.pos(), cost, comm, 16);
  std::vector<int> dest(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) dest[i] = d.owner(s.pos()[i]);
  // Move the costs with their particles through a module field.
  auto& c = s.add<double>("Cost", Family::All);
  std::copy(cost.begin(), cost.end(), c.begin());
  domain::exchange_particles(s, dest, comm);
  EXPECT_LT(domain::cost_imbalance(s.get<double>("Cost"), comm), 1.2);
}

TEST(DomainMpi, ReplicaHoldsEveryRankAndSharesChanges) {
  Comm comm;
  ParticleStore s;
  fill(s, comm.rank() == 1 ? 0 : 20, 1 + 1000ull * std::uint64_t(comm.rank()), 3);  // rank 1 is empty
  ParticleStore world;
  domain::Replica rep;
  rep.assemble(s, world, comm);
  EXPECT_EQ(world.size(), comm.sum(std::uint64_t(s.size())));
  expect_fields_follow_ids(world);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t w = rep.world_index(i);
    ASSERT_EQ(world.id()[w], s.id()[i]);
    ASSERT_EQ(rep.local_index(w).value(), i);
  }
  // Each rank changes its gas densities in the world; everyone sees all changes.
  std::vector<std::size_t> gas(s.n_gas());
  std::iota(gas.begin(), gas.end(), 0);
  const auto wgas = rep.to_world(gas);
  for (std::size_t w : wgas) world.get<double>("Density")[w] = -double(world.id()[w]);
  rep.share(world, wgas, wgas, world, comm);
  for (std::size_t w = 0; w < world.n_gas(); ++w) ASSERT_EQ(world.get<double>("Density")[w], -double(world.id()[w]));
  rep.pull(world, gas, s);
  for (std::size_t i = 0; i < s.n_gas(); ++i) ASSERT_EQ(s.get<double>("Density")[i], -double(s.id()[i]));
}

namespace {
// Bytes that name their source rank, destination and position.
std::vector<std::byte> pattern(int from, int to, std::uint64_t n) {
  std::vector<std::byte> v(n);
  for (std::uint64_t k = 0; k < n; ++k) v[k] = std::byte((from * 31 + to * 7 + k) & 0xff);
  return v;
}
}  // namespace

// The chunked path (pieces of 7 bytes here, 2^30 in a run) must deliver what
// the native MPI-3 collectives deliver, with empty blocks among the others.
TEST(DomainMpi, ChunkedCollectivesDeliverWhatTheNativeOnesDo) {
  Comm comm;
  const int P = comm.size(), me = comm.rank();
  const std::uint64_t mine_n = me == 1 ? 0 : 40 + 13 * std::uint64_t(me);
  const auto mine = pattern(me, -1, mine_n);
  for (bool all : {true, false}) {
    domain::Blocks bn, bc;
    const auto native = domain::gather_bytes(mine, comm, all, &bn);
    const auto chunked = domain::gather_bytes(mine, comm, all, &bc, 7);
    EXPECT_EQ(native, chunked);
    EXPECT_EQ(bn.count, bc.count);
    if (all || comm.root()) {
      ASSERT_EQ(native.size(), bn.total);
      for (int r = 0; r < P; ++r) {
        const auto want = pattern(r, -1, bn.count[std::size_t(r)]);
        ASSERT_TRUE(std::equal(want.begin(), want.end(), native.begin() + std::ptrdiff_t(bn.offset[std::size_t(r)])));
      }
    } else {
      EXPECT_TRUE(native.empty());
    }
  }
  std::vector<std::uint64_t> count(static_cast<std::size_t>(P), 0);
  std::vector<std::byte> send;
  for (int r = 0; r < P; ++r) {
    count[std::size_t(r)] = (r + me) % 3 == 0 ? 0 : 5 + 9 * std::uint64_t(r + 2 * me);
    const auto b = pattern(me, r, count[std::size_t(r)]);
    send.insert(send.end(), b.begin(), b.end());
  }
  domain::Blocks rn, rc;
  const auto native = domain::exchange_bytes(send, count, comm, &rn);
  const auto chunked = domain::exchange_bytes(send, count, comm, &rc, 7);
  EXPECT_EQ(native, chunked);
  for (int r = 0; r < P; ++r) {
    const auto want = pattern(r, me, (r + me) % 3 == 0 ? 0 : 5 + 9 * std::uint64_t(me + 2 * r));
    ASSERT_EQ(rn.count[std::size_t(r)], want.size());
    ASSERT_TRUE(std::equal(want.begin(), want.end(), native.begin() + std::ptrdiff_t(rn.offset[std::size_t(r)])));
  }
}

int main(int argc, char** argv) {
  MpiEnvironment mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  Comm comm;
  if (!comm.root()) ::testing::GTEST_FLAG(print_time) = false;
  const int failed = RUN_ALL_TESTS() != 0 ? 1 : 0;
  const bool any = comm.any(failed != 0);
  return any ? 1 : 0;
}
