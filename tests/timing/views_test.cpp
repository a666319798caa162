// The trace files of the timing model (fxr/timing/views.hpp, docs/timing.md "Traces"): the
// per-cycle recording against a hand-derived chain and against the engine's own counters, the
// Chrome trace JSON (tracks, slices, counters, windows), the Kanata pipeview and the utilization
// CSV; and the CLI options (errors naming the option, one transaction with the other outputs).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/run_cli.hpp"
#include "common/tiny_scene.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/timing/timing.hpp"
#include "fxr/timing/views.hpp"

namespace fs = std::filesystem;

namespace {

using namespace fxr::timing;
using fxr::test::RunResult;

// A report and its recording for one hand-built chain (one pass, "main").
struct Recorded {
  TimingReport rep;
  FrameRecording rec;
};

Recorded record_chain(const std::vector<StageSpec>& stages) {
  Recorded r;
  PassRecording p;
  p.name = "main";
  p.stages = stages;
  ChainResult c = simulate_chain(p.stages, &p.chain);
  r.rep.cycles = c.cycles;
  r.rep.stages = c.stages;
  r.rep.bottleneck = c.bottleneck;
  r.rep.passes.push_back(PassTiming{"main", std::move(c)});
  r.rec.passes.push_back(std::move(p));
  return r;
}

// The tiny scenes' counts below are derived for the ideal memory; `memory` turns the memory
// system on.
Recorded record_scene(const std::string& json, bool memory = false, int mshrs = 32) {
  WorkRecorder wr;
  fxr::render_effects(fxr::parse_scene(json, "tiny.json"), &wr);
  Recorded r;
  TimingConfig c;
  c.memory.enabled = memory;
  c.memory.depth_cache.mshrs = c.memory.color_cache.mshrs = mshrs;
  r.rep = run_timing(c, wr.trace(), &r.rec);
  return r;
}

std::vector<Job> jobs(std::size_t n, std::uint32_t work, std::uint32_t children) {
  return std::vector<Job>(n, Job{work, children, true});
}

std::vector<StateRun> runs_of(std::initializer_list<std::tuple<int, int, StageState>> v) {
  std::vector<StateRun> out;
  for (const auto& [a, n, s] : v)
    out.push_back(StateRun{std::uint64_t(a), std::uint64_t(n), s});
  return out;
}

void expect_runs(const std::vector<StateRun>& got, const std::vector<StateRun>& want,
                 const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].start, want[i].start) << what << " run " << i;
    EXPECT_EQ(got[i].length, want[i].length) << what << " run " << i;
    EXPECT_EQ(got[i].state, want[i].state) << what << " run " << i;
  }
}

// engine_test.cpp's slow consumer with N = 4, d = 1 (latency 1): item i is handed over in cycle
// p_i = max(i, 1 + 3 (i - 1)) = 0, 1, 4, 7. The producer's jobs 2 and 3 start in cycles 2 and 5
// and wait two cycles each for the slot (stalled), hand over in 4 and 7, then it is idle to the
// frame's end, 3 N + 1 = 13. The consumer takes item j in cycle 1 + 3 j and is busy from 1 to
// 12, starved in cycle 0. The FIFO holds item 0 from the end of cycle 0; every later pop and
// push fall in the same cycle (1, 4, 7) until the last pop in cycle 10.
TEST(TimingRecording, SlowConsumerCycleByCycleByHand) {
  const std::vector<StageSpec> st = {StageSpec{"fast", 1, 0, jobs(4, 1, 1)},
                                     StageSpec{"slow", 1, 1, jobs(4, 3, 0)}};
  ChainRecording rec;
  const ChainResult r = simulate_chain(st, &rec);
  ASSERT_EQ(r.cycles, 13u);
  using S = StageState;
  expect_runs(rec.stages[0].runs,
              runs_of({{0, 2, S::Busy},
                       {2, 2, S::Stalled},
                       {4, 1, S::Busy},
                       {5, 2, S::Stalled},
                       {7, 1, S::Busy},
                       {8, 5, S::Idle}}),
              "fast");
  expect_runs(rec.stages[1].runs, runs_of({{0, 1, S::Starved}, {1, 12, S::Busy}}), "slow");
  ASSERT_EQ(rec.stages[1].fifo.size(), 2u);
  EXPECT_EQ(rec.stages[1].fifo[0].cycle, 0u);
  EXPECT_EQ(rec.stages[1].fifo[0].occupancy, 1u);
  EXPECT_EQ(rec.stages[1].fifo[1].cycle, 10u);
  EXPECT_EQ(rec.stages[1].fifo[1].occupancy, 0u);
  EXPECT_EQ(rec.stages[0].handovers, (std::vector<std::uint64_t>{0, 1, 4, 7}));
  ASSERT_EQ(rec.stages[1].jobs.size(), 4u);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(rec.stages[1].jobs[j].first, std::uint64_t(1 + 3 * j));
    EXPECT_EQ(rec.stages[1].jobs[j].last, std::uint64_t(3 + 3 * j));
  }
}

