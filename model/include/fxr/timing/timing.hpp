// fxr/timing/timing.hpp — the cycle-approximate timing model of the whole raster unit
// (docs/timing.md). It runs only when asked, over the work trace the functional model recorded
// (fxr/timing/trace.hpp), and never changes the functional result.
//
// The unit is an in-order chain of stages
//   vertex -> clip -> setup -> tile_walk -> coverage -> depth -> interp -> texture -> shade -> rop
// (texture and shade only in a pass with fragment programs, interp only when something was
// interpolated, no rop in a shadow depth pass, no vertex/clip for window-space input). Each
// stage has a FIFO in front of it (depth in items), a latency and a cost per job in cycles that
// the TimingConfig's rates turn the traced work into. The simulation is cycle-stepped and
// deterministic (integers only):
//   - a stage works on one job at a time; a job takes `work` cycles and hands `children` items
//     to the next stage, child j once work_done * children >= (j + 1) * work, at most one per
//     cycle; a job that `pops` first takes an item from its input FIFO, which must have arrived;
//   - an item handed over in cycle c reserves a FIFO slot at once (credit flow control) and can
//     be taken from cycle c + latency on; a full FIFO stalls the producer (backpressure);
//   - within a cycle the stages are visited from the last to the first, so a slot freed by a pop
//     is usable by the producer in the same cycle;
//   - a stage's job may wait for a job of a stage further down (StageSpec::wait_stage /
//     wait_for): it starts only once that job has finished in an earlier cycle (a result fed
//     back, e.g. the tile classifier's verdict on a parent tile before its children are tested);
//     the cycles it waits count as starved;
//   - the frame ends when the last job's result is valid: its last cycle + its stage's latency.
// N one-cycle jobs through one stage of latency L take L + N - 1 cycles (unit_timing.hpp's
// definition). Every cycle of every stage is busy (a job made progress), stalled (its job could
// only hand over an item and the FIFO downstream was full), starved (waiting for input) or idle
// (all its jobs done).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fxr/timing/logic_depth.hpp"
#include "fxr/timing/memory.hpp"
#include "fxr/timing/trace.hpp"
#include "fxr/timing/unit_timing.hpp"

