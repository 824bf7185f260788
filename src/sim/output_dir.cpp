#include "mpsph/sim/output_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "mpsph/core/error.hpp"

namespace mpsph::sim {

namespace fs = std::filesystem;

namespace {

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// Splits "name.tmp.PID" into ("name", PID); pid 0 if `name` is no temporary.
std::pair<std::string, long> split_temp(const std::string& name) {
  const auto k = name.rfind(".tmp.");
  if (k == std::string::npos || !all_digits(std::string_view(name).substr(k + 5))) return {name, 0};
  return {name.substr(0, k), std::stol(name.substr(k + 5))};
}

// "<base>_NNN.hdf5" or "crash_stepN[_rankR].hdf5", optionally ".bak", or
// the folder "snapdir_NNN" of a multi-file snapshot.
bool is_snapshot_name(std::string_view n, const std::string& base) {
  if (starts_with(n, "snapdir_")) return all_digits(n.substr(8));
  if (n.size() > 4 && n.substr(n.size() - 4) == ".bak") n.remove_suffix(4);
  if (n.size() <= 5 || n.substr(n.size() - 5) != ".hdf5") return false;
  n.remove_suffix(5);
  if (starts_with(n, base + "_")) return all_digits(n.substr(base.size() + 1));
  if (!starts_with(n, "crash_step")) return false;
  n.remove_prefix(10);
  const auto r = n.find("_rank");
  if (r == std::string_view::npos) return all_digits(n);
  return all_digits(n.substr(0, r)) && all_digits(n.substr(r + 5));
}

// A temporary whose writer no longer runs (kill -9, node failure): garbage.
bool is_stale_temp(const RunFiles& files, const std::string& name) {
  const auto [final_name, pid] = split_temp(name);
  if (pid <= 0 || !files.is_output(final_name)) return false;
  return ::kill(pid_t(pid), 0) != 0 && errno == ESRCH;
}

// The nearest folder that exists on the way to `dir`.
fs::path existing_ancestor(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  while (!fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  return p;
}

// Creating and removing a file is the only test that also holds for root,
// read-only mounts and /proc (access(2) says yes to root on all of them).
void require_writable(const fs::path& folder, const std::string& key_where, const fs::path& dir) {
  const fs::path probe = folder / (".mpsph-write-test." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0600);
  if (fd < 0) {
    const std::string why = std::strerror(errno);
    std::error_code ec;
    if (fs::exists(dir, ec)) throw Error(key_where + ": cannot write into '" + dir.string() + "': " + why);
    throw Error(key_where + ": cannot create '" + dir.string() + "' in '" + folder.string() + "': " + why);
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

std::string same_path_text(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p).lexically_normal().string() : c.string();
}

}  // namespace

bool RunFiles::is_output(const std::string& name) const {
  if (std::find(logs.begin(), logs.end(), name) != logs.end()) return true;
  const auto [final_name, pid] = split_temp(name);
  return is_snapshot_name(final_name, snapshot_base);
}

void check_output_dir(const RunFiles& files, const fs::path& ic, bool overwrite, const std::string& key_where) {
  const fs::path& dir = files.dir;
  std::error_code ec;
  // The ICs are never written over, --overwrite or not.
  if (same_path_text(ic.parent_path().empty() ? "." : ic.parent_path()) == same_path_text(dir) &&
      files.is_output(ic.filename().string()))
    throw Error(key_where + ": the initial conditions " + ic.string() + " lie in OutputDir under a name this run "
                "writes; rename or move them (or change OutputDir or SnapshotFileBase)");
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw Error(key_where + ": '" + dir.string() + "' exists and is not a folder");
  const fs::path base = existing_ancestor(dir);
  if (!fs::is_directory(base, ec))
    throw Error(key_where + ": cannot create '" + dir.string() + "': '" + base.string() + "' is not a folder");
  require_writable(base, key_where, dir);
  if (!fs::exists(st)) return;

  std::vector<std::string> found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (files.is_output(name) && !is_stale_temp(files, name)) found.push_back(name);
  }
  if (ec) throw Error(key_where + ": cannot list '" + dir.string() + "': " + ec.message());
  if (found.empty() || overwrite) return;
  std::sort(found.begin(), found.end());
  std::string list;
  for (std::size_t k = 0; k < std::min<std::size_t>(found.size(), 3); ++k) list += (k ? ", " : "") + found[k];
  if (found.size() > 3) list += ", ... (" + std::to_string(found.size()) + " files)";
  throw Error(key_where + ": '" + dir.string() + "' holds another run's outputs (" + list +
              "); choose another OutputDir, move them away, or run with --overwrite to replace them");
}

std::vector<std::string> prepare_output_dir(const RunFiles& files, bool overwrite) {
  std::error_code ec;
  fs::create_directories(files.dir, ec);
  if (ec) throw Error(files.dir.string() + ": cannot create the output folder: " + ec.message());
  std::vector<std::string> removed;
  for (const fs::directory_entry& e : fs::directory_iterator(files.dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_stale_temp(files, name) || (overwrite && files.is_output(name))) {
      std::error_code rm;
      fs::remove_all(e.path(), rm);  // (restart/ is a folder)
      if (rm) throw Error(e.path().string() + ": cannot remove: " + rm.message());
      removed.push_back(name);
    }
  }
  std::sort(removed.begin(), removed.end());
  return removed;
}

}  // namespace mpsph::sim