// Random chains (seeded, fixed): the per-cycle rule (a cycle is busy when the job's remaining
// need max(work - done, children - handed over) falls) must give exactly the engine's busy =
// max(1, work, children) per job whatever the pattern of refused hand-overs (some while the job
// still works), and the recording must not change the result.
TEST(TimingRecording, PerCycleStatesAddUpToTheCountersOnRandomChains) {
  std::uint32_t seed = 12345;
  auto next = [&](std::uint32_t n) {
    seed = seed * 1103515245u + 12345u;
    return (seed >> 16) % n;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t S = 1 + next(4);
    std::vector<StageSpec> st(S);
    std::uint64_t items = 5 + next(20);
    for (std::size_t s = 0; s < S; ++s) {
      st[s].name = std::to_string(s);
      st[s].latency = 1 + int(next(4));
      st[s].fifo_depth = 1 + int(next(4));
      std::uint64_t out = 0;
      for (std::uint64_t j = 0; j < items; ++j) {
        Job job{next(5), s + 1 < S ? next(4) : 0, true};
        out += job.children;
        st[s].jobs.push_back(job);
      }
      items = out;
    }
    const ChainResult plain = simulate_chain(st);
    ChainRecording rec;
    const ChainResult r = simulate_chain(st, &rec);
    ASSERT_EQ(r.cycles, plain.cycles) << trial;
    for (std::size_t s = 0; s < S; ++s) {
      std::map<StageState, std::uint64_t> sum;
      std::uint64_t at = 0;
      for (const StateRun& run : rec.stages[s].runs) {
        EXPECT_EQ(run.start, at) << trial;  // runs tile the chain's cycles
        at += run.length;
        sum[run.state] += run.length;
      }
      EXPECT_EQ(at, r.cycles) << trial;
      const StageResult& c = plain.stages[s];
      EXPECT_EQ(sum[StageState::Busy], c.busy) << trial << " " << s;
      EXPECT_EQ(sum[StageState::Stalled], c.stalled) << trial << " " << s;
      EXPECT_EQ(sum[StageState::Starved], c.starved) << trial << " " << s;
      EXPECT_EQ(sum[StageState::Idle], c.idle) << trial << " " << s;
      EXPECT_EQ(r.stages[s].busy, c.busy);
      EXPECT_EQ(r.stages[s].fifo_high_water, c.fifo_high_water);
      for (const FifoSample& f : rec.stages[s].fifo)
        EXPECT_LE(int(f.occupancy), st[s].fifo_depth);
    }
  }
}

// ---- Chrome trace ------------------------------------------------------------------------

nlohmann::json chrome(const Recorded& r, CycleWindow w = {}) {
  std::ostringstream os;
  const ChromeTrace t(r.rep, r.rec, w, "tiny.json");
  t.write(os);
  const nlohmann::json j = nlohmann::json::parse(os.str());
  EXPECT_EQ(j["traceEvents"].size(), t.events());
  return j;
}

std::map<int, std::string> thread_names(const nlohmann::json& j) {
  std::map<int, std::string> m;
  for (const auto& e : j["traceEvents"])
    if (e["ph"] == "M" && e["name"] == "thread_name") m[e["tid"]] = e["args"]["name"];
  return m;
}

