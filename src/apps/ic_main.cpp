// mpsph-ic: one initial-condition generator, a subcommand per model, one writer.

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "collapse.hpp"
#include "equilibrium_spheres.hpp"
#include "glass.hpp"
#include "hydro_tests.hpp"
#include "ic_writer.hpp"
#include "milkyway.hpp"
#include "mpsph/core/comm.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/params.hpp"

using namespace mpsph;

namespace {

// A model's options: name -> (setter, help, default text).
struct Option {
  std::function<void(const std::string&)> set;
  std::string help, def;
};
using Options = std::map<std::string, Option>;

double to_double(const std::string& k, const std::string& v) {
  double x;
  if (!parse_decimal(v, x)) throw Error("--" + k + ": '" + v + "' is not a number");
  return x;
}
// Default text: %.10g, so 3.085678e21 rather than std::to_string's 22 digits.
template <class T>
std::string default_text(T x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", double(x));
  return buf;
}

template <class T>
Option num(T& x, const std::string& help) {
  return {[&x, help](const std::string& v) {
            const double d = to_double(help, v);
            if constexpr (std::is_integral_v<T>) {
              if (d < 0 || d != double(T(d))) throw Error("'" + v + "' is not a non-negative whole number");
            }
            x = T(d);
          },
          help, default_text(x)};
}
Option lattice_kind(ics::LatticeKind& k) {
  return {[&k](const std::string& v) {
            if (v == "cubic") k = ics::LatticeKind::cubic;
            else if (v == "bcc") k = ics::LatticeKind::bcc;
            else if (v == "jittered") k = ics::LatticeKind::jittered;
            else throw Error("--lattice: '" + v + "' is not one of cubic, bcc, jittered");
          },
          "lattice: cubic, bcc or jittered", "cubic"};
}

struct Model {
  std::string help;
  std::function<Options()> options;  // binds to the model's option struct
  std::function<ics::ICParticles()> make;
};

void usage(const std::map<std::string, Model>& models) {
  std::printf("usage: mpsph-ic MODEL --output FILE [--option value ...]\n       mpsph-ic MODEL --help\nmodels:\n");
  for (const auto& [name, m] : models) std::printf("  %-10s %s\n", name.c_str(), m.help.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  MpiEnvironment mpi(argc, argv);
  ics::CollapseOptions collapse;
  ics::SphereOptions sphere;
  sphere.type = 1;
  ics::LatticeOptions lattice;
  ics::SodOptions sod;
  ics::SedovOptions sedov;
  ics::NohOptions noh;
  ics::GreshoOptions gresho;
  ics::GlassOptions glass;
  ics::EvrardOptions evrard;
  ics::MilkyWayOptions milkyway;
  std::string report;
  bool spin_set = false;
  (void)spin_set;

  std::map<std::string, Model> models;
  models["collapse"] = {"protogalactic collapse sphere of Scannapieco et al. 2006 (rho ~ 1/r, solid-body spin)",
                        [&] {
                          return Options{{"mass", num(collapse.mass, "total mass, h^-1 Msun")},
                                         {"ngas", num(collapse.ngas, "gas particles (approx.; DM the same)")},
                                         {"baryon-fraction", num(collapse.baryon_fraction, "gas mass fraction")},
                                         {"spin", num(collapse.spin, "spin parameter lambda")},
                                         {"thermal-fraction", num(collapse.thermal_fraction, "u M / |W|")},
                                         {"seed", num(collapse.seed, "random seed")}};
                        },
                        [&] {
                          auto r = ics::make_collapse(collapse);
                          const auto& d = r.diagnostics;
                          char buf[1024];
                          std::snprintf(buf, sizeof buf,
                                        "collapse: N_gas = %zu, N_dm = %zu, R = %.4g h^-1 kpc, m_gas = %.4g, m_dm = %.4g "
                                        "(1e10 h^-1 Msun), lambda = %.5f, u M/|W| = %.5f, U/|W| = %.5f, T = %.4g K, "
                                        "free-fall time = %.4g (%.4g h^-1 Gyr)",
                                        d.n_gas, d.n_dm, d.radius, d.m_gas, d.m_dm, d.lambda, d.thermal_ratio,
                                        d.gas_thermal_over_binding, d.temperature, d.free_fall_time, d.free_fall_time_gyr);
                          report = buf;
                          return r.particles;
                        }};
  models["milkyway"] = {
      "equilibrium Milky-Way galaxy of Scannapieco et al. 2006 section 4 (halo, disc, gas disc, bulge, hot halo; SDH05)",
      [&] {
        auto& m = milkyway;
        auto choice = [](auto& target, const std::string& name, const std::string& a, auto va, const std::string& b,
                         auto vb, const std::string& help) {
          return Option{[&target, name, a, b, va, vb](const std::string& v) {
                          if (v == a) target = va;
                          else if (v == b) target = vb;
                          else throw Error("'" + v + "' is not one of " + a + ", " + b);
                        },
                        help, target == va ? a : b};
        };
        return Options{
            {"halo-mass", num(m.halo_mass, "dark halo mass, h^-1 Msun (Hernquist: total; NFW: inside r200)")},
            {"disc-mass", num(m.disc_mass, "disc mass (stars + gas), h^-1 Msun")},
            {"gas-fraction", num(m.gas_fraction, "gas share of the disc mass")},
            {"bulge-mass", num(m.bulge_mass, "bulge mass, h^-1 Msun")},
            {"hot-halo-mass", num(m.hot_halo_mass, "hot gas halo mass inside r200, h^-1 Msun")},
            {"concentration", num(m.concentration, "NFW concentration c = r200/r_s (Hernquist halo matched to it)")},
            {"disc-scale-length", num(m.disc_scale_length, "R_d, h^-1 kpc")},
            {"disc-scale-height", num(m.disc_scale_height, "z0 of sech^2(z/z0), h^-1 kpc")},
            {"bulge-scale", num(m.bulge_scale, "bulge scale (exponential b or Hernquist a), h^-1 kpc")},
            {"gas-temperature", num(m.gas_temperature, "gas disc temperature, K")},
            {"halo", choice(m.halo, "halo", "hernquist", ics::HaloProfile::hernquist, "nfw", ics::HaloProfile::nfw,
                            "halo profile: hernquist or nfw (truncated at r200)")},
            {"bulge", choice(m.bulge, "bulge", "exponential", ics::BulgeProfile::exponential, "hernquist",
                             ics::BulgeProfile::hernquist, "bulge profile: exponential or hernquist")},
            {"bulge-jeans", choice(m.bulge_jeans, "bulge-jeans", "axisymmetric", ics::BulgeJeans::axisymmetric,
                                   "spherical", ics::BulgeJeans::spherical,
                                   "bulge moments: axisymmetric (sigma_R = sigma_z, as the halo) or spherical (isotropic, monopole)")},
            {"halo-rmax", num(m.halo_rmax, "halo/bulge particles drawn inside this many r200 (also the grid's edge)")},
            {"n-halo", num(m.n_halo, "halo particles")},
            {"n-disc", num(m.n_disc, "disc star particles")},
            {"n-gas", num(m.n_gas, "gas disc particles")},
            {"n-bulge", num(m.n_bulge, "bulge particles")},
            {"n-hot", num(m.n_hot, "hot halo gas particles")},
            {"scale-particles", num(m.scale_particles, "multiplies every particle number")},
            {"grid", num(m.grid_cells, "nodes per axis of the (R, z) potential grid")},
            {"velocity-scale", num(m.velocity_scale, "multiplies every velocity (1: equilibrium; e.g. 0.7: out of equilibrium, for tests)")},
            {"seed", num(m.seed, "random seed")}};
      },
      [&] {
        auto r = ics::make_milkyway(milkyway);
        report = r.diagnostics.report;
        return r.particles;
      }};
  auto sphere_opts = [&] {
    return Options{{"n", num(sphere.n, "particles")},
                   {"mass", num(sphere.mass, "model mass M (internal units)")},
                   {"scale", num(sphere.scale, "scale radius a (internal units)")},
                   {"rmax", num(sphere.rmax, "truncation radius (0: default)")},
                   {"type", num(sphere.type, "GADGET particle type")},
                   {"seed", num(sphere.seed, "random seed")}};
  };
  auto sphere_report = [&](const char* name, const ics::SphereResult& r) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s: N = %zu, m = %.4g, M(<rmax) = %.4g, rmax = %.4g, 2K/|W| = %.4f, r_half = %.4g", name,
                  r.diagnostics.n, r.diagnostics.particle_mass, r.diagnostics.realised_mass, r.diagnostics.rmax,
                  r.diagnostics.virial_ratio, r.diagnostics.half_mass_radius);
    report = buf;
  };
  models["plummer"] = {"equilibrium isotropic Plummer sphere", sphere_opts, [&] {
                         auto r = ics::make_plummer(sphere);
                         sphere_report("plummer", r);
                         return r.particles;
                       }};
  models["hernquist"] = {"equilibrium isotropic Hernquist halo", sphere_opts, [&] {
                           auto r = ics::make_hernquist(sphere);
                           sphere_report("hernquist", r);
                           return r.particles;
                         }};
  models["lattice"] = {"uniform periodic gas at rest",
                       [&] {
                         return Options{{"n-per-side", num(lattice.n_per_side, "cells per side")},
                                        {"box", num(lattice.box, "box side")},
                                        {"density", num(lattice.density, "density")},
                                        {"pressure", num(lattice.pressure, "pressure")},
                                        {"lattice", lattice_kind(lattice.kind)},
                                        {"jitter", num(lattice.jitter, "jitter in cells")},
                                        {"seed", num(lattice.seed, "random seed")}};
                       },
                       [&] { return ics::make_lattice(lattice); }};
  models["sod"] = {"3D periodic Sod shock tube",
                   [&] {
                     return Options{{"cells-left", num(sod.cells_left, "lattice cells along x in the dense half")},
                                    {"lattice", lattice_kind(sod.kind)}};
                   },
                   [&] { return ics::make_sod(sod); }};
  models["sedov"] = {"Sedov-Taylor blast in a periodic box",
                     [&] {
                       return Options{{"n-per-side", num(sedov.n_per_side, "cells per side")},
                                      {"energy", num(sedov.energy, "blast energy")},
                                      {"lattice", lattice_kind(sedov.kind)}};
                     },
                     [&] {
                       auto r = ics::make_sedov(sedov);
                       report = "sedov: injected energy " + std::to_string(r.injected_energy) + " into " +
                                std::to_string(r.n_injected) + " particles";
                       return r.particles;
                     }};
  models["noh"] = {"Noh implosion (cold gas falling onto the centre)",
                   [&] { return Options{{"cells-per-radius", num(noh.cells_per_radius, "lattice cells per radius")}}; },
                   [&] { return ics::make_noh(noh); }};
  models["gresho"] = {"Gresho-Chan vortex",
                      [&] {
                        return Options{{"n-per-side", num(gresho.n_per_side, "cells per side")},
                                       {"lattice", lattice_kind(gresho.kind)}};
                      },
                      [&] { return ics::make_gresho(gresho); }};
  models["glass"] = {"uniform periodic gas at rest on a relaxed glass (random start, damped SPH relaxation)",
                     [&] {
                       return Options{{"n", num(glass.n, "particles in the relaxed cube")},
                                      {"box", num(glass.box, "side of the relaxed cube")},
                                      {"density", num(glass.density, "density")},
                                      {"pressure", num(glass.pressure, "pressure")},
                                      {"num-ngb", num(glass.num_ngb, "kernel neighbours during relaxation")},
                                      {"target-rms", num(glass.target_rms, "stop at this rms density noise")},
                                      {"max-iterations", num(glass.max_iterations, "relaxation step limit")},
                                      {"tile", num(glass.tile, "copies per side of the relaxed cube")},
                                      {"seed", num(glass.seed, "random seed")}};
                     },
                     [&] {
                       auto r = ics::make_glass(glass);
                       if (!r.converged) report = "glass: WARNING: rms density noise above --target-rms";
                       return r.particles;
                     }};
  models["evrard"] = {"Evrard collapse (adiabatic gas sphere, G = M = R = 1 units)",
                      [&] {
                        return Options{{"n", num(evrard.n, "particles (approx.)")},
                                       {"seed", num(evrard.seed, "random seed")}};
                      },
                      [&] { return ics::make_evrard(evrard); }};

