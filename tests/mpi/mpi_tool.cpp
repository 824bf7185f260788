// Helper for the multi-rank tests (tests/mpi/mpi.cmake), run on one process:
//   mpi_tool compare A.hdf5 B.hdf5 TOL       every field both snapshots hold, matched by particle ID:
//                                            max |a - b| / max |a| <= TOL per field; masses and IDs equal
//   mpi_tool core A.hdf5 B.hdf5               positions, velocities, masses, IDs equal; u to 1e-12
//   mpi_tool momentum A.hdf5 B.hdf5 TOL      total momentum agrees to TOL of sum m |v|
//   mpi_tool energy A/energy.txt B/energy.txt TOL   last lines: total energy agrees to TOL relative
//   mpi_tool clusters OUT.hdf5 N             8 clumps of N particles, one per octant, with one
//                                            heavy particle in the clump that is third in curve order
//   mpi_tool moved DOMAIN.txt                every step moved particles between ranks
// Reading a snapshot written by N ranks here is itself the "reads on one
// rank" check.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ic_writer.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/domain/peano.hpp"
#include "mpsph/io/snapshot.hpp"

using namespace mpsph;

namespace {

struct Loaded {
  ParticleStore s;
  std::map<std::uint64_t, std::size_t> index;  // ID -> store index
};

void load(const std::string& path, Loaded& out) {
  io::read_snapshot(path, out.s);
  for (std::size_t i = 0; i < out.s.size(); ++i) out.index[out.s.id()[i]] = i;
}

// Entry of column c for store index i as doubles (components).
template <class T>
bool values(const ParticleStore& s, const ColumnBase* c, std::size_t i, std::vector<double>& v) {
  if (c->type() != typeid(T)) return false;
  const auto& col = s.get<T>(c->name());
  std::size_t k = i;
  if (c->family() == Family::Gas) {
    if (i >= s.n_gas()) return true;
  } else if (c->family() == Family::Star) {
    if (i < s.star_begin()) return true;
    k = i - s.star_begin();
  }
  if constexpr (std::is_same_v<T, Vec3>) v.assign(col[k].begin(), col[k].end());
  else v.assign(1, double(col[k]));
  return true;
}

void entry(const ParticleStore& s, const ColumnBase* c, std::size_t i, std::vector<double>& v) {
  v.clear();
  if (values<double>(s, c, i, v) || values<float>(s, c, i, v) || values<Vec3>(s, c, i, v) ||
      values<std::uint64_t>(s, c, i, v) || values<std::uint32_t>(s, c, i, v) || values<std::int64_t>(s, c, i, v) ||
      values<std::int32_t>(s, c, i, v) || values<std::uint8_t>(s, c, i, v))
    return;
  throw Error("mpi_tool: field " + c->name() + " has an unknown type");
}

int compare(const std::string& a_path, const std::string& b_path, double tol, bool core_only = false) {
  Loaded a, b;
  load(a_path, a);
  load(b_path, b);
  if (a.s.counts() != b.s.counts()) {
    std::printf("particle counts differ\n");
    return 1;
  }
  int bad = 0;
  std::vector<double> va, vb;
  for (const ColumnBase* c : a.s.columns()) {
    const bool core = c->name() == "Coordinates" || c->name() == "Velocities" || c->name() == "Masses" ||
                      c->name() == "ParticleIDs" || c->name() == "ParticleType" || c->name() == "InternalEnergy";
    if (core_only && !core) continue;
    if (!b.s.has(c->name())) {
      std::printf("%s: only in %s\n", c->name().c_str(), a_path.c_str());
      ++bad;
      continue;
    }
    const ColumnBase* cb = nullptr;
    for (const ColumnBase* x : b.s.columns())
      if (x->name() == c->name()) cb = x;
    double scale = 0, diff = 0;
    for (const auto& [id, i] : a.index) {
      const auto it = b.index.find(id);
      if (it == b.index.end()) {
        std::printf("particle ID %llu missing in %s\n", static_cast<unsigned long long>(id), b_path.c_str());
        return 1;
      }
      entry(a.s, c, i, va);
      entry(b.s, cb, it->second, vb);
      if (va.size() != vb.size()) {
        std::printf("%s: particle ID %llu has another type in the two files\n", c->name().c_str(),
                    static_cast<unsigned long long>(id));
        return 1;
      }
      for (std::size_t k = 0; k < va.size(); ++k) {
        scale = std::max(scale, std::abs(va[k]));
        diff = std::max(diff, std::abs(va[k] - vb[k]));
      }
    }
    const bool exact = c->name() == "ParticleIDs" || c->name() == "Masses" || c->name() == "ParticleType" ||
                       (core_only && c->name() != "InternalEnergy");
    const double rel = scale > 0 ? diff / scale : diff;
    const bool ok = exact ? diff == 0 : rel <= tol;
    std::printf("%-24s max |a-b| / max |a| = %.3e %s\n", c->name().c_str(), rel, ok ? "" : "FAIL");
    if (!ok) ++bad;
  }
  for (const ColumnBase* c : b.s.columns())
    if (!core_only && !a.s.has(c->name())) {
      std::printf("%s: only in %s\n", c->name().c_str(), b_path.c_str());
      ++bad;
    }
  return bad ? 1 : 0;
}

int momentum(const std::string& a_path, const std::string& b_path, double tol) {
  Loaded a, b;
  load(a_path, a);
  load(b_path, b);
  auto total = [](const ParticleStore& s, double& scale) {
    Vec3 p{};
    scale = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        p[k] += s.mass()[i] * s.vel()[i][k];
        scale += s.mass()[i] * std::abs(s.vel()[i][k]);
      }
    return p;
  };
  double sa = 0, sb = 0;
  const Vec3 pa = total(a.s, sa), pb = total(b.s, sb);
  double d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(pa[k] - pb[k]));
  std::printf("momentum difference %.3e of sum m|v| = %.6e\n", d / sa, sa);
  return d <= tol * sa ? 0 : 1;
}

