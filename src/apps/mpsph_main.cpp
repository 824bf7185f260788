// mpsph: run a scene from a parameter file, or check one without running.

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>
#include <string>

#include "mpsph/core/comm.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/log.hpp"
#include "mpsph/core/version.hpp"
#include "mpsph/sim/parameter_table.hpp"
#include "mpsph/sim/simulation.hpp"

namespace {

const char* kUsage =
    "usage: mpsph run [--overwrite] PARAMFILE    run the scene the parameter file describes\n"
    "       mpsph run --restart PARAMFILE        continue the run from its newest checkpoint (OutputDir/restart/)\n"
    "       mpsph check [--overwrite] PARAMFILE  run every check the run would (parameters, ICs, OutputDir), run nothing\n"
    "         --overwrite: replace the outputs of an earlier run in OutputDir (otherwise such a folder is refused)\n"
    "       mpsph params [--markdown] list every parameter with type, default and meaning\n"
    "       mpsph --version | --help\n"
    "Parallel runs: mpirun -np N mpsph run PARAMFILE\n"
    "Exit status: 0 done; 1 the input or the run failed (the message names file, key or particle);\n"
    "  2 command line or parameter file; 3 internal error (a bug); 4 out of memory.\n";

int run(int argc, char** argv, const mpsph::Comm& comm) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    if (comm.root()) std::fputs(kUsage, stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd == "--version") {
    if (comm.root()) std::printf("mpsph %s (%s, %s)\n", mpsph::version().c_str(), mpsph::git_commit().c_str(), mpsph::git_date().c_str());
    return 0;
  }
  if (cmd == "params") {
    const bool md = argc > 2 && !std::strcmp(argv[2], "--markdown");
    if (comm.root()) {
      if (md) std::fputs(mpsph::sim::parameter_registry().markdown().c_str(), stdout);
      else
        for (const auto& s : mpsph::sim::parameter_registry().specs())
          std::printf("%-28s %-10s %s\n", s.name.c_str(), s.default_value ? s.default_value->c_str() : "(required)", s.help.c_str());
    }
    return 0;
  }
  const bool overwrite = argc == 4 && !std::strcmp(argv[2], "--overwrite");
  const bool restart = cmd == "run" && argc == 4 && !std::strcmp(argv[2], "--restart");
  if ((cmd == "run" || cmd == "check") && (argc == 3 || overwrite || restart)) {
    const char* file = argv[argc - 1];
    // Every rank parses the same file and finds the same problems: say them once.
    std::optional<mpsph::ParameterSet> parsed;
    try {
      parsed = mpsph::ParameterSet::parse_file(file, mpsph::sim::parameter_registry());
    } catch (const mpsph::Error& e) {
      if (comm.root()) mpsph::log::rank_error(-1, e.what());
      return 2;
    }
    const mpsph::ParameterSet& params = *parsed;
    mpsph::sim::RunOptions options;
    options.overwrite = overwrite;
    options.resume = restart;
    mpsph::sim::Simulation sim(params, comm, mpsph::sim::standard_modules(), options);
    if (cmd == "check") {
      mpsph::log::info("mpsph check: " + std::string(file) + ", its initial conditions and its output folder are valid.");
      mpsph::log::info(sim.summary());
      for (const std::string& w : sim.warnings()) mpsph::log::warn(w);
      return 0;
    }
    sim.run();
    return 0;
  }
  if (comm.root()) std::fprintf(stderr, "mpsph: unknown command line\n%s", kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  mpsph::MpiEnvironment mpi(argc, argv);
  mpsph::Comm comm;
  mpsph::log::set_rank(comm.rank());
  int code = 0;
  try {
    code = run(argc, argv, comm);
  } catch (const mpsph::Error& e) {
    mpsph::log::rank_error(comm.size() > 1 ? comm.rank() : -1, e.what());
    code = 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // (the checks should have caught it: a folder that changed under the run, a full disk)
    mpsph::log::rank_error(comm.size() > 1 ? comm.rank() : -1, e.path1().string() + ": " + e.code().message());
    code = 1;
  } catch (const std::bad_alloc&) {
    mpsph::log::rank_error(comm.size() > 1 ? comm.rank() : -1,
                           "out of memory: the run needs more than this machine (or rank) has; use more ranks or fewer particles");
    code = 4;
  } catch (const std::exception& e) {
    mpsph::log::rank_error(comm.size() > 1 ? comm.rank() : -1,
                           std::string("internal error (a bug, please report it): ") + e.what());
    code = 3;
  } catch (...) {
    mpsph::log::rank_error(comm.size() > 1 ? comm.rank() : -1, "internal error (a bug, please report it): unknown exception");
    code = 3;
  }
  // An error on one rank must not leave the others waiting in a collective.
  // (Code 2, usage and parameter-file errors, is reached by every rank alike.)
  if (code != 0 && code != 2 && comm.size() > 1) comm.abort(code);
  return code;
}
