// fxraster sweep SPEC.json -o DIR [--dry-run] [--jobs N] [--shard K/N]
// fxraster sweep-merge -o OUT DIR...
//
// The accuracy / cycles / host-time / datapath-cost sweep (fxr/study/sweep.hpp, docs/sweep.md).
// A run writes DIR/sweep.json first, then one record per finished point (DIR/points/), each
// atomically; rerunning into DIR skips the points already there (resume), and a different spec
// is refused. An unsharded run ends by assembling DIR/sweep.csv, DIR/host.csv and
// DIR/pareto.csv from the records; the shards of a sharded run are assembled by sweep-merge.
// --jobs N forks N worker processes (each a share of the points); the records, and so the CSVs,
// do not depend on N.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "fxr/common/input_file.hpp"
#include "fxr/common/version.hpp"
#include "fxr/io/json_io.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/json/reader.hpp"
#include "fxr/study/sweep.hpp"

namespace fxr::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using namespace fxr::study;
using Clock = std::chrono::steady_clock;

inline constexpr fxr::InputKind kSweepJson{"a sweep directory's sweep.json", 64 * fxr::kMiB};
inline constexpr fxr::InputKind kSweepRecord{"a sweep point record", 64 * fxr::kMiB};

struct SweepOptions {
  std::string spec, out;
  bool dry_run = false;
  std::string jobs = "1", shard, host_repeats;
};

// What the records of a run depend on besides the spec: the input files' digests, the binary's
// revision and model version, host_repeats; their hash is the run key (sweep_run_key).
struct RunId {
  ordered_json inputs;
  std::string revision = fxr::version(), model_version = fxr::model_version();
  std::uint64_t key = 0;
};

RunId run_id(const SweepSpec& spec) {
  RunId id;
  id.inputs = sweep_input_files(spec);
  id.key = sweep_run_key(spec, id.inputs, id.revision, id.model_version);
  return id;
}

struct MergeOptions {
  std::string out;
  std::vector<std::string> dirs;
};