// Per stage name: the durations of its slices per state; checks that they never overlap and
// lie inside [a, b).
std::map<std::string, std::map<std::string, std::uint64_t>> slice_sums(const nlohmann::json& j,
                                                                       std::uint64_t a,
                                                                       std::uint64_t b) {
  const std::map<int, std::string> names = thread_names(j);
  std::map<std::string, std::map<std::string, std::uint64_t>> sums;
  std::map<int, std::uint64_t> end;
  for (const auto& e : j["traceEvents"]) {
    if (e["ph"] != "X") continue;
    const int tid = e["tid"];
    const std::uint64_t ts = e["ts"], dur = e["dur"];
    EXPECT_GT(dur, 0u);
    EXPECT_GE(ts, a);
    EXPECT_LE(ts + dur, b);
    EXPECT_GE(ts, end[tid]) << "overlapping slices on " << names.at(tid);
    end[tid] = ts + dur;
    if (tid == 0) continue;  // the passes' track
    const std::string state = e["name"];
    EXPECT_TRUE(state == "busy" || state == "stalled" || state == "starved" || state == "memory")
        << state;
    sums[names.at(tid)][state] += dur;
  }
  return sums;
}

void expect_sums_equal_counters(const Recorded& r, const nlohmann::json& j) {
  auto sums = slice_sums(j, 0, r.rep.cycles);
  for (const StageResult& s : r.rep.stages) {
    EXPECT_EQ(sums[s.name]["busy"], s.busy) << s.name;
    EXPECT_EQ(sums[s.name]["stalled"], s.stalled) << s.name;
    EXPECT_EQ(sums[s.name]["starved"], s.starved) << s.name;
    EXPECT_EQ(sums[s.name]["memory"], s.memory) << s.name;
  }
}

// With the memory system and one MSHR per cache (so that the depth and rop stages wait for
// them): "memory" slices add up to the stages' memory counters, and the counters of each
// cache's hit rate (parts per million, only where the bin had accesses) and of the memory's
// bandwidth use (ppm, every bin) are there, within their ranges.
TEST(ChromeTrace, MemorySlicesAndCounters) {
  const Recorded r = record_scene(fxr::test::tiny_scene("gouraud"), true, 1);
  ASSERT_TRUE(r.rep.memory.enabled);
  std::uint64_t stalled = 0;
  for (const StageResult& s : r.rep.stages)
    stalled += s.memory;
  EXPECT_GT(stalled, 0u);
  const nlohmann::json j = chrome(r);
  expect_sums_equal_counters(r, j);
  std::map<std::string, std::uint64_t> count;
  std::uint64_t bw_bins = 0;
  for (const auto& e : j["traceEvents"]) {
    if (e["ph"] != "C") continue;
    const std::string n = e["name"];
    ++count[n];
    if (n.find("hit rate") != std::string::npos || n == "memory bandwidth use") {
      const std::int64_t v = e["args"]["ppm"];
      EXPECT_GE(v, 0) << n;
      EXPECT_LE(v, 1'000'000) << n;
      bw_bins += n == "memory bandwidth use";
    }
  }
  EXPECT_GT(count["depth cache hit rate"], 0u);
  EXPECT_GT(count["color cache hit rate"], 0u);
  const std::uint64_t bins = fxr::timing::kMemoryCounterBins;
  const std::uint64_t bin = (r.rep.cycles + bins - 1) / bins;
  EXPECT_EQ(bw_bins, (r.rep.cycles + bin - 1) / bin);
}

// A utilization CSV: its header's columns and its rows of numbers.
struct Csv {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
};
Csv utilization_csv(const Recorded& r, std::uint64_t window) {
  std::ostringstream os;
  write_utilization_csv(os, r.rep, r.rec, window);
  std::istringstream in(os.str());
  Csv c;
  std::string line, x;
  std::getline(in, line);
  std::istringstream hs(line);
  while (std::getline(hs, x, ','))
    c.head.push_back(x);
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> v;
    while (std::getline(ls, x, ','))
      v.push_back(std::stod(x));
    c.rows.push_back(std::move(v));
  }
  return c;
}