namespace fxr::timing {

// ---- the engine --------------------------------------------------------------------------

struct Job {
  std::uint32_t work = 0;      // cycles of work (0: a pass-through that still takes its cycle)
  std::uint32_t children = 0;  // items handed to the next stage
  bool pops = true;            // takes one item from the input FIFO when it starts
};

struct StageSpec {
  StageSpec() = default;
  StageSpec(std::string n, int lat, int fifo, std::vector<Job> j,
            std::shared_ptr<const MemPort> mem = nullptr)
      : name(std::move(n)),
        latency(lat),
        fifo_depth(fifo),
        jobs(std::move(j)),
        memory(std::move(mem)) {}
  std::string name;
  int latency = 1;     // >= 1: an item handed over in cycle c is usable in cycle c + latency
  int fifo_depth = 0;  // the FIFO in front of the stage (>= 1); ignored for the first stage,
                       // which reads the command stream
  std::vector<Job> jobs;
  // The stage's port to memory (null: none), one MemJob per job (fxr/timing/memory.hpp). A job
  // issues its requests one per cycle from its first cycle, a fill only while fewer than the
  // port's MSHRs are outstanding; it hands over its items only after its last request, and an
  // item (or, in the last stage, the result) is valid no earlier than the fill it needs returns.
  std::shared_ptr<const MemPort> memory;
  // Dependencies on a stage further down the chain (wait_stage > this stage's index): job j
  // starts only once job wait_for[j] - 1 of that stage has finished in an earlier cycle
  // (wait_for[j] == 0: no dependency). Empty: none at all.
  int wait_stage = -1;
  std::vector<std::uint32_t> wait_for;
};

// The one memory behind every port: requests are served in issue order, each taking bytes /
// bytes_per_cycle cycles of transfer (kept exactly, in bytes); a fill's data returns `latency`
// cycles after its transfer ends; a write-back is done when its transfer ends.
struct MemoryChannel {
  int bytes_per_cycle = 32;
  int latency = 100;
};

struct StageResult {
  std::string name;
  std::uint64_t jobs = 0, work = 0;  // jobs run, sum of their work cycles
  std::uint64_t busy = 0, starved = 0, stalled = 0, idle = 0;
  std::uint64_t memory = 0;  // stalled on memory: a fill waiting for a free MSHR
  int latency = 0, fifo_depth = 0, fifo_high_water = 0;
  double utilization(std::uint64_t cycles) const {
    return cycles ? double(busy) / double(cycles) : 0.0;
  }
};

// A cache's counters and the memory's, for a pass or summed over the frame.
struct CacheResult {
  std::string name;  // "depth", "color", "texture"
  CacheStats stats;
  int mshrs = 0, mshr_high_water = 0;
};
struct MemoryResult {
  bool enabled = false;
  int bytes_per_cycle = 0;
  std::uint64_t bytes_read = 0, bytes_written = 0;
  std::uint64_t transfer_cycles() const {  // the cycles the memory moved data
    return bytes_per_cycle ? (bytes_read + bytes_written + std::uint64_t(bytes_per_cycle) - 1) /
                                 std::uint64_t(bytes_per_cycle)
                           : 0;
  }
  double utilization(std::uint64_t cycles) const {
    return cycles && bytes_per_cycle
               ? double(bytes_read + bytes_written) / (double(bytes_per_cycle) * double(cycles))
               : 0.0;
  }
};

struct ChainResult {
  std::uint64_t cycles = 0;  // the frame (or pass): last result valid, dirty lines written back
  std::vector<StageResult> stages;
  int bottleneck = -1;  // the stage with the most busy cycles (the first of equals); -1: none
  std::vector<CacheResult> caches;  // the ports', in stage order
  MemoryResult memory;
  // The memory, not a stage, limits the chain: its transfer cycles are at least the busiest
  // stage's busy cycles plus memory stalls, or that stage was stalled on memory more than busy.
  bool memory_bound = false;
};

// What one stage did in each cycle (docs/timing.md, "Traces"). Per cycle, a stage with a job is
// busy when the job's remaining unimpeded need max(work - done, children - handed over) (at its
// start: max(1, work, children)) fell in that cycle, stalled when it did not (a hand-over refused
// by a full FIFO downstream); so the busy cycles of a job are exactly max(1, work, children),
// the engine's count.
enum class StageState : std::uint8_t { Idle, Starved, Busy, Stalled, Memory };
const char* name(StageState s);

struct StateRun {
  std::uint64_t start = 0, length = 0;  // cycles [start, start + length) of the chain
  StageState state = StageState::Idle;
};

struct FifoSample {
  std::uint64_t cycle = 0;      // the cycle at whose end the occupancy changed
  std::uint32_t occupancy = 0;  // slots held (credits used: items in flight and waiting)
};

struct JobSpan {
  std::uint64_t first = 0, last = 0;  // the cycles the job was in the stage, inclusive
};

struct StageRecording {
  std::vector<StateRun> runs;    // maximal runs covering [0, chain cycles), in order
  std::vector<FifoSample> fifo;  // the FIFO in front of the stage: its changes (empty before)
  std::vector<JobSpan> jobs;     // per job, in order
  std::vector<std::uint64_t> handovers;  // the cycle of each item handed to the next stage
};

// A memory transfer (a fill or a write-back) in byte-time: the channel moved bytes [begin, end)
// of its timeline, cycle c holding bytes [c B, (c + 1) B) for B bytes per cycle.
struct Transfer {
  std::uint64_t begin = 0, end = 0;
  bool write = false;
};

struct ChainRecording {
  std::vector<StageRecording> stages;
  std::vector<Transfer> transfers;  // in issue order (flushes last)
};

// Throws std::invalid_argument when the stages do not fit together: a latency or FIFO depth
// below 1, or a stage's children not matching the jobs that pop in the next stage. The last
// stage's children leave the unit (no FIFO). With `rec`, also what every stage did in every cycle
// (a separate instantiation of the loop: without it nothing is recorded and nothing is tested
// per cycle); the result is the same either way.
// The memory_bound rule of ChainResult over stages and the memory's counters (a pass's or a
// frame's).
bool memory_limits(const std::vector<StageResult>& stages, const MemoryResult& memory);

// With `memory`, the stages' ports issue into it (without it a port is an error).
ChainResult simulate_chain(const std::vector<StageSpec>& stages, ChainRecording* rec = nullptr,
                           const MemoryChannel* memory = nullptr);

// ---- the tile sequencer ------------------------------------------------------------------

// A test in the order a pipelined tile sequencer issues a triangle's tile tests (docs/timing.md,
// "The tile sequencer"): `test` indexes the walk-order (depth-first) tests, `parent` is 1 + the
// position in this order of the partial tile whose children the test belongs to (0: a top-level
// tile).
struct SequencedTest {
  std::uint32_t test = 0;
  std::uint32_t parent = 0;
};

// The sequencer issues one test per slot from the generator on top of its stack (the top-level
// tiles first); a test of a partial tile above the last level (WalkOutcome::Descend) pushes its
// children's generator on top `delay` slots after its own issue (its classifier result), so the
// children interrupt the siblings issued meanwhile; with the stack empty and a result pending
// the slot passes unused. delay 1 gives the walk's depth-first order. `tests`: one triangle's
// tests in walk order (fxr::rasterize's depth-first recursion); throws std::invalid_argument
// when they are not a depth-first walk (a level below the first that follows no Descend).
void sequencer_order(std::span<const WalkTest> tests, int delay, std::vector<SequencedTest>& out);

// ---- the configuration -------------------------------------------------------------------

// Every default is argued in docs/timing.md ("Configuration"). Rates are integers: work is
// converted to whole cycles per job by ceil(units / rate).
struct TimingConfig {
  double clock_mhz = 1000;  // frame time = cycles / clock_mhz microseconds
  struct Vertex {
    int cycles_per_vertex = 4;    // transform (model-view-projection, normal, attributes)
    int cycles_per_lighting = 4;  // one vertex-lighting evaluation
    int latency = 8;
  } vertex;
  struct Clip {
    int cycles_per_triangle = 1;  // outcode test: trivially accepted or culled
    int cycles_per_clipped = 8;   // extra per triangle that crosses a plane
    int latency = 4;
    int fifo = 8;
  } clip;
  struct Setup {
    int cycles_per_triangle = 2;   // snap, edges, bounding box, depth plane
    int cycles_per_dropped = 1;    // zero-area, culled, outside, out of range
    int attributes_per_cycle = 4;  // attribute plane setup, channels per cycle
    int latency = 8;
    int fifo = 8;
  } setup;
  struct TileWalk {
    std::vector<int> tiles_per_cycle{1, 4};  // per level; the last entry repeats for deeper ones
    int latency = 2;                         // at the default precision's widths (see Logic)
    bool latency_from_widths = true;         // false: `latency` at every precision
    int fifo = 4;
    // Cycles from a partial tile's test to its children's first test (a pipelined tile
    // evaluator: its latency + 1); a triangle's first tile group takes at least this per level it
    // descends. 0: not modelled (the children are tested at once). Not used by the tile
    // sequencer (tile_jobs with the walk's tests in the trace), whose dependencies replace it.
    int descend_latency = 0;
    // true: a streaming tile sequencer (docs/timing.md, "The tile sequencer"): one walk job per
    // tile test in the sequencer's order (a descended tile's children after its result, the
    // latency's cycles later), through a tile classifier of latency - 1 pipeline stages (stage
    // tile_class, one test each), which hands the coverage unit one job per tile (each accepted
    // tile and each partial tile of the last level, the coverage FIFO holding tiles); one test per
    // cycle (tiles_per_cycle is not used). A trace without the walk's tests (built by hand) falls
    // back to one walk job per tile cut at TileGroupWork::first_emit. false: one job per
    // top-level tile group.
    bool tile_jobs = false;
  } tile_walk;
  struct Coverage {
    int latency = coverage_quad_timing().latency;  // at the default precision's widths
    bool latency_from_widths = true;
    int initiation_interval = coverage_quad_timing().initiation_interval;  // cycles per quad
    int units = 1;  // quad evaluators side by side (quads per initiation interval)
    int fifo = 4;
  } coverage;
  struct Depth {
    int units = 4;  // depth units side by side (pixels per initiation interval)
    int latency = depth_unit_timing().latency;  // at the default precision's widths
    bool latency_from_widths = true;
    int initiation_interval = depth_unit_timing().initiation_interval;
    int fifo = 8;
  } depth;
  struct Interp {
    int pixels_per_cycle = 4;         // barycentric lanes
    int channels_per_cycle = 32;      // attribute channels per cycle, all lanes together
    int latency = 4;                  // barycentric products and attribute sums; + the reciprocal
    bool latency_from_widths = true;  // (the reciprocal's: unless reciprocal_latency is given)
    int reciprocal_units = 4;         // reciprocal units, one per lane (perspective only)
    std::optional<int> reciprocal_latency;  // default reciprocal_timing(recip_iterations)
    std::optional<int> reciprocal_ii;       // default reciprocal_timing(...).initiation_interval
    bool reciprocal_pipelined = true;       // false: II = the reciprocal's latency
    int fifo = 16;
  } interp;
  struct Texture {
    int taps_per_cycle = 16;  // texel reads per cycle: one bilinear sample per pixel of a quad
    int latency = 16;         // at the default precision's filter widths
    bool latency_from_widths = true;
    int fifo = 16;
  } texture;
  struct Shade {
    int lanes = 4;             // pixels per cycle; each live pixel costs 1 cycle of its lane plus:
    int cycles_per_light = 1;  // per light term (Phong)
    int cycles_per_perturbation = 1;  // per bump / normal-map perturbation
    int cycles_per_reflection = 1;    // per environment reflection or skybox direction
    int latency = 8;
    int fifo = 16;
  } shade;
  struct Rop {
    int pixels_per_cycle = 4;  // colour writes per cycle
    int latency = 2;
    int fifo = 16;
  } rop;