  try {
    if (argc < 2 || std::string(argv[1]) == "--help") {
      usage(models);
      return argc < 2 ? 2 : 0;
    }
    auto it = models.find(argv[1]);
    if (it == models.end()) throw Error("unknown model '" + std::string(argv[1]) + "' (mpsph-ic --help lists them)");
    Options opts = it->second.options();
    std::string output;
    Units units;
    // The paper's model (S06 collapse) is in h-scaled units with h = 0.7; the
    // test problems are unit-free (h = 1). The IC file records it as
    // HubbleParam and stores h-free values (snapshot-format.md sections 6, 9).
    units.hubble = it->first == "collapse" || it->first == "milkyway" ? 0.7 : 1.0;
    opts["output"] = {[&](const std::string& v) { output = v; }, "output HDF5 file (required)", ""};
    opts["unit-length"] = num(units.length_cm, "UnitLength_in_cm written to /Units");
    opts["unit-mass"] = num(units.mass_g, "UnitMass_in_g written to /Units");
    opts["unit-velocity"] = num(units.velocity_cm_s, "UnitVelocity_in_cm_per_s written to /Units");
    opts["hubble"] = num(units.hubble, "h of the model's h-scaled units (collapse, milkyway: h^-1 kpc, 1e10 h^-1 Msun), written as HubbleParam");
    for (int k = 2; k < argc; ++k) {
      std::string a = argv[k];
      if (a == "--help") {
        std::printf("mpsph-ic %s: %s\noptions:\n", argv[1], it->second.help.c_str());
        for (const auto& [name, o] : opts) std::printf("  --%-18s %s (default %s)\n", name.c_str(), o.help.c_str(), o.def.c_str());
        return 0;
      }
      if (a.rfind("--", 0) != 0 || k + 1 >= argc) throw Error("expected '--option value', got '" + a + "'");
      auto o = opts.find(a.substr(2));
      if (o == opts.end()) throw Error(a + ": not an option of model " + it->first + " (see mpsph-ic " + it->first + " --help)");
      try {
        o->second.set(argv[++k]);
      } catch (const Error& e) {
        throw Error(a + ": " + e.what());
      }
    }
    if (output.empty()) throw Error("--output FILE is required");
    if (!(units.hubble > 0)) throw Error("--hubble must be > 0");
    const ics::ICParticles ic = it->second.make();
    ics::write_ic(output, ic, units);
    std::size_t n = 0;
    for (const auto& t : ic.types) n += t.size();
    if (!report.empty()) std::printf("%s\n", report.c_str());
    std::printf("wrote %zu particles to %s%s%s\n", n, output.c_str(), ic.description.empty() ? "" : ": ",
                ic.description.c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "mpsph-ic: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