// The utilization CSV with the memory system: a STAGE.memory column per stage and the
// memory.bandwidth column, each adding up (times the window's cycles, and the bandwidth) to the
// counters and the bytes moved.
TEST(UtilizationCsv, MemoryColumnsAddUpToTheCounters) {
  const Recorded r = record_scene(fxr::test::tiny_scene("gouraud"), true, 1);
  const Csv c = utilization_csv(r, 16);
  const std::size_t S = r.rep.stages.size();
  const std::vector<std::string>& head = c.head;
  ASSERT_EQ(head.size(), 2 + 4 * S + 1);
  EXPECT_EQ(head[5], r.rep.stages[0].name + ".memory");
  EXPECT_EQ(head.back(), "memory.bandwidth");
  std::vector<double> sum(head.size(), 0.0);
  for (const std::vector<double>& v : c.rows) {
    ASSERT_EQ(v.size(), head.size());
    for (std::size_t i = 2; i + 1 < v.size(); ++i)
      sum[i] += v[i] * v[1];
    sum.back() += v.back() * v[1] * double(r.rep.memory.bytes_per_cycle);
  }
  for (std::size_t s = 0; s < S; ++s) {
    EXPECT_NEAR(sum[2 + 4 * s], double(r.rep.stages[s].busy), 1e-3);
    EXPECT_NEAR(sum[5 + 4 * s], double(r.rep.stages[s].memory), 1e-3);
  }
  EXPECT_NEAR(sum.back(), double(r.rep.memory.bytes_read + r.rep.memory.bytes_written), 1e-2);
}

TEST(ChromeTrace, TracksSlicesAndCountersOfTheTinyScene) {
  const Recorded r = record_scene(fxr::test::tiny_scene("gouraud"));
  const nlohmann::json j = chrome(r);
  ASSERT_TRUE(j.contains("displayTimeUnit"));
  // One M thread_name and thread_sort_index per stage, under one pid, in chain order.
  const std::map<int, std::string> names = thread_names(j);
  std::map<int, int> order;
  std::set<int> pids;
  for (const auto& e : j["traceEvents"]) {
    pids.insert(e["pid"].get<int>());
    if (e["ph"] == "M" && e["name"] == "thread_sort_index")
      order[e["tid"]] = e["args"]["sort_index"];
  }
  EXPECT_EQ(pids, std::set<int>{1});
  ASSERT_EQ(names.size(), r.rep.stages.size() + 1);
  EXPECT_EQ(names.at(0), "passes");
  for (std::size_t i = 0; i < r.rep.stages.size(); ++i) {
    EXPECT_EQ(names.at(int(i + 1)), r.rep.stages[i].name);
    EXPECT_EQ(order.at(int(i + 1)), int(i + 1));
  }
  expect_sums_equal_counters(r, j);
  // Counters: one per FIFO, values within its depth, emitted only on change.
  std::map<std::string, int> depth;
  for (const StageResult& s : r.rep.stages)
    if (s.fifo_depth > 0) depth[s.name + " FIFO"] = s.fifo_depth;
  std::map<std::string, int> last, high;
  for (const auto& e : j["traceEvents"]) {
    if (e["ph"] != "C") continue;
    const std::string n = e["name"];
    ASSERT_TRUE(depth.count(n)) << n;
    const int v = e["args"]["occupancy"];
    EXPECT_GE(v, 0);
    EXPECT_LE(v, depth[n]) << n;
    if (last.count(n)) {
      EXPECT_NE(v, last[n]) << n << " at " << e["ts"];
    }
    last[n] = v;
    high[n] = std::max(high[n], v);
  }
  EXPECT_EQ(high.size(), depth.size());
  for (const StageResult& s : r.rep.stages)  // the high-water marks are the counters' maxima
    if (s.fifo_depth > 0) {
      EXPECT_EQ(high[s.name + " FIFO"], s.fifo_high_water) << s.name;
    }
}

TEST(ChromeTrace, SlicesAddUpToTheCountersWithShadowPasses) {
  // Two passes (a shadow depth pass without rop, then the main pass): stages absent from a pass
  // are idle there, so the frame's sums still equal the summed counters.
  const std::string json = std::string(R"({"lights": [{"type": "directional",
    "direction": [0.3, 0.2, -1], "casts_shadows": true, "shadow": {"size": 64}}],)") +
                           fxr::test::tiny_scene("phong").substr(1);
  const Recorded r = record_scene(json);
  ASSERT_EQ(r.rep.passes.size(), 2u);
  expect_sums_equal_counters(r, chrome(r));
}

