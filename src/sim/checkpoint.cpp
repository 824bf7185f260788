// Checkpoints and run control (docs/restarts.md): what a run needs to go on
// bit for bit, when it is written, and how a run resumes from it.
//
// A checkpoint is taken between two steps, where every particle's step is
// open and the state is complete: the particle store (every column of every
// module: positions, velocities, A, the mid-step A and dA/dt, bins and step
// beginnings, predicted velocities, reservoirs, SNIa times, ...), both trees
// exactly as built and refitted, the domain decomposition, the timeline and
// its segments, the cumulative energies and counters, every module's running
// totals, and how long each log was. Trees are saved rather than rebuilt so
// that a resumed run walks the same nodes as the uninterrupted one.
//
// Files: OutputDir/restart/<RestartFile>.<generation>.<rank>, then
// <RestartFile>.latest names the generation once every rank's file is
// complete; the previous generation is deleted only after that, so a kill at
// any moment leaves one complete checkpoint.

#include <algorithm>
#include <cstdlib>
#include <set>
#include <sstream>

#include "mpsph/core/archive.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/core/log.hpp"
#include "mpsph/core/version.hpp"
#include "mpsph/sim/output_dir.hpp"
#include "mpsph/sim/simulation.hpp"

namespace mpsph::sim {

namespace {

// Parameters a resumed run may change; any other difference is an error.
const std::set<std::string> kMayChangeOnResume = {
    "TimeMax",          "MaxSteps",           "TimeLimitCPU",      "CpuTimeBetRestartFile", "ResubmitOn",
    "ResubmitCommand",  "ProgressEvery",      "TimeBetSnapshot",   "TimeOfFirstSnapshot",   "OutputListOn",
    "OutputListFilename", "TimeBetStatistics", "SnapshotFileBase", "NumFilesPerSnapshot",
};

std::string parameter_text(const ParameterSet& p) {
  std::string s;
  for (const auto& [k, v] : p.values()) s += k + " " + v + "\n";
  return s;
}

std::map<std::string, std::string> parse_parameter_text(const std::string& text) {
  std::map<std::string, std::string> m;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto sp = line.find(' ');
    m[line.substr(0, sp)] = sp == std::string::npos ? "" : line.substr(sp + 1);
  }
  return m;
}

}  // namespace

const std::vector<std::string>& Simulation::resumable_parameters() {
  static const std::vector<std::string> v(kMayChangeOnResume.begin(), kMayChangeOnResume.end());
  return v;
}

std::filesystem::path Simulation::checkpoint_dir() const { return out_dir_ / "restart"; }

std::string Simulation::latest_name() const { return params_.get_string("RestartFile") + ".latest"; }

std::vector<std::pair<std::string, LogFile*>> Simulation::logs() {
  std::vector<std::pair<std::string, LogFile*>> v = {
      {"info.txt", &info_log_}, {"energy.txt", &energy_log_}, {"timings.txt", &timings_log_}};
  if (distributed_) v.emplace_back("domain.txt", &domain_log_);
  for (StepLog& l : step_logs_) v.emplace_back(l.file, &l.log);
  return v;
}

std::filesystem::path Simulation::checkpoint_file(std::uint64_t generation, int rank) const {
  return checkpoint_dir() /
         (params_.get_string("RestartFile") + "." + std::to_string(generation) + "." + std::to_string(rank));
}

