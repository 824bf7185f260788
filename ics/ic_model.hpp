#pragma once
// What every IC model produces: particles per GADGET type in internal units.
// The one IC writer (io/snapshot) turns this into an HDF5 file, so every
// model shares the same format and checks.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mpsph::ics {

struct TypeParticles {
  std::vector<std::array<double, 3>> pos;
  std::vector<std::array<double, 3>> vel;
  std::vector<double> mass;
  std::vector<double> u;  // specific internal energy, gas (type 0) only
  std::vector<std::uint64_t> ids;
  std::size_t size() const { return pos.size(); }
};

struct ICParticles {
  std::array<TypeParticles, 6> types;  // index = GADGET particle type
  double box_size = 0.0;               // > 0: periodic cube [0, box_size)^3
  std::string description;             // one line, what was realised
  // The model's realised numbers (masses, radii, Q, ...), written as
  // attributes of the IC file's /ICModel group (one value: scalar).
  std::map<std::string, std::vector<double>> attributes;
};

}  // namespace mpsph::ics