TEST(ChromeTrace, AWindowHoldsOnlyItsEventsAndTwoHalvesMakeTheWhole) {
  const Recorded r = record_scene(fxr::test::tiny_scene("gouraud"));
  const std::uint64_t n = r.rep.cycles, m = n / 3;
  ASSERT_GT(m, 10u);
  const nlohmann::json a = chrome(r, {0, m}), b = chrome(r, {m, n + 1000});
  auto sa = slice_sums(a, 0, m), sb = slice_sums(b, m, n);
  for (const auto& e : a["traceEvents"]) {
    if (e["ph"] == "C") {
      EXPECT_LT(e["ts"].get<std::uint64_t>(), m);
    }
  }
  for (const auto& e : b["traceEvents"]) {
    if (e["ph"] != "C") continue;
    EXPECT_GE(e["ts"].get<std::uint64_t>(), m);
    EXPECT_LT(e["ts"].get<std::uint64_t>(), n);
  }
  for (const StageResult& s : r.rep.stages) {
    EXPECT_EQ(sa[s.name]["busy"] + sb[s.name]["busy"], s.busy) << s.name;
    EXPECT_EQ(sa[s.name]["stalled"] + sb[s.name]["stalled"], s.stalled) << s.name;
    EXPECT_EQ(sa[s.name]["starved"] + sb[s.name]["starved"], s.starved) << s.name;
  }
}

TEST(ChromeTrace, SameRecordingSameBytes) {
  const Recorded r1 = record_scene(fxr::test::tiny_scene("gouraud"));
  const Recorded r2 = record_scene(fxr::test::tiny_scene("gouraud"));
  std::ostringstream a, b;
  ChromeTrace(r1.rep, r1.rec, {}, "t").write(a);
  ChromeTrace(r2.rep, r2.rec, {}, "t").write(b);
  EXPECT_EQ(a.str(), b.str());
}

// ---- Kanata pipeview ---------------------------------------------------------------------

struct Kanata {
  std::vector<std::string> header;
  std::set<std::uint64_t> started, retired;
  std::map<std::string, std::uint64_t> stage_starts;  // lane 0 S commands per stage name
  std::uint64_t lane1 = 0;
  bool time_ordered = true, ids_known = true;
};

Kanata parse_kanata(const std::string& text) {
  Kanata k;
  std::istringstream in(text);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    std::string x;
    while (std::getline(ls, x, '\t'))
      f.push_back(x);
    rows.push_back(f);
  }
  if (rows.size() < 2) return k;
  k.header = rows[0];
  for (std::size_t i = 2; i < rows.size(); ++i) {
    const auto& f = rows[i];
    if (f[0] == "C") {
      if (std::stoll(f[1]) <= 0) k.time_ordered = false;
      continue;
    }
    const std::uint64_t id = std::stoull(f[1]);
    if (f[0] == "I") {
      k.started.insert(id);
      continue;
    }
    if (!k.started.count(id) || k.retired.count(id)) k.ids_known = false;
    if (f[0] == "R") k.retired.insert(id);
    if (f[0] == "S" && f[2] == "0") ++k.stage_starts[f[3]];
    if (f[0] == "S" && f[2] == "1") ++k.lane1;
  }
  return k;
}

std::string pipeview(const Recorded& r, PipeviewUnit u, CycleWindow w = {}) {
  std::ostringstream os;
  const Pipeview p(r.rep, r.rec, w, u);
  p.write(os);
  const std::string text = os.str();
  EXPECT_EQ(std::uint64_t(std::count(text.begin(), text.end(), '\n')), p.lines());
  return text;
}

// The tiny scene (trace_test.cpp derives it): 2 triangles, both set up; 20 quads, all live.
// Triangles: each is one instruction that reaches every stage; quads: 20 instructions from
// coverage to rop, one job per stage each.
TEST(Pipeview, TinySceneTrianglesAndQuads) {
  const Recorded r = record_scene(fxr::test::tiny_scene("flat"));
  Kanata t = parse_kanata(pipeview(r, PipeviewUnit::Triangle));
  EXPECT_EQ(t.header, (std::vector<std::string>{"Kanata", "0004"}));
  EXPECT_TRUE(t.time_ordered);
  EXPECT_TRUE(t.ids_known);
  EXPECT_EQ(t.started.size(), 2u);
  EXPECT_EQ(t.retired, t.started);
  for (const StageResult& s : r.rep.stages)
    EXPECT_EQ(t.stage_starts[s.name], 2u) << s.name;

  Kanata q = parse_kanata(pipeview(r, PipeviewUnit::Quad));
  EXPECT_EQ(q.header, (std::vector<std::string>{"Kanata", "0004"}));
  EXPECT_TRUE(q.time_ordered);
  EXPECT_TRUE(q.ids_known);
  EXPECT_EQ(q.started.size(), 20u);
  EXPECT_EQ(q.retired, q.started);
  for (const char* s : {"coverage", "depth", "rop"})
    EXPECT_EQ(q.stage_starts[s], 20u) << s;
  EXPECT_EQ(q.stage_starts.count("setup"), 0u);
}