std::string path_in(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

// The bounded reader and the strict JSON parse of every configuration file (a syntax error
// placed at its line and column).
json read_json_input(const std::string& path, const fxr::InputKind& kind) {
  return fxr::jsonr::guard_json_input(
      path, [&] { return fxr::jsonr::parse_json(fxr::read_input_file(path, kind), path); });
}

// The record of `p` in `dir`, if there is one. A record of another spec or point is refused.
std::optional<PointRecord> find_record(const std::string& dir, const SweepSpec& spec,
                                       std::uint64_t key, const SweepPoint& p) {
  const std::string path = path_in(dir, record_name(p));
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  PointRecord r = record_from_json(read_json_input(path, kSweepRecord), path);
  if (r.key != key || r.point != p.index || r.point_hash != p.hash)
    throw InputError(path +
                     ": the record of another sweep (spec, input files, fxraster version or "
                     "host_repeats) or point (remove it, or use a new -o)");
  if (r.scenes.size() != spec.scenes.size())
    throw InputError(path + ": a record with " + std::to_string(r.scenes.size()) +
                     " scenes, the spec has " + std::to_string(spec.scenes.size()));
  return r;
}

ordered_json sweep_json(const SweepSpec& spec, const RunId& id, const std::string& spec_path,
                        std::size_t points) {
  ordered_json j = run_header("sweep", spec_path);
  j["model_version"] = id.model_version;
  j["run_key"] = hex64(id.key);
  j["host_repeats"] = spec.host_repeats;
  j["inputs"] = id.inputs;
  j["spec_hash"] = hex64(spec.hash);
  j["spec"] = spec.canonical;
  j["points"] = points;
  j["seed"] = spec.seed;
  j["design"] = name(spec.design);
  return j;
}

// What differs between a sweep.json and this run, in words ("" when they are the same sweep).
std::string run_difference(const json& j, const SweepSpec& spec, const RunId& id) {
  auto str = [&](const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>()
                                                                  : std::string();
  };
  if (str("spec_hash") != hex64(spec.hash))
    return "the sweep of another spec (spec_hash '" + fxr::printable(str("spec_hash")) + "', " +
           spec.source + " has " + hex64(spec.hash) + ")";
  if (str("fxraster") != id.revision || str("model_version") != id.model_version)
    return "a sweep made by another fxraster (revision '" + fxr::printable(str("fxraster")) +
           "', model version '" + fxr::printable(str("model_version")) + "'; this one is '" +
           id.revision + "', '" + id.model_version + "')";
  const json inputs = j.is_object() && j.contains("inputs") ? j["inputs"] : json();
  for (std::size_t s = 0; s < id.inputs.size(); ++s) {
    const json& mine = id.inputs[s]["files"];
    const json theirs = inputs.is_array() && s < inputs.size() && inputs[s].is_object() &&
                                inputs[s].contains("files")
                            ? inputs[s]["files"]
                            : json();
    for (std::size_t f = 0; f < mine.size(); ++f)
      if (!theirs.is_array() || f >= theirs.size() || !theirs[f].is_object() ||
          theirs[f].value("fnv1a64", "") != mine[f]["fnv1a64"].get<std::string>())
        return "a sweep of other input files (" + mine[f]["file"].get<std::string>() +
               " changed since it was made)";
    if (!theirs.is_array() || theirs.size() != mine.size())
      return "a sweep of other input files (" + spec.scenes[s] + " names other files)";
  }
  if (!j.contains("host_repeats") || j["host_repeats"] != spec.host_repeats)
    return "a sweep with another host_repeats (" +
           (j.contains("host_repeats") ? j["host_repeats"].dump() : std::string("none")) +
           ", this run " + std::to_string(spec.host_repeats) + ")";
  if (str("run_key") != hex64(id.key))
    return "a sweep with another run key ('" + fxr::printable(str("run_key")) + "', this run " +
           hex64(id.key) + ")";
  return "";
}

// sweep.json of `dir` exists: it must be of this spec, these input files, this binary and
// host_repeats (the run key). Returns false when there is none.
bool check_dir_spec(const std::string& dir, const SweepSpec& spec, const RunId& id) {
  const std::string path = path_in(dir, "sweep.json");
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  const json j = read_json_input(path, kSweepJson);
  if (const std::string why = run_difference(j, spec, id); !why.empty())
    throw InputError(dir + ": holds " + why + "; its points cannot be resumed: rerun into a new " +
                     "-o DIR, or remove this one");
  return true;
}

void write_record(const std::string& dir, const SweepPoint& p, const PointRecord& r) {
  fxr::OutputSet out;
  fxr::write_json(out, path_in(dir, record_name(p)), record_to_json(r), 1);
  out.commit();
}

// The progress line on stderr: one updating line on a terminal, a plain line a second otherwise.
class Progress {
 public:
  Progress(std::size_t total, std::size_t skipped)
      : total_(total), skipped_(skipped), tty_(isatty(2) != 0), t0_(Clock::now()) {}
  void update(std::size_t done, bool final = false) {
    const auto now = Clock::now();
    if (!final && now - last_ < std::chrono::milliseconds(tty_ ? 200 : 1000)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - t0_).count();
    const double rate = s > 0 ? double(done) / s : 0;
    const std::size_t left = total_ - skipped_ - done;
    char eta[32] = "?";
    if (rate > 0) std::snprintf(eta, sizeof eta, "%.0f s", double(left) / rate);
    std::fprintf(stderr, "%ssweep: %zu/%zu points (%zu resumed), %.2f points/s, ETA %s%s",
                 tty_ ? "\r" : "", skipped_ + done, total_, skipped_, rate, final ? "0 s" : eta,
                 tty_ ? "\033[K" : "\n");
    if (tty_ && final) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::size_t total_, skipped_;
  bool tty_;
  Clock::time_point t0_, last_{};
};

// The points `todo` (indices into `pts`) run here, their records written to dir as each ends;
// `progress` is called with the number done. The baseline's images are rendered first (for the
// pixels each point changes), its record written only when it is in `todo`.
void run_points(const SweepSpec& spec, std::uint64_t key, const std::vector<SweepPoint>& pts,
                const std::vector<std::size_t>& todo, const std::string& dir,
                const std::function<void(std::size_t)>& progress) {
  if (todo.empty()) return;
  // A warm-up pass over the scenes, untimed and discarded: a process's first renders pay for its
  // allocator's first touches (page faults of new memory), which would otherwise fall on the
  // baseline's host times alone (2.3x the default scene's on a worker's first point). The
  // records do not depend on it.
  SweepSpec once = spec;
  once.host_repeats = 1;
  for (std::size_t s = 0; s < spec.scenes.size(); ++s)
    (void)run_sweep_scene(once, pts[0], int(s), nullptr, nullptr);
  std::vector<SweepBaseline> base(spec.scenes.size());
  PointRecord base_rec{key, 0, pts[0].hash, {}};
  for (std::size_t s = 0; s < spec.scenes.size(); ++s)
    base_rec.scenes.push_back(run_sweep_scene(spec, pts[0], int(s), nullptr, &base[s]));
  std::size_t done = 0;
  for (const std::size_t i : todo) {
    if (i == 0) {
      write_record(dir, pts[0], base_rec);
    } else {
      PointRecord r{key, pts[i].index, pts[i].hash, {}};
      for (std::size_t s = 0; s < spec.scenes.size(); ++s)
        r.scenes.push_back(run_sweep_scene(spec, pts[i], int(s), &base[s], nullptr));
      write_record(dir, pts[i], r);
    }
    progress(++done);
  }
}

// The exit status a worker reports for an exception (as main() does for the whole command).
int report_worker_error() {
  try {
    throw;
  } catch (const fxr::ConfigError& e) {
    std::fprintf(stderr, "fxraster: error: %s\n", fxr::printable(e.what(), 4096).c_str());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "fxraster: error: %s\n", fxr::printable(e.what(), 4096).c_str());
    return 2;
  } catch (const fxr::InternalError& e) {
    std::fprintf(stderr, "fxraster: internal error: %s\n", fxr::printable(e.what(), 4096).c_str());
    return fxr::kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fxraster: error: %s\n", fxr::printable(e.what(), 4096).c_str());
    return 1;
  }
}

std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError("--shard: expected K/N (shard K of N, 0 <= K < N), got '" +
                     fxr::printable(text) + "'");
  const int n = int(parse_uint("--shard (N)", text.substr(slash + 1), 1, 100000));
  const int k = int(parse_uint("--shard (K)", text.substr(0, slash), 0, std::uint64_t(n - 1)));
  return {k, n};
}