void Simulation::write_checkpoint(const std::string& why) {
  const double t0 = wall_seconds();
  const auto dir = checkpoint_dir();
  if (comm_.root()) std::filesystem::create_directories(dir);
  comm_.barrier();
  const std::uint64_t generation = checkpoint_generation_ + 1;

  ArchiveWriter a;
  a.put_string("run/commit", git_commit());
  a.put("run/ranks", comm_.size());
  a.put_string("run/parameters", parameter_text(params_));
  each_state(*this, ArchiveSave{a, "sim/"});
  a.put("sim/run_wall", run_wall());
  a.put_vector("sim/timer_totals", timers_.total());
  a.put_vector("sim/sync_times", sync_times_);
  a.put_vector("sim/is_snapshot_time", is_snapshot_time_);
  store_.save(a, "store/");
  if (trees_built_) {
    if (gravity_on_) tree_.save(a, "tree/gravity/");
    if (hydro_on_) gas_tree_.save(a, "tree/gas/");
  }
  if (distributed_) decomp_.save(a, "domain/");
  for (const auto& m : modules_) m->save_state(a, "module/" + m->name() + "/");
  for (const auto& [file, log] : logs()) a.put("log/" + file, log->bytes());
  const auto path = checkpoint_file(generation, comm_.rank());
  a.commit(path);

  comm_.barrier();  // every rank's file is complete: now it may become the latest
  if (comm_.root()) {
    ArchiveWriter latest;
    latest.put("generation", generation);
    latest.put("ranks", comm_.size());
    latest.put("step", steps_);
    latest.put("time", time());
    latest.commit(dir / latest_name());
    // Older generations (and any left by a run killed before its pointer
    // moved) are no longer needed.
    const std::string keep = checkpoint_file(generation, 0).filename().string();
    const std::string prefix = params_.get_string("RestartFile") + ".";
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string f = e.path().filename().string();
      const bool ours = f.rfind(prefix, 0) == 0 && f != latest_name() && f.rfind(keep.substr(0, keep.rfind('.') + 1), 0) != 0;
      if (ours) std::filesystem::remove(e.path());
    }
  }
  comm_.barrier();
  checkpoint_generation_ = generation;
  last_checkpoint_wall_ = wall_seconds();
  checkpoint_seconds_ = last_checkpoint_wall_ - t0;
  const double mb = comm_.sum(double(a.bytes())) / 1048576.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, " (%s; step %llu, t = %.6g, run wall %.1f s; %.1f MB, %.2f s)", why.c_str(),
                static_cast<unsigned long long>(steps_), time(), run_wall(), mb, checkpoint_seconds_);
  log::info("checkpoint " + path.filename().string() + (comm_.size() > 1 ? " and the other ranks'" : "") + buf);
}

void Simulation::resume() {
  const double t_read = wall_seconds();
  const auto dir = checkpoint_dir();
  const auto latest_path = dir / latest_name();
  if (!std::filesystem::exists(latest_path))
    throw Error(params_.source() + ": --restart: no checkpoint in " + dir.string() + " (" +
                latest_path.filename().string() + " is missing)");
  const ArchiveReader latest(latest_path);
  const auto generation = latest.get<std::uint64_t>("generation");
  if (const int ranks = latest.get<int>("ranks"); ranks != comm_.size())
    throw latest.error("written by " + std::to_string(ranks) + " ranks; resume it with mpirun -np " +
                       std::to_string(ranks) + " (a checkpoint holds each rank's own particles)");
  const ArchiveReader a(checkpoint_file(generation, comm_.rank()));
  if (const std::string c = a.get_string("run/commit"); c != git_commit())
    throw a.error("written by mpsph " + c + ", this is " + git_commit() +
                  "; a checkpoint continues only with the build that wrote it");
  check_resumed_parameters(a);

  each_state(*this, ArchiveLoad{a, "sim/"});
  // Cost counters go on too: the finished line and timings.txt's totals are
  // the whole run's (the wall time of steps redone after the checkpoint is lost).
  wall_before_resume_ = a.get<double>("sim/run_wall");
  timers_.restore_totals(a.get_vector<double>("sim/timer_totals"));
  // Segments up to the current one stay as they were (the current step's
  // ticks refer to it); later ones follow the parameters given now.
  auto times = a.get_vector<double>("sim/sync_times");
  auto snap = a.get_vector<char>("sim/is_snapshot_time");
  if (segment_ >= times.size() || snap.size() != times.size()) throw a.error("inconsistent timeline");
  times.resize(segment_ + 1);
  snap.resize(segment_ + 1);
  const double now_end = times.back();
  for (std::size_t k = 0; k < sync_times_.size(); ++k)
    if (sync_times_[k] > now_end + 1e-9 * std::max(1.0, std::abs(now_end))) {
      times.push_back(sync_times_[k]);
      snap.push_back(is_snapshot_time_[k]);
    }
  if (times.size() == segment_ + 1 && std::abs(sync_times_.back() - now_end) > 1e-9 * std::max(1.0, std::abs(now_end)))
    throw Error(params_.where("TimeMax") + ": " + std::to_string(sync_times_.back()) +
                " is before the checkpoint's segment end " + std::to_string(now_end));
  sync_times_ = std::move(times);
  is_snapshot_time_ = std::move(snap);
  seg_ = {sync_times_[segment_ - 1], sync_times_[segment_]};

  store_.load(a, "store/");
  on_store_changed();
  if (trees_built_) {
    if (gravity_on_) tree_.load(a, "tree/gravity/");
    if (hydro_on_) gas_tree_.load(a, "tree/gas/");
  }
  if (distributed_) decomp_.load(a, "domain/");
  for (const auto& m : modules_) m->load_state(a, "module/" + m->name() + "/");

  // Logs continue where the checkpoint left them (later lines of the
  // interrupted run are cut); snapshots from after it are written again.
  collect_step_logs();
  for (const auto& [file, log] : logs())
    *log = LogFile::resume(out_dir_ / file, a.get<std::uint64_t>("log/" + file), comm_.root());
  if (comm_.root()) {
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".tmp") std::filesystem::remove(e.path());
    prepare_output_dir(run_files(), false);  // (temporaries of killed snapshot writes)
  }

  started_ = true;
  checkpoint_generation_ = generation;
  wall_start_ = last_checkpoint_wall_ = wall_seconds();
  progress_time0_ = time();
  info_log_.line("# resumed from " + a.path().filename().string() + " at step " + std::to_string(steps_) + ", t = " +
                 std::to_string(time()));
  log::info("mpsph: " + summary());
  char buf[96];
  std::snprintf(buf, sizeof buf, " (read and set up in %.2f s)", wall_seconds() - t_read);
  log::info("resumed from " + a.path().string() + " at step " + std::to_string(steps_) + ", t = " +
            std::to_string(time()) + buf);
}