// Stalls on lane 1: the producer of the slow-consumer chain is stalled in cycles 2-3 and 5-6
// while it works for items 2 and 3 (SlowConsumerCycleByCycleByHand).
TEST(Pipeview, StallsOnLaneOneByHand) {
  const Recorded r = record_chain(
      {StageSpec{"fast", 1, 0, jobs(4, 1, 1)}, StageSpec{"slow", 1, 1, jobs(4, 3, 0)}});
  const std::string log = pipeview(r, PipeviewUnit::Triangle);
  const Kanata k = parse_kanata(log);
  EXPECT_EQ(k.started.size(), 4u);
  EXPECT_EQ(k.retired, k.started);
  EXPECT_EQ(k.lane1, 2u);
  EXPECT_NE(log.find("S\t2\t1\tstall"), std::string::npos) << log;
  EXPECT_NE(log.find("S\t3\t1\tstall"), std::string::npos) << log;
  // A window of cycles 10..12 meets only the last item (in slow from 10 to 12).
  const Kanata w = parse_kanata(pipeview(r, PipeviewUnit::Triangle, {10, 13}));
  EXPECT_EQ(w.started.size(), 1u);
}

// ---- utilization CSV ---------------------------------------------------------------------

TEST(UtilizationCsv, RowsAddUpToTheCounters) {
  const Recorded r = record_scene(fxr::test::tiny_scene("gouraud"));
  const std::uint64_t N = 16;
  const Csv c = utilization_csv(r, N);
  const std::vector<std::string>& head = c.head;
  ASSERT_EQ(head.size(), 2 + 3 * r.rep.stages.size());
  EXPECT_EQ(head[2], r.rep.stages[0].name + ".busy");
  std::vector<double> sum(head.size(), 0.0);
  std::uint64_t rows = 0, cycles = 0;
  for (const std::vector<double>& v : c.rows) {
    ASSERT_EQ(v.size(), head.size());
    EXPECT_EQ(std::uint64_t(v[0]), rows * N);
    cycles += std::uint64_t(v[1]);
    for (std::size_t i = 2; i < v.size(); ++i)
      sum[i] += v[i] * v[1];  // back to cycles (6 decimals of a fraction of <= 16 cycles: exact)
    ++rows;
  }
  EXPECT_EQ(rows, utilization_rows(r.rep, N));
  EXPECT_EQ(cycles, r.rep.cycles);
  for (std::size_t s = 0; s < r.rep.stages.size(); ++s) {
    EXPECT_NEAR(sum[2 + 3 * s], double(r.rep.stages[s].busy), 1e-3);
    EXPECT_NEAR(sum[3 + 3 * s], double(r.rep.stages[s].stalled), 1e-3);
    EXPECT_NEAR(sum[4 + 3 * s], double(r.rep.stages[s].starved), 1e-3);
  }
}

// ---- the CLI -----------------------------------------------------------------------------

class CliTraces : public fxr::test::TempDirTest {
 protected:
  CliTraces() : TempDirTest("fxr_cli_traces_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    write("tiny.json", fxr::test::tiny_scene("flat"));
  }
  RunResult render(const std::string& extra) const {
    return fxr::test::run_fxraster("render " + path("tiny.json") + " -o " + path("out") + " " +
                                   extra);
  }
};

