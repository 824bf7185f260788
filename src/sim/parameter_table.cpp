#include "mpsph/sim/parameter_table.hpp"

#include <string>

namespace mpsph::sim {

namespace {
constexpr double kInf = 1e300;
using param::choice;
using param::dbl;
using param::flag;
using param::integer;
using param::text;
}  // namespace

void declare_simulation_parameters(ParameterRegistry& r) {
  using P = ParamType;
  // --- files and outputs
  r.add(text("InitCondFile", P::Path, std::nullopt, "initial conditions (HDF5, or GADGET-2 binary format 1)", "files"));
  r.add(text("OutputDir", P::Path, std::nullopt, "folder for snapshots and logs (created if missing; one holding another run's outputs is refused unless mpsph run --overwrite, docs/running.md)", "files"));
  r.add(text("SnapshotFileBase", P::String, std::string("snapshot"), "snapshot file name prefix (no '.')", "files"));
  r.add(integer("NumFilesPerSnapshot", "1", 1, 1e6, "files per snapshot; k > 1 writes OutputDir/snapdir_NNN/<base>_NNN.<i>.hdf5 (i < k), each file the particles of whole ranks, so k may not exceed the rank count", "files"));
  r.add(flag("OutputListOn", "0", "take snapshot times from OutputListFilename instead of a fixed interval", "files"));
  r.add(text("OutputListFilename", P::Path, std::string(""), "file with one output time per line", "files"));
  r.add(dbl("TimeOfFirstSnapshot", std::string("0"), 0, kInf, "code time", "time of the first snapshot", "files"));
  r.add(dbl("TimeBetSnapshot", std::string("0"), 0, kInf, "code time", "interval between snapshots (0: only first and last; at most 10000 snapshot times)", "files"));
  r.add(integer("ProgressEvery", "0", 0, 1e9, "print a progress line every this many steps (0: every ProgressInterval seconds)", "files"));
  r.add(dbl("ProgressInterval", std::string("10"), 0, kInf, "s", "wall seconds between progress lines when ProgressEvery is 0", "files"));
  r.add(dbl("TimeBetStatistics", std::string("0"), 0, kInf, "code time", "interval of energy.txt lines (0: at snapshots only; at most 10000 statistics times)", "files"));
  // --- checkpoints and run control (docs/restarts.md)
  r.add(text("RestartFile", P::String, std::string("restart"), "checkpoint file name prefix, in OutputDir/restart/", "restart"));
  r.add(dbl("CpuTimeBetRestartFile", std::string("3600"), 0, kInf, "s", "wall seconds between checkpoints (0: none on a timer)", "restart"));
  r.add(dbl("TimeLimitCPU", std::string("0"), 0, kInf, "s", "wall-time limit of the job: checkpoint and stop before it (0: none)", "restart"));
  r.add(flag("ResubmitOn", "0", "after stopping at TimeLimitCPU, run ResubmitCommand", "restart"));
  r.add(text("ResubmitCommand", P::String, std::string(""), "script that resubmits the job (one word, e.g. ./resubmit.sh holding: sbatch job.sh)", "restart"));
  // --- time integration
  r.add(dbl("TimeBegin", std::string("0"), 0, kInf, "code time", "start time", "time"));
  r.add(dbl("TimeMax", std::nullopt, 0, kInf, "code time", "end time", "time"));
  r.add(dbl("MaxSizeTimestep", std::string("0.01"), 1e-300, kInf, "code time", "largest allowed timestep", "time"));
  r.add(dbl("MinSizeTimestep", std::string("0"), 0, kInf, "code time", "smallest allowed timestep; a particle needing less stops the run", "time"));
  r.add(dbl("ErrTolIntAccuracy", std::string("0.025"), 1e-6, 1, "", "eta in dt = sqrt(2 eta eps / |a|)", "time"));
  r.add(dbl("CourantFac", std::string("0.15"), 1e-4, 1, "", "Courant factor of the hydro timestep", "time"));
  r.add(flag("TimestepLimiter", "1", "Saitoh & Makino limiter: no particle's step more than 4x its neighbours'", "time"));
  r.add(integer("MaxSteps", "0", 0, 1e12, "stop after this many steps, with a final snapshot (0: no limit)", "time"));
  // --- units and cosmology
  r.add(dbl("UnitLength_in_cm", std::string("3.085678e21"), 1e-300, kInf, "cm", "internal length unit", "units"));
  r.add(dbl("UnitMass_in_g", std::string("1.989e43"), 1e-300, kInf, "g", "internal mass unit", "units"));
  r.add(dbl("UnitVelocity_in_cm_per_s", std::string("1e5"), 1e-300, kInf, "cm/s", "internal velocity unit", "units"));
  r.add(dbl("HubbleParam", std::string("1"), 1e-3, 10, "", "h of the h-scaled internal units (used for cgs conversions)", "units"));
  r.add(flag("ComovingIntegrationOn", "0", "comoving integration (not supported yet: must be 0)", "units"));
  r.add(dbl("Omega0", std::string("0"), 0, 0, "", "matter density (0 in non-comoving runs)", "units"));
  r.add(dbl("OmegaLambda", std::string("0"), 0, 0, "", "vacuum energy density (0 in non-comoving runs)", "units"));
  r.add(dbl("OmegaBaryon", std::string("0"), 0, 0, "", "baryon density (0 in non-comoving runs)", "units"));
  r.add(dbl("BoxSize", std::string("0"), 0, kInf, "code length", "periodic box side (0: isolated)", "units"));
  // --- gravity
  // --- domain decomposition (multi-rank runs)
  r.add(dbl("DomainImbalanceTolerance", std::string("0.1"), 0, 100, "",
            "re-decompose when the busiest rank's measured cost exceeds the mean by this fraction", "domain"));
  r.add(integer("TopLeavesPerRank", "16", 1, 4096, "top-level tree leaves per rank in the decomposition (finer: better balance, more bookkeeping)", "domain"));
  r.add(flag("GravityOn", "1", "self-gravity (periodic boxes need 0 until the PM force exists)", "gravity"));
  r.add(dbl("ErrTolForceAcc", std::string("0.005"), 1e-8, 10, "", "relative opening criterion alpha_F", "gravity"));
  r.add(dbl("ErrTolTheta", std::string("0.5"), 1e-3, 2, "", "geometric opening angle (first force computation)", "gravity"));
  r.add(choice("TypeOfOpeningCriterion", "relative", {"geometric", "relative"}, "tree opening criterion after the first step", "gravity"));
  r.add(flag("TreeQuadrupole", "0", "use quadrupole moments of tree nodes", "gravity"));
  r.add(dbl("TreeDomainUpdateFrequency", std::string("0.1"), 0, kInf, "",
            "rebuild the trees when the active particles summed since the last build exceed this fraction of N; "
            "otherwise refit them (0: rebuild every step)", "gravity"));
  for (int c = 0; c < 6; ++c) {
    // GADGET-4 names: pynbody builds eps from them (snapshot-format.md section 4).
    static const char* comoving[6] = {"SofteningComovingClass0", "SofteningComovingClass1", "SofteningComovingClass2",
                                      "SofteningComovingClass3", "SofteningComovingClass4", "SofteningComovingClass5"};
    static const char* maxphys[6] = {"SofteningMaxPhysClass0", "SofteningMaxPhysClass1", "SofteningMaxPhysClass2",
                                     "SofteningMaxPhysClass3", "SofteningMaxPhysClass4", "SofteningMaxPhysClass5"};
    static const char* cls[6] = {"SofteningClassOfPartType0", "SofteningClassOfPartType1", "SofteningClassOfPartType2",
                                 "SofteningClassOfPartType3", "SofteningClassOfPartType4", "SofteningClassOfPartType5"};
    r.add(dbl(comoving[c], std::string("0"), 0, kInf, "code length",
              "Plummer-equivalent softening of class c (0: class unused)", "gravity"));
    r.add(dbl(maxphys[c], std::string("0"), 0, kInf, "code length",
              "largest physical softening of class c (non-comoving runs: set equal to the comoving value)", "gravity"));
    r.add(integer(cls[c], std::to_string(c), 0, 5, "softening class of particle type t", "gravity"));
  }
  // --- SPH
  r.add(dbl("DesNumNgb", std::string("32"), 4, 1024, "", "neighbour number (mass in the kernel / mean particle mass)", "sph"));
  r.add(dbl("MaxNumNgbDeviation", std::string("2"), 0.01, 100, "", "accepted deviation from DesNumNgb", "sph"));
  r.add(dbl("ArtBulkViscConst", std::string("0.8"), 0, 10, "", "artificial viscosity alpha", "sph"));
  r.add(dbl("MinGasHsmlFractional", std::string("0"), 0, 10, "", "smallest SPH support as a fraction of the gas softening", "sph"));
  r.add(dbl("InitGasTemp", std::string("0"), 0, kInf, "K", "if > 0, initial gas temperature overriding the ICs", "sph"));
  // --- multiphase decoupling (S06 section 2.1.1, physics.md section 4)
  r.add(flag("DecouplingOn", "0", "multiphase decoupling: a gas particle ignores neighbours with entropy below its own / DecouplingAlpha unless the pair is in a shock", "multiphase"));
  r.add(dbl("DecouplingAlpha", std::string("50"), 1, kInf, "", "entropy ratio alpha above which neighbours are decoupled (A_i > alpha A_j)", "multiphase"));
  r.add(choice("DecouplingShockTest", "abs", {"abs", "literal"}, "shock test keeping pairs coupled: abs = decouple only if the approach speed abs(w_ij) < c_ij; literal = mu_ij < c_ij as printed (always true for approaching pairs)", "multiphase"));
}

}  // namespace mpsph::sim