std::vector<PointRecord> collect(const SweepSpec& spec, std::uint64_t key,
                                 const std::vector<SweepPoint>& pts, const std::string& dir) {
  std::vector<PointRecord> recs;
  for (const SweepPoint& p : pts) {
    std::optional<PointRecord> r = find_record(dir, spec, key, p);
    if (!r) throw fxr::InternalError("sweep: point " + std::to_string(p.index) + " has no record");
    recs.push_back(std::move(*r));
  }
  return recs;
}

void write_tables(fxr::OutputSet& out, const std::string& dir, const SweepSpec& spec,
                  const std::vector<PointRecord>& recs) {
  out.stage(path_in(dir, "sweep.csv"), [&](std::ostream& os) { os << sweep_csv(spec, recs); });
  out.stage(path_in(dir, "host.csv"), [&](std::ostream& os) { os << host_csv(spec, recs); });
  out.stage(path_in(dir, "pareto.csv"), [&](std::ostream& os) { os << pareto_csv(spec, recs); });
}

std::size_t invalid_rows(const SweepSpec& spec, const std::vector<PointRecord>& recs) {
  std::size_t n = 0;
  for (const PointRecord& r : recs)
    for (const SceneResult& s : r.scenes)
      n += s.cells[3 + spec.axes.size()] != "ok";
  return n;
}