std::vector<double> last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') last = line;
  std::istringstream ss(last);
  std::vector<double> v;
  for (double x; ss >> x;) v.push_back(x);
  if (v.size() < 5) throw Error(path + ": no energy line");
  return v;
}

int energy(const std::string& a, const std::string& b, double tol) {
  const auto ea = last_line(a), eb = last_line(b);
  const double rel = std::abs(ea[4] - eb[4]) / std::abs(ea[4]);
  std::printf("t = %g / %g: total energy %.12e vs %.12e, relative difference %.3e\n", ea[0], eb[0], ea[4], eb[4], rel);
  return ea[0] == eb[0] && rel <= tol ? 0 : 1;
}

int clusters(const std::string& out, std::size_t n) {
  ics::ICParticles ic;
  ic.description = "8 clumps for the multi-rank failure test";
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  // Curve order of the octants: the level-1 key digit of (x > 0, y > 0, z > 0).
  int lone_octant = -1;
  for (int o = 0; o < 8; ++o)
    if (domain::peano_hilbert_key({std::uint32_t(o & 1), std::uint32_t((o >> 1) & 1), std::uint32_t((o >> 2) & 1)}, 1) == 4)
      lone_octant = o;
  std::uint64_t id = 1;
  auto& dm = ic.types[1];
  for (int o = 0; o < 8; ++o) {
    const Vec3 c{o & 1 ? 1.0 : -1.0, (o >> 1) & 1 ? 1.0 : -1.0, (o >> 2) & 1 ? 1.0 : -1.0};
    for (std::size_t k = 0; k < n; ++k) {
      Vec3 x{c[0] + u(rng), c[1] + u(rng), c[2] + u(rng)};
      if (o == lone_octant && k == 0) {
        // A particle 10^4 times heavier than the others: its clump alone
        // needs steps far below the other clumps' (a lone gas particle no
        // longer gets that far: too few gas particles for DesNumNgb is an
        // error of the ICs, found on every rank alike).
        dm.pos.push_back(c);
        dm.vel.push_back({0, 0, 0});
        dm.mass.push_back(1e4 / double(8 * n));
        dm.ids.push_back(id++);
        continue;
      }
      dm.pos.push_back(x);
      dm.vel.push_back({0, 0, 0});
      dm.mass.push_back(1.0 / double(8 * n));
      dm.ids.push_back(id++);
    }
  }
  ics::write_ic(out, ic, Units{});
  std::printf("heavy particle in octant %d (third rank of four in curve order)\n", lone_octant);
  return 0;
}

int moved(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int steps = 0, bad = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double step = 0, t = 0, n = 0;
    ss >> step >> t >> n;
    if (step == 0) continue;  // the initial distribution
    ++steps;
    if (n == 0) {
      std::printf("step %g: no particle changed rank\n", step);
      ++bad;
    }
  }
  std::printf("%d steps, %d without a border crossing\n", steps, bad);
  return steps > 0 && bad == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> a(argv + 1, argv + argc);
    if (a.size() == 4 && a[0] == "compare") return compare(a[1], a[2], std::stod(a[3]));
    if (a.size() == 3 && a[0] == "core") return compare(a[1], a[2], 1e-12, true);
    if (a.size() == 4 && a[0] == "momentum") return momentum(a[1], a[2], std::stod(a[3]));
    if (a.size() == 4 && a[0] == "energy") return energy(a[1], a[2], std::stod(a[3]));
    if (a.size() == 3 && a[0] == "clusters") return clusters(a[1], std::stoul(a[2]));
    if (a.size() == 2 && a[0] == "moved") return moved(a[1]);
    std::fprintf(stderr, "usage: see tests/mpi/mpi_tool.cpp\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpi_tool: %s\n", e.what());
    return 1;
  }
}