TEST_F(CliTraces, WritesTheThreeFilesAndLeavesTheTimingSectionAlone) {
  RunResult r = render("--timing");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream s0(path("out/tiny.stats.json"));
  const nlohmann::json plain = nlohmann::json::parse(s0)["timing"];
  r = render("--timing --timing-trace " + path("t/trace.json") + " --timing-pipeview " +
             path("t/p.log") + " --timing-pipeview-unit quad --timing-utilization " +
             path("t/u.csv") + " --timing-utilization-window 8");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream s1(path("out/tiny.stats.json"));
  EXPECT_EQ(nlohmann::json::parse(s1)["timing"], plain);
  std::ifstream t(path("t/trace.json"));
  const nlohmann::json j = nlohmann::json::parse(t);
  EXPECT_GT(j["traceEvents"].size(), 0u);
  EXPECT_TRUE(fs::exists(path("t/p.log")));
  EXPECT_TRUE(fs::exists(path("t/u.csv")));
}

// Each case: the arguments ("@/" stands for the test's directory) and what the message says.
struct OptionCase {
  const char* args;
  const char* message;
};

class CliTraceOptions : public CliTraces, public testing::WithParamInterface<OptionCase> {};

std::string expand(std::string s, const std::string& dir) {
  for (std::size_t i; (i = s.find("@/")) != std::string::npos;)
    s.replace(i, 2, dir + "/");
  return s;
}

TEST_P(CliTraceOptions, ErrorsNameTheOptionExitTwoAndWriteNothing) {
  const std::string dir = dir_.string();
  const std::string args = expand(GetParam().args, dir), message = expand(GetParam().message, dir);
  const RunResult r = render(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out")) << args;
  EXPECT_FALSE(fs::exists(dir_ / "a.json") || fs::exists(dir_ / "a.log") ||
               fs::exists(dir_ / "a.csv"))
      << args;
  std::ifstream in(path("tiny.json"));  // an input refused as an output is untouched
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, fxr::test::tiny_scene("flat"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliTraceOptions,
    testing::Values(
        OptionCase{"--timing-trace @/a.json", "--timing-trace: needs --timing"},
        OptionCase{"--timing-pipeview @/a.log", "--timing-pipeview: needs --timing"},
        OptionCase{"--timing-utilization @/a.csv", "--timing-utilization: needs --timing"},
        OptionCase{"--timing --timing-window 0:10", "--timing-window: needs --timing-trace"},
        OptionCase{"--timing --timing-trace @/a.json --timing-window 10:5",
                   "--timing-window: LAST (5) must be above FIRST (10)"},
        OptionCase{"--timing --timing-trace @/a.json --timing-window x:5",
                   "--timing-window (FIRST): expected an integer"},
        OptionCase{"--timing --timing-trace @/a.json --timing-window 100000:100001",
                   "--timing-window: the first cycle 100000 is not inside the frame"},
        OptionCase{"--timing --timing-pipeview @/a.log --timing-pipeview-unit pixel",
                   "--timing-pipeview-unit: unknown value 'pixel'"},
        OptionCase{"--timing --timing-pipeview-unit quad",
                   "--timing-pipeview-unit: needs --timing-pipeview"},
        OptionCase{"--timing --timing-utilization @/a.csv --timing-utilization-window 0",
                   "--timing-utilization-window: expected an integer in [1, 1000000000]"},
        OptionCase{"--timing --timing-utilization-window 8",
                   "--timing-utilization-window: needs --timing-utilization"},
        OptionCase{"--timing --timing-trace @/tiny.json", "--timing-trace: "},
        OptionCase{"--timing --timing-pipeview @/out/tiny.stats.json",
                   "--timing-pipeview: '@/out/tiny.stats.json' is also another output"}));

// A failure while staging (here the utilization file's destination is a directory) leaves none
// of the run's files: not the images, not stats.json, not the other traces.
TEST_F(CliTraces, AFailedRunLeavesNoneOfTheFiles) {
  fs::create_directories(dir_ / "u.csv");
  const RunResult r = render("--timing --timing-trace " + path("t.json") + " --timing-pipeview " +
                             path("p.log") + " --timing-utilization " + path("u.csv"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("u.csv"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_FALSE(fs::exists(dir_ / "t.json"));
  EXPECT_FALSE(fs::exists(dir_ / "p.log"));
  for (const auto& e : fs::directory_iterator(dir_))  // no temporaries either
    EXPECT_TRUE(e.path().filename() == "tiny.json" || e.path().filename() == "u.csv") << e.path();
}

}  // namespace