int cmd_sweep(const SweepOptions& o) {
  // Every point's host times with the same allocator (steady_allocator(); set before the
  // workers fork).
  steady_allocator();
  SweepSpec spec = load_sweep_spec(o.spec);
  if (!o.host_repeats.empty())
    spec.host_repeats = int(parse_uint("--host-repeats", o.host_repeats, 1, kMaxHostRepeats));
  const std::vector<SweepPoint> pts = sweep_points(spec);
  const int jobs = int(parse_uint("--jobs", o.jobs, 1, 256));
  const auto [shard_k, shard_n] =
      o.shard.empty() ? std::pair<int, int>{0, 1} : parse_shard(o.shard);
  if (o.out.empty()) throw InputError("-o DIR: the sweep's output directory is required");
  check_sweep_values(spec);  // each value alone: an error of the spec, before anything runs
  const RunId id = run_id(spec);
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (int(i % std::size_t(shard_n)) == shard_k) mine.push_back(i);

  const bool have_dir = check_dir_spec(o.out, spec, id);
  std::vector<std::size_t> todo;
  for (const std::size_t i : mine)
    if (!have_dir || !find_record(o.out, spec, id.key, pts[i])) todo.push_back(i);

  if (o.dry_run) {
    std::printf(
        "fxraster sweep %s: %zu points (%s design%s) x %zu scenes, %zu axes\n", o.spec.c_str(),
        pts.size(), name(spec.design),
        spec.design == SweepDesign::Grid ? "" : (", seed " + std::to_string(spec.seed)).c_str(),
        spec.scenes.size(), spec.axes.size());
    for (const std::size_t i : mine) {
      const bool done = std::find(todo.begin(), todo.end(), i) == todo.end();
      std::printf("  %6d  %s  %s%s\n", pts[i].index, hex64(pts[i].hash).c_str(),
                  pts[i].label().c_str(), done ? "  (done)" : "");
    }
    // The estimate: one timed run of the baseline on each scene, times the points left.
    double per_point = 0;
    for (std::size_t s = 0; s < spec.scenes.size(); ++s) {
      const auto t0 = Clock::now();
      (void)run_sweep_scene(spec, pts[0], int(s), nullptr, nullptr);
      per_point += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    const int workers = std::max(1, std::min<int>(jobs, int(todo.size())));
    std::printf(
        "estimate: %zu of %zu points to run, about %.1f s with --jobs %d (%.3f s a point "
        "on all scenes, from one timed baseline run)\n",
        todo.size(), mine.size(), per_point * double(todo.size()) / workers, jobs, per_point);
    return 0;
  }

  if (!have_dir) {
    fxr::OutputSet out;
    out.make_directories(path_in(o.out, "points"));
    fxr::write_json(out, path_in(o.out, "sweep.json"), sweep_json(spec, id, o.spec, pts.size()));
    out.commit();
  }
  fs::create_directories(path_in(o.out, "points"));

  Progress progress(mine.size(), mine.size() - todo.size());
  const int workers = std::max(1, std::min<int>(jobs, int(todo.size())));
  if (workers == 1) {
    run_points(spec, id.key, pts, todo, o.out, [&](std::size_t n) { progress.update(n); });
  } else {
    std::fflush(stdout);
    std::fflush(stderr);
    std::vector<pid_t> pids;
    for (int w = 0; w < workers; ++w) {
      std::vector<std::size_t> share;
      for (std::size_t i = std::size_t(w); i < todo.size(); i += std::size_t(workers))
        share.push_back(todo[i]);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("sweep: fork failed");
      if (pid == 0) {
        int status = 0;
        try {
          run_points(spec, id.key, pts, share, o.out, [](std::size_t) {});
        } catch (...) {
          status = report_worker_error();
        }
        std::fflush(stderr);
        _exit(status);
      }
      pids.push_back(pid);
    }
    // The parent counts the records as they appear and reaps the workers.
    std::vector<int> status(pids.size(), -1);
    std::size_t running = pids.size();
    while (running > 0) {
      for (std::size_t w = 0; w < pids.size(); ++w) {
        if (status[w] != -1) continue;
        int st = 0;
        if (waitpid(pids[w], &st, WNOHANG) == pids[w]) {
          status[w] = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
          --running;
        }
      }
      std::size_t done = 0;
      for (const std::size_t i : todo) {
        std::error_code ec;
        done += fs::is_regular_file(path_in(o.out, record_name(pts[i])), ec);
      }
      progress.update(done);
      if (running > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (std::size_t w = 0; w < pids.size(); ++w)
      if (status[w] != 0)
        throw std::runtime_error("sweep: worker " + std::to_string(w) + " of " +
                                 std::to_string(pids.size()) + " failed (status " +
                                 std::to_string(status[w]) + "); the finished points are kept in " +
                                 o.out + "/points: rerun the same command to resume");
  }
  progress.update(todo.size(), true);

  if (shard_n > 1) {
    std::printf(
        "fxraster sweep %s: shard %d/%d, %zu points done into %s/points (%zu resumed); "
        "combine the shards with: fxraster sweep-merge -o OUT DIR...\n",
        o.spec.c_str(), shard_k, shard_n, mine.size(), o.out.c_str(), mine.size() - todo.size());
    return 0;
  }
  const std::vector<PointRecord> recs = collect(spec, id.key, pts, o.out);
  fxr::OutputSet out;
  write_tables(out, o.out, spec, recs);
  out.commit();
  std::printf(
      "fxraster sweep %s: %zu points x %zu scenes (%zu rows invalid), %zu resumed; wrote "
      "%s/: sweep.csv host.csv pareto.csv sweep.json points/\n",
      o.spec.c_str(), pts.size(), spec.scenes.size(), invalid_rows(spec, recs),
      mine.size() - todo.size(), o.out.c_str());
  return 0;
}

int cmd_merge(const MergeOptions& o) {
  if (o.dirs.empty()) throw InputError("sweep-merge: name the shard directories");
  if (o.out.empty()) throw InputError("sweep-merge: -o OUT is required");
  std::optional<json> first;
  for (const std::string& d : o.dirs) {
    if (fxr::same_file(d, o.out))
      throw InputError("sweep-merge: -o " + o.out + " is one of the shard directories");
    const json j = read_json_input(path_in(d, "sweep.json"), kSweepJson);
    if (!j.is_object() || !j.contains("spec_hash") || !j.contains("spec") ||
        !j.contains("run_key") || !j["run_key"].is_string() || !j.contains("inputs") ||
        !j["inputs"].is_array() || !j.contains("host_repeats") ||
        !j["host_repeats"].is_number_integer() || !j.contains("model_version") ||
        !j["model_version"].is_string() || !j.contains("fxraster") || !j["fxraster"].is_string())
      throw InputError(path_in(d, "sweep.json") +
                       ": not a sweep directory's sweep.json (or one of an older fxraster, "
                       "without a run key)");
    if (!first) {
      first = j;
      continue;
    }
    const json& f = *first;
    std::string why;
    if (j["spec_hash"] != f["spec_hash"]) {
      why = "the sweep of another spec (spec_hash " + j["spec_hash"].dump() + ", " + o.dirs[0] +
            " has " + f["spec_hash"].dump() + ")";
    } else if (j["fxraster"] != f["fxraster"] || j["model_version"] != f["model_version"]) {
      why = "a shard made by another fxraster (revision " + j["fxraster"].dump() +
            ", model version " + j["model_version"].dump() + "; " + o.dirs[0] + ": " +
            f["fxraster"].dump() + ", " + f["model_version"].dump() + ")";
    } else if (j["inputs"] != f["inputs"]) {
      why = "a shard of other input files (their digests in sweep.json's inputs differ from " +
            o.dirs[0] + "'s)";
    } else if (j["host_repeats"] != f["host_repeats"]) {
      why = "a shard with another host_repeats (" + j["host_repeats"].dump() + ", " + o.dirs[0] +
            " has " + f["host_repeats"].dump() + ")";
    } else if (j["run_key"] != f["run_key"]) {
      why = "a shard with another run key (" + j["run_key"].dump() + ", " + o.dirs[0] + " has " +
            f["run_key"].dump() + ")";
    }
    if (!why.empty()) throw InputError("sweep-merge: " + d + " holds " + why);
  }
  SweepSpec spec = sweep_spec_from_canonical(ordered_json::parse((*first)["spec"].dump()),
                                             path_in(o.dirs[0], "sweep.json"));
  if (hex64(spec.hash) != (*first)["spec_hash"].get<std::string>())
    throw InputError(path_in(o.dirs[0], "sweep.json") +
                     ": its spec does not hash to its spec_hash");
  spec.host_repeats = (*first)["host_repeats"].get<int>();
  const std::uint64_t key = sweep_run_key(spec, ordered_json::parse((*first)["inputs"].dump()),
                                          (*first)["fxraster"].get<std::string>(),
                                          (*first)["model_version"].get<std::string>());
  if (hex64(key) != (*first)["run_key"].get<std::string>())
    throw InputError(path_in(o.dirs[0], "sweep.json") + ": its fields do not hash to its run_key");
  const std::vector<SweepPoint> pts = sweep_points(spec);
  std::vector<PointRecord> recs;
  std::vector<int> missing;
  for (const SweepPoint& p : pts) {
    std::optional<PointRecord> found;
    std::string where;
    for (const std::string& d : o.dirs) {
      std::optional<PointRecord> r = find_record(d, spec, key, p);
      if (!r) continue;
      if (found)
        throw InputError("sweep-merge: point " + std::to_string(p.index) + " is in both " + where +
                         " and " + d + " (shards must not overlap)");
      found = std::move(r);
      where = d;
    }
    if (found) {
      recs.push_back(std::move(*found));
    } else {
      missing.push_back(p.index);
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 10; ++i)
      list += (i ? ", " : "") + std::to_string(missing[i]);
    throw InputError("sweep-merge: " + std::to_string(missing.size()) + " of " +
                     std::to_string(pts.size()) + " points have no record in the directories (" +
                     list + (missing.size() > 10 ? ", ..." : "") +
                     "): a shard is missing or unfinished");
  }
  fxr::OutputSet out;
  out.make_directories(path_in(o.out, "points"));
  fxr::write_json(out, path_in(o.out, "sweep.json"), ordered_json::parse(first->dump()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    fxr::write_json(out, path_in(o.out, record_name(pts[i])), record_to_json(recs[i]), 1);
  write_tables(out, o.out, spec, recs);
  out.commit();
  std::printf(
      "fxraster sweep-merge: %zu shards, %zu points x %zu scenes (%zu rows invalid); wrote "
      "%s/: sweep.csv host.csv pareto.csv sweep.json points/\n",
      o.dirs.size(), pts.size(), spec.scenes.size(), invalid_rows(spec, recs), o.out.c_str());
  return 0;
}

}  // namespace

Command add_sweep(CLI::App& app) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "accuracy / cycles / host time / datapath cost over a design of precision and timing "
      "configurations (docs/sweep.md)");
  sub->add_option("spec", opt->spec, "the sweep spec (JSON)")->required();
  sub->add_option("-o,--out", opt->out, "output directory (resumed when it holds this sweep)")
      ->required();
  sub->add_flag("--dry-run", opt->dry_run, "print the points and an estimate of the time");
  sub->add_option("--jobs", opt->jobs,
                  "worker processes (default 1); the CSVs do not depend on it");
  sub->add_option("--host-repeats", opt->host_repeats,
                  "host.csv: each time the minimum of N runs (default: the spec's "
                  "host_repeats, else 3)");
  sub->add_option("--shard", opt->shard,
                  "K/N: run shard K of N (the points whose index is K mod N); combine with "
                  "sweep-merge");
  return Command{sub, [opt] { return cmd_sweep(*opt); }, opt};
}

Command add_sweep_merge(CLI::App& app) {
  auto opt = std::make_shared<MergeOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep-merge", "combine the shards of a sweep (docs/sweep.md): the same files as one run");
  sub->add_option("dirs", opt->dirs, "the shards' output directories")->required();
  sub->add_option("-o,--out", opt->out, "output directory")->required();
  return Command{sub, [opt] { return cmd_merge(*opt); }, opt};
}

}  // namespace fxr::cli