void Simulation::check_resumed_parameters(const ArchiveReader& a) const {
  const auto then = parse_parameter_text(a.get_string("run/parameters"));
  const auto& now = params_.values();
  std::string diff;
  std::set<std::string> keys;
  for (const auto& [k, v] : then) keys.insert(k);
  for (const auto& [k, v] : now) keys.insert(k);
  for (const auto& k : keys) {
    const auto t = then.find(k);
    const auto n = now.find(k);
    const std::string tv = t == then.end() ? "(absent)" : t->second, nv = n == now.end() ? "(absent)" : n->second;
    if (tv != nv && !kMayChangeOnResume.count(k)) diff += "\n  " + k + ": checkpoint " + tv + ", now " + nv;
  }
  if (!diff.empty())
    throw Error(params_.source() + ": --restart: parameters differ from the checkpoint's " + a.path().string() +
                " (only " + [] {
                  std::string s;
                  for (const auto& k : kMayChangeOnResume) s += (s.empty() ? "" : ", ") + k;
                  return s;
                }() + " may change):" + diff);
}

// After every step: a checkpoint when CpuTimeBetRestartFile has passed, when
// TimeLimitCPU is near, when a `stop` file appears in OutputDir, or when
// MaxSteps ends the run; the last three end the run. Rank 0's clock and file
// system decide for everyone.
void Simulation::run_control(double step_wall) {
  longest_step_wall_ = std::max(longest_step_wall_, step_wall);
  const double now = wall_seconds();
  bool timer = false, limit = false, stop_file = false;
  if (comm_.root()) {
    timer = checkpoint_every_ > 0 && now - last_checkpoint_wall_ >= checkpoint_every_;
    // Margin: 5 % of the limit, plus room for two of the longest steps so far
    // and twice the last checkpoint's write time.
    const double margin = 0.05 * time_limit_ + 2 * longest_step_wall_ + 2 * checkpoint_seconds_;
    limit = time_limit_ > 0 && now - job_start_wall_ + margin >= time_limit_;
    stop_file = std::filesystem::exists(out_dir_ / "stop");
  }
  timer = comm_.any(timer);
  limit = comm_.any(limit);
  stop_file = comm_.any(stop_file);
  const bool max_steps = max_steps_ && steps_ >= max_steps_;
  if (!(timer || limit || stop_file || max_steps)) return;
  write_checkpoint(stop_file ? "stop file" : limit ? "TimeLimitCPU" : max_steps ? "MaxSteps" : "CpuTimeBetRestartFile");
  if (max_steps) {
    log::info("stopping after MaxSteps = " + std::to_string(max_steps_) + " steps at t = " + std::to_string(time()) +
              "; continue with mpsph run --restart");
    finished_ = true;
    write_stop_snapshot();  // after the checkpoint, which it must not change
  }
  if (stop_file) {
    if (comm_.root()) std::filesystem::remove(out_dir_ / "stop");
    log::info("stop file found: stopped after step " + std::to_string(steps_) + "; continue with mpsph run --restart");
    finished_ = true;
  }
  if (limit) {
    log::info("TimeLimitCPU: stopped after step " + std::to_string(steps_) + "; continue with mpsph run --restart");
    finished_ = true;
    if (resubmit_ && comm_.root()) {
      const std::string& cmd = params_.get_string("ResubmitCommand");
      log::info("ResubmitOn: running '" + cmd + "'");
      if (const int rc = std::system(cmd.c_str()); rc != 0)
        log::warn("ResubmitCommand '" + cmd + "' returned " + std::to_string(rc));
    }
  }
}

}  // namespace mpsph::sim