  // The logic-depth model (fxr/timing/logic_depth.hpp, docs/timing.md "Logic depth"): a stage
  // whose latency_from_widths is true (the reciprocal: whose reciprocal_latency is not given)
  // takes its latency at the default precision plus ceil(extra levels / levels_per_cycle).
  struct Logic {
    int levels_per_cycle = 9;  // the RTL coverage and depth units: ceil(26 / 3), ceil(53 / 6)
  } logic;

  // The memory system (fxr/timing/memory.hpp, docs/timing.md "Memory"): the depth, colour and
  // texture caches and the one memory behind them. enabled false: today's ideal on-chip memory.
  MemoryConfig memory;

  // The reciprocal unit as the interpolator uses it for `iterations` Newton-Raphson steps at the
  // default precision's widths.
  UnitTiming reciprocal(int iterations) const;
};

// The latencies of the stages the precision sizes, resolved for one precision (the pass's).
struct StageLatencies {
  int tile_walk = 0, coverage = 0, depth = 0;
  int interp = 0;  // without the reciprocal
  int texture = 0;
  UnitTiming reciprocal;   // p.recip_iterations steps; II = latency when not pipelined
  UnitLevels levels;       // unit_levels(p)
  UnitLevels calibration;  // unit_levels(calibration_precision(p))
};
// Throws ConfigError when `p` is out of range (derive_budgets).
StageLatencies stage_latencies(const TimingConfig& c, const PrecisionConfig& p);

// Strict JSON: every key optional with the default above; an unknown key, a wrong type or a value
// out of range is a ConfigError naming the key path and the file and line (or the override).
// `overrides` are KEY=VALUE with a dotted KEY (e.g. interp.reciprocal_units=4), VALUE JSON or a
// string, applied before validation.
TimingConfig parse_timing_config(const std::string& json_text, const std::string& source,
                                 const std::vector<std::string>& overrides = {});
TimingConfig load_timing_config(const std::string& path,
                                const std::vector<std::string>& overrides = {});
// The defaults with overrides only (no file).
TimingConfig timing_config_from_overrides(const std::vector<std::string>& overrides);
// Every key with its value (reciprocal_latency / reciprocal_ii: null when derived).
nlohmann::ordered_json timing_config_to_json(const TimingConfig& c);

// ---- the model ---------------------------------------------------------------------------

// The stages and jobs of one traced pass under a configuration. Throws std::invalid_argument for
// an inconsistent trace.
// With `map` (and cfg.memory.enabled) the depth, texture and rop stages get their memory ports.
std::vector<StageSpec> build_stages(const TimingConfig& cfg, const PassTrace& pass,
                                    const AddressMap* map = nullptr);

struct PassTiming {
  std::string name;
  ChainResult chain;
};

struct TimingReport {
  double clock_mhz = 1000;
  std::uint64_t cycles = 0;  // the frame: the passes back to back
  std::vector<PassTiming> passes;
  std::vector<StageResult> stages;  // summed over the passes (absent in a pass: idle)
  int bottleneck = -1;              // index into stages
  std::vector<CacheResult> caches;  // summed over the passes by cache (depth, color, texture)
  MemoryResult memory;
  bool memory_bound = false;  // the frame's bottleneck is the memory (see ChainResult)
  double frame_time_us() const { return clock_mhz > 0 ? double(cycles) / clock_mhz : 0.0; }
};

// The recording of a whole frame: per pass its stages (with their jobs) and what they did.
struct PassRecording {
  std::string name;
  std::uint64_t offset = 0;  // the pass's first cycle in the frame
  std::vector<StageSpec> stages;
  ChainRecording chain;
};
struct FrameRecording {
  std::vector<PassRecording> passes;
};

// Passes run back to back: a shadow pass must finish before the main pass samples its map. With
// `rec`, the per-cycle recording of every pass (the report is the same either way).
TimingReport run_timing(const TimingConfig& cfg, const WorkTrace& trace,
                        FrameRecording* rec = nullptr);

nlohmann::ordered_json timing_to_json(const TimingReport& r, const TimingConfig& cfg);
// The frame's bottleneck: "memory" when memory_bound, else the busiest stage's name; "" for none.
std::string bottleneck_name(const TimingReport& r);
// The lines the CLI prints (each starting with two spaces, ending with a newline).
std::string timing_summary(const TimingReport& r);
// One line per stage of the configuration: rate, latency, FIFO (fxraster info --timing), at the
// default precision with `recip_iterations` steps, or at precision `p`, where a second table
// lists each unit's logic levels, its calibration levels and the latency they give.
std::string timing_stage_table(const TimingConfig& cfg, int recip_iterations);
std::string timing_stage_table(const TimingConfig& cfg, const PrecisionConfig& p);

}  // namespace fxr::timing
