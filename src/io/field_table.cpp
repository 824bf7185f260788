#include "mpsph/io/fields.hpp"

#include "mpsph/core/constants.hpp"

namespace mpsph::io {

namespace {
constexpr unsigned kAll = 0b011111;  // types 0-4
constexpr unsigned kGas = 0b000001;
constexpr unsigned kStar = 0b010000;
constexpr double g = constants::gamma;
}  // namespace

const std::vector<OutputField>& output_fields() {
  // Exponents and names follow docs/snapshot-format.md section 8.
  static const std::vector<OutputField> table = {
      {"Coordinates", Family::All, kAll, MemType::Vec3, DiskType::F64, 1, 0, 0, 1, -1, UnitKind::Code, "cm",
       "position", "core"},
      {"Velocities", Family::All, kAll, MemType::Vec3, DiskType::F32, 0, 0, 1, 0.5, 0, UnitKind::Code, "cm s^-1",
       "velocity (peculiar velocity / sqrt(a) in comoving runs)", "core"},
      {"ParticleIDs", Family::All, kAll, MemType::U64, DiskType::U64, 0, 0, 0, 0, 0, UnitKind::None,
       "dimensionless", "unique particle identifier", "core"},
      {"Masses", Family::All, kAll, MemType::Double, DiskType::F32, 0, 1, 0, 0, -1, UnitKind::Code, "g",
       "particle mass", "core"},
      {"Potential", Family::All, kAll, MemType::Double, DiskType::F32, 0, 0, 2, -1, 0, UnitKind::Code,
       "erg g^-1", "gravitational potential", "gravity"},
      {"Acceleration", Family::All, kAll, MemType::Vec3, DiskType::F32, -1, 0, 2, -2, 1, UnitKind::Code,
       "cm s^-2", "total acceleration", "gravity"},
      {"InternalEnergy", Family::Gas, kGas, MemType::Double, DiskType::F32, 0, 0, 2, 0, 0, UnitKind::Code,
       "erg g^-1", "specific internal energy of the particle's own phase", "sph"},
      {"Density", Family::Gas, kGas, MemType::Double, DiskType::F32, -3, 1, 0, -3, 2, UnitKind::Code, "g cm^-3",
       "SPH density used by the hydrodynamics (phase-decoupled estimate)", "sph"},
      {"SmoothingLength", Family::Gas, kGas, MemType::Double, DiskType::F32, 1, 0, 0, 1, -1, UnitKind::Code, "cm",
       "radius of compact support of the SPH kernel", "sph"},
      {"Entropy", Family::Gas, kGas, MemType::Double, DiskType::F32, 3 * g - 3, 1 - g, 2, 0, 2 * (1 - g),
       UnitKind::Code, "g^(1-gamma) cm^(3gamma-1) s^-2", "entropic function A = P / rho^gamma", "sph"},
      {"StarFormationRate", Family::Gas, kGas, MemType::Double, DiskType::F32, 0, 0, 0, 0, 0,
       UnitKind::SolarMassYr, "g s^-1", "instantaneous star formation rate", "starform"},
      {"Metallicity", Family::Gas, kGas, MemType::Double, DiskType::F32, 0, 0, 0, 0, 0, UnitKind::None,
       "dimensionless", "metal mass fraction Z = 1 - X - Y", "chemistry"},
      {"StellarFormationTime", Family::Star, kStar, MemType::Double, DiskType::F32, 1, 0, -1, 0, -1,
       UnitKind::Time, "s", "formation time in code units", "starform"},
      {"InitialMass", Family::Star, kStar, MemType::Double, DiskType::F64, 0, 1, 0, 0, -1, UnitKind::Code, "g",
       "stellar mass at birth", "starform"},
      {"Metallicity", Family::Star, kStar, MemType::Double, DiskType::F32, 0, 0, 0, 0, 0, UnitKind::None,
       "dimensionless", "metal mass fraction inherited at birth", "chemistry", "StarMetallicity"},
      {"PhaseFlag", Family::Gas, kGas, MemType::U8, DiskType::U8, 0, 0, 0, 0, 0, UnitKind::None, "dimensionless",
       "phase by the decoupling criterion at output: 0 diffuse/hot, 1 cold/dense", "multiphase"},
      {"ProgenitorParticleID", Family::Star, kStar, MemType::U64, DiskType::U64, 0, 0, 0, 0, 0, UnitKind::None,
       "dimensionless", "ID of the gas particle the star formed from", "starform"},
  };
  return table;
}

const OutputField* find_output_field(const std::string& column) {
  for (const auto& f : output_fields())
    if (f.column_name() == column) return &f;
  return nullptr;
}

}  // namespace mpsph::io
