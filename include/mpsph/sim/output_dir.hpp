#pragma once
// The output folder rule (docs/parameters.md, "The output folder"): a run
// writes only into a folder that holds no other run's outputs, unless told
// to replace them (--overwrite), and never over its own initial conditions.
// The checks change nothing, so that `mpsph check` runs them too; the run
// then prepares the folder at start-up.

#include <filesystem>
#include <string>
#include <vector>

namespace mpsph::sim {

// The files a run writes into its OutputDir.
struct RunFiles {
  std::filesystem::path dir;
  std::string snapshot_base;          // SnapshotFileBase: <base>_NNN.hdf5
  std::vector<std::string> logs;      // info.txt, energy.txt, ..., restart/ (fixed names)
  // True for a name this run could write (a snapshot, its .bak or .tmp.PID,
  // a crash snapshot, a log).
  bool is_output(const std::string& name) const;
};

// Throws mpsph::Error, naming `key_where` (the OutputDir parameter), if the
// folder cannot take the run: it is a file, it cannot be created or written,
// it holds another run's outputs and `overwrite` is false, or `ic` lies in
// it under a name the run writes (whatever `overwrite` says).
void check_output_dir(const RunFiles& files, const std::filesystem::path& ic, bool overwrite,
                      const std::string& key_where);

// At start-up, after check_output_dir passed: creates the folder, removes
// the temporaries of killed writes (`*.tmp.PID` of processes that no longer
// run) and, with `overwrite`, the previous run's outputs. Returns the names
// removed, for the log.
std::vector<std::string> prepare_output_dir(const RunFiles& files, bool overwrite);

}  // namespace mpsph::sim
