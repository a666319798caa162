// The raster unit's stages built from a traced pass (fxr/timing/timing.hpp, docs/timing.md
// "Stages"), the frame report and its JSON / text forms.
#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include "fxr/timing/timing.hpp"

namespace fxr::timing {
namespace {

std::uint32_t ceil_div(std::uint64_t a, std::uint64_t b) {
  return std::uint32_t((a + b - 1) / b);
}

// Set bits of a 4-bit mask, from a table (without -mpopcnt __builtin_popcount is a libgcc call).
int popcount4(std::uint8_t m) {
  static constexpr std::uint8_t kBits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  return kBits[m & 0xFu];
}

// part i of `total` spread over n parts as evenly as integers allow (the parts sum to total).
std::uint64_t share(std::uint64_t total, std::uint64_t i, std::uint64_t n) {
  return (i + 1) * total / n - i * total / n;
}

int tiles_per_cycle(const TimingConfig& c, std::size_t level) {
  const std::vector<int>& t = c.tile_walk.tiles_per_cycle;
  return t.empty() ? 1 : t[std::min(level, t.size() - 1)];
}

[[noreturn]] void bad_trace(const PassTrace& p, const std::string& what) {
  throw std::invalid_argument("timing: pass " + p.name + ": inconsistent trace: " + what);
}

std::vector<Job> vertex_jobs(const TimingConfig& c, const PassTrace& p) {
  const std::size_t n = p.clip.size();
  std::vector<Job> jobs(n);
  const std::uint64_t cpv = std::uint64_t(c.vertex.cycles_per_vertex);
  if (p.objects.empty()) {  // a raw triangle list: three vertices per triangle
    for (Job& j : jobs)
      j.work = std::uint32_t(3 * cpv);
  } else {
    std::size_t t = 0;
    for (const ObjectWork& o : p.objects) {
      if (t + o.triangles > n) bad_trace(p, "objects have more triangles than clip records");
      for (std::uint64_t i = 0; i < o.triangles; ++i)
        jobs[t + i].work = std::uint32_t(share(o.vertices * cpv, i, o.triangles));
      t += std::size_t(o.triangles);
    }
    if (t != n) bad_trace(p, "objects have fewer triangles than clip records");
  }
  const std::uint64_t lighting = p.lit_evaluations * std::uint64_t(c.vertex.cycles_per_lighting);
  for (std::size_t i = 0; i < n; ++i) {
    jobs[i].work += std::uint32_t(share(lighting, i, n));
    jobs[i].children = 1;
  }
  return jobs;
}

std::vector<Job> clip_jobs(const TimingConfig& c, const PassTrace& p) {
  std::vector<Job> jobs;
  jobs.reserve(p.clip.size());
  for (const ClipWork& w : p.clip) {
    Job j;
    j.work = std::uint32_t(c.clip.cycles_per_triangle);
    if (w.outcome == ClipOutcome::Clipped) j.work += std::uint32_t(c.clip.cycles_per_clipped);
    j.children = w.outputs;
    jobs.push_back(j);
  }
  return jobs;
}

std::vector<Job> setup_jobs(const TimingConfig& c, const PassTrace& p, const UnitTiming& recip) {
  std::vector<Job> jobs;
  jobs.reserve(p.setup.size());
  for (const SetupWork& w : p.setup) {
    Job j;
    if (w.outcome == SetupOutcome::Accepted) {
      j.work = std::uint32_t(c.setup.cycles_per_triangle);
      if (w.attributes > 0) {
        j.work += ceil_div(w.attributes, std::uint64_t(c.setup.attributes_per_cycle));
        // Affine: the divisor sum(E) = 2 * area is constant, one reciprocal per triangle here.
        if (!p.perspective) j.work += std::uint32_t(recip.initiation_interval);
      }
      j.children = 1;
    } else {
      j.work = std::uint32_t(c.setup.cycles_per_dropped);
    }
    jobs.push_back(j);
  }
  return jobs;
}

// A streaming walk hands each tile over as it finds it, and its tests stop while the tile waits
// for room in the coverage FIFO: the group's job becomes one job per tile for coverage (the tests
// up to and including the tile's, then the hand-over) and one for the tests after the last. The
// group's work is shared in proportion to the tests (exact at one test per cycle); after a
// descent (`descended`), whose job covered the first tests, the work is that of the last ones. A
// tile's job takes at least one cycle (as the group's job took one cycle per hand-over).
void split_at_emits(const PassTrace& p, const TileGroupWork& w, const Job& j, bool descended,
                    std::vector<Job>& jobs) {
  if (std::size_t(w.first_emit) + w.emit_count > p.emits.size())
    bad_trace(p, "tile emits beyond the recorded ones");
  std::uint64_t tests = 0;
  for (const std::uint32_t t : w.tested)
    tests += t;
  std::uint64_t prev_pos = 0, prev_work = 0;
  for (std::uint32_t k = 0; k < w.emit_count; ++k) {
    const std::uint64_t pos = p.emits[w.first_emit + k];
    if (pos <= prev_pos || pos > tests) bad_trace(p, "tile emits out of order");
    const std::uint64_t share = descended ? (pos + j.work > tests ? pos + j.work - tests : 0)
                                          : (pos * j.work + tests - 1) / tests;
    const std::uint64_t work = std::max(prev_work + 1, share);
    jobs.push_back(Job{std::uint32_t(work - prev_work), 1, k == 0 && j.pops});
    prev_pos = pos;
    prev_work = work;
  }
  if (prev_work < j.work) jobs.push_back(Job{std::uint32_t(j.work - prev_work), 0, false});
}

std::vector<Job> walk_jobs(const TimingConfig& c, const PassTrace& p) {
  std::vector<Job> jobs;
  std::size_t g = 0;
  const std::size_t levels = std::min<std::size_t>(p.tile_levels.size(), kMaxTileLevels);
  for (const std::uint32_t n : p.walk_groups) {
    if (n == 0) {  // an empty bounding box: nothing tested
      jobs.push_back(Job{0, 0, true});
      continue;
    }
    for (std::uint32_t i = 0; i < n; ++i, ++g) {
      if (g >= p.groups.size()) bad_trace(p, "walk groups beyond the tile-group records");
      const TileGroupWork& w = p.groups[g];
      Job j;
      std::size_t deepest = 0;
      for (std::size_t l = 0; l < levels; ++l) {
        j.work += ceil_div(w.tested[l], std::uint64_t(tiles_per_cycle(c, l)));
        if (w.tested[l] > 0) deepest = l;
      }
      // The first group's descent: each level waits for its parent's test
      // (tile_walk.descend_latency), and no tile reaches the last level before; a job of its own
      // (the tests above the last level fill it), then the rest of the group's tests.
      bool descent = false;
      if (i == 0 && c.tile_walk.descend_latency > 0 && deepest > 0) {
        const std::uint32_t chain =
            std::uint32_t(deepest * std::size_t(c.tile_walk.descend_latency));
        jobs.push_back(Job{chain, 0, true});
        j.work = std::max<std::uint32_t>(
            {1, j.work > chain ? j.work - chain : 0,
             ceil_div(w.tested[deepest], std::uint64_t(tiles_per_cycle(c, deepest)))});
        descent = true;
      }
      // A tile job for the coverage unit when the group has quads or partial tiles of the last
      // level (the unit tests their quads even when none is covered: a triangle's tail).
      j.children = w.quads > 0 || w.partial_last > 0 ? 1 : 0;
      if (c.tile_walk.tile_jobs) {  // one per accepted tile and per partial last-level tile
        j.children = w.partial_last;
        for (std::size_t l = 0; l < levels; ++l)
          j.children += w.accepted[l];
      }
      j.pops = i == 0 && !descent;
      if (c.tile_walk.tile_jobs && j.children > 0 && w.emit_count == j.children) {
        split_at_emits(p, w, j, descent, jobs);
      } else {
        jobs.push_back(j);
      }
    }
  }
  if (g != p.groups.size()) bad_trace(p, "tile-group records not claimed by a triangle");
  return jobs;
}

// The tile sequencer's jobs (tile_walk.tile_jobs with the walk's tests recorded; docs/timing.md,
// "The tile sequencer"): the tile classifier is an in-order pipeline of K = tile_walk latency - 1
// stages (at least 1), each holding one test, followed by one cycle into the tile FIFO. The walk
// issues one test per cycle in the sequencer's order, each a job handing the test to the
// classifier (latency K, its FIFO the K stages); the classifier takes one test per cycle and
// hands an accepted tile or a partial last-level tile to the coverage FIFO (latency 1), a refused
// hand-over holding the tests behind it. A test of a descended tile's children waits for its
// parent's classifier job; a triangle's first test (or an empty triangle) waits for the previous
// triangle's last test above the last level (the sequencer loads a triangle only with no
// descending test in flight). The coverage unit takes the tiles in that order.
struct SequencerStages {
  std::vector<Job> walk, classify, coverage;
  std::vector<std::uint32_t> wait_for;  // per walk job: 1 + the classifier job it waits for
};

int classifier_stages(int walk_latency) {
  return std::max(1, walk_latency - 1);
}

// Not inlined: build_stages' loop over the quads stays as compact as without it.
[[gnu::noinline]] SequencerStages sequencer_stages(const TimingConfig& c, const PassTrace& p,
                                                   int walk_latency) {
  SequencerStages out;
  const std::size_t levels = std::min<std::size_t>(p.tile_levels.size(), kMaxTileLevels);
  const int delay = classifier_stages(walk_latency) + 1;
  const std::uint64_t units = std::uint64_t(c.coverage.units);
  const auto cycles_of = [&](std::uint64_t slots) {
    return std::uint32_t((slots * std::uint64_t(c.coverage.initiation_interval) + units - 1) /
                         units);
  };
  out.walk.reserve(p.tests.size() + p.walk_tests.size());
  out.wait_for.reserve(p.tests.size() + p.walk_tests.size());
  out.classify.reserve(p.tests.size());
  std::vector<SequencedTest> seq;
  std::size_t first = 0;
  std::uint32_t last_upper = 0;  // 1 + the classifier job of the latest test above the last level
  for (const std::uint32_t n : p.walk_tests) {
    if (first + n > p.tests.size()) bad_trace(p, "tile tests beyond the recorded ones");
    if (n == 0) {  // an empty bounding box: nothing tested
      out.walk.push_back(Job{0, 0, true});
      out.wait_for.push_back(last_upper);
      continue;
    }
    try {
      sequencer_order(std::span<const WalkTest>(p.tests.data() + first, n), delay, seq);
    } catch (const std::invalid_argument& e) {
      bad_trace(p, e.what());
    }
    const auto base = std::uint32_t(out.classify.size());
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const WalkTest& t = p.tests[first + seq[k].test];
      if (t.level >= levels) bad_trace(p, "a tile test below the last level");
      out.walk.push_back(Job{1, 1, k == 0});
      out.wait_for.push_back(seq[k].parent ? base + seq[k].parent : k == 0 ? last_upper : 0);
      const bool to_coverage =
          t.outcome == WalkOutcome::Accept || t.outcome == WalkOutcome::Partial;
      out.classify.push_back(Job{1, to_coverage ? 1u : 0u, true});
      if (to_coverage) {
        const std::uint64_t q = std::uint64_t(p.tile_levels[t.level] / 2);
        out.coverage.push_back(Job{cycles_of(q * q), t.quads, true});
      }
      if (std::size_t(t.level) + 1 < levels) last_upper = base + std::uint32_t(k) + 1;
    }
    first += n;
  }
  if (first != p.tests.size()) bad_trace(p, "tile tests not claimed by a triangle");
  return out;
}

// The coverage unit takes one tile job per group with quads: it tests every quad of the group's
// partial last-level tiles and passes the quads of its accepted tiles through, one quad per
// initiation interval per quad evaluator (coverage.units of them side by side).
std::vector<Job> coverage_jobs(const TimingConfig& c, const PassTrace& p) {
  std::vector<Job> jobs;
  const std::size_t levels = std::min<std::size_t>(p.tile_levels.size(), kMaxTileLevels);
  for (const TileGroupWork& w : p.groups) {
    if (w.quads == 0 && w.partial_last == 0) continue;
    const std::uint64_t units = std::uint64_t(c.coverage.units);
    const auto cycles_of = [&](std::uint64_t slots) {
      return std::uint32_t((slots * std::uint64_t(c.coverage.initiation_interval) + units - 1) /
                           units);
    };
    if (c.tile_walk.tile_jobs) {  // the accepted tiles' quads, then the partial tiles' quads
      std::uint64_t full = 0;
      for (std::size_t l = 0; l < levels; ++l) {
        const std::uint64_t q = std::uint64_t(p.tile_levels[l] / 2);
        for (std::uint32_t k = 0; k < w.accepted[l]; ++k)
          jobs.push_back(Job{cycles_of(q * q), std::uint32_t(q * q), true});
        full += std::uint64_t(w.accepted[l]) * q * q;
      }
      const std::uint64_t ql = std::uint64_t(p.tile_levels[levels - 1] / 2);
      const std::uint64_t rest = w.quads - std::min<std::uint64_t>(full, w.quads);
      for (std::uint32_t k = 0; k < w.partial_last; ++k)
        jobs.push_back(
            Job{cycles_of(ql * ql), std::uint32_t(share(rest, k, w.partial_last)), true});
      continue;
    }
    std::uint64_t slots = 0;
    for (std::size_t l = 0; l < levels; ++l) {
      const std::uint64_t q = std::uint64_t(p.tile_levels[l] / 2);
      slots += std::uint64_t(w.accepted[l]) * q * q;
    }
    const std::uint64_t ql = std::uint64_t(p.tile_levels[levels - 1] / 2);
    slots += std::uint64_t(w.partial_last) * ql * ql;
    slots = std::max<std::uint64_t>(slots, w.quads);
    jobs.push_back(Job{cycles_of(slots), w.quads, true});
  }
  return jobs;
}

}  // namespace

void sequencer_order(std::span<const WalkTest> tests, int delay, std::vector<SequencedTest>& out) {
  out.clear();
  const std::size_t n = tests.size();
  if (n == 0) return;
  if (delay < 1) throw std::invalid_argument("sequencer_order: a delay below 1");
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  // The tree of the depth-first walk: per test its parent, first child and next sibling.
  std::vector<std::uint32_t> parent(n, kNone), first_child(n, kNone), next(n, kNone);
  std::array<std::uint32_t, kMaxTileLevels> path{}, last_child{};  // per level
  std::uint32_t last_top = kNone;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t l = tests[i].level;
    if (l >= std::size_t(kMaxTileLevels)) throw std::invalid_argument("a tile test's level");
    std::uint32_t& prev = l == 0 ? last_top : last_child[l - 1];
    if (l > 0) {
      const std::uint32_t p = path[l - 1];
      if (i == 0 || p == kNone || tests[p].outcome != WalkOutcome::Descend)
        throw std::invalid_argument("tile tests not in depth-first order");
      parent[i] = p;
      if (first_child[p] == kNone) prev = kNone;  // the first child of a new parent
      if (prev == kNone) first_child[p] = std::uint32_t(i);
    }
    if (prev != kNone) next[prev] = std::uint32_t(i);
    prev = std::uint32_t(i);
    path[l] = std::uint32_t(i);
    for (std::size_t d = l + 1; d < path.size(); ++d)
      path[d] = kNone;  // deeper levels belong to earlier subtrees
  }
  for (std::size_t i = 0; i < n; ++i)
    if (tests[i].outcome == WalkOutcome::Descend && first_child[i] == kNone)
      throw std::invalid_argument("a descended tile without children");
  // The sequencer, one slot at a time: the generators' stack (each the next test of its
  // siblings) and the descending tests in flight (results return in issue order).
  std::vector<std::uint32_t> stack{0}, position(n, 0);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> pending;  // (slot of the result, test)
  std::size_t head = 0;
  out.reserve(n);
  for (std::uint64_t slot = 0; !stack.empty() || head < pending.size(); ++slot) {
    if (!stack.empty()) {
      const std::uint32_t i = stack.back();
      position[i] = std::uint32_t(out.size());
      out.push_back(SequencedTest{i, parent[i] == kNone ? 0u : position[parent[i]] + 1u});
      if (next[i] != kNone) {
        stack.back() = next[i];
      } else {
        stack.pop_back();
      }
      if (tests[i].outcome == WalkOutcome::Descend)
        pending.emplace_back(slot + std::uint64_t(delay) - 1, i);
    }
    // A result at the end of this slot pushes the children's generator for the next one.
    if (head < pending.size() && pending[head].first == slot)
      stack.push_back(first_child[pending[head++].second]);
  }
  if (out.size() != n) throw std::invalid_argument("tile tests outside the walk's tree");
}

UnitTiming TimingConfig::reciprocal(int iterations) const {
  const UnitTiming unit = reciprocal_timing(iterations);
  UnitTiming r;
  r.latency = interp.reciprocal_latency.value_or(unit.latency);
  r.initiation_interval = interp.reciprocal_pipelined
                              ? interp.reciprocal_ii.value_or(unit.initiation_interval)
                              : r.latency;
  return r;
}

StageLatencies stage_latencies(const TimingConfig& c, const PrecisionConfig& p) {
  StageLatencies s;
  const PrecisionConfig cal = calibration_precision(p);
  s.levels = unit_levels(p);
  s.calibration = unit_levels(cal);
  const int lpc = c.logic.levels_per_cycle;
  const auto derive = [&](bool from_widths, int latency, int levels, int calibration) {
    return from_widths ? latency_from_levels(latency, levels, calibration, lpc) : latency;
  };
  s.tile_walk = derive(c.tile_walk.latency_from_widths, c.tile_walk.latency, s.levels.tile_walk,
                       s.calibration.tile_walk);
  s.coverage = derive(c.coverage.latency_from_widths, c.coverage.latency, s.levels.coverage,
                      s.calibration.coverage);
  s.depth =
      derive(c.depth.latency_from_widths, c.depth.latency, s.levels.depth, s.calibration.depth);
  s.interp =
      derive(c.interp.latency_from_widths, c.interp.latency, s.levels.interp, s.calibration.interp);
  s.texture = derive(c.texture.latency_from_widths, c.texture.latency, s.levels.texture,
                     s.calibration.texture);
  const UnitTiming unit = reciprocal_timing(p.recip_iterations);
  s.reciprocal.latency = c.interp.reciprocal_latency.value_or(
      latency_from_levels(unit.latency, s.levels.reciprocal, s.calibration.reciprocal, lpc));
  s.reciprocal.initiation_interval = c.interp.reciprocal_pipelined
                                         ? c.interp.reciprocal_ii.value_or(unit.initiation_interval)
                                         : s.reciprocal.latency;
  return s;
}

namespace {

// A configuration built in code bypasses the JSON checks: refuse what would divide by zero.
void check_config(const TimingConfig& c) {
  const int rates[] = {c.clip.cycles_per_triangle,
                       c.setup.cycles_per_triangle,
                       c.setup.cycles_per_dropped,
                       c.setup.attributes_per_cycle,
                       c.coverage.initiation_interval,
                       c.coverage.units,
                       c.depth.units,
                       c.depth.initiation_interval,
                       c.interp.pixels_per_cycle,
                       c.interp.channels_per_cycle,
                       c.interp.reciprocal_units,
                       c.texture.taps_per_cycle,
                       c.shade.lanes,
                       c.rop.pixels_per_cycle};
  const int costs[] = {c.vertex.cycles_per_vertex,      c.vertex.cycles_per_lighting,
                       c.clip.cycles_per_clipped,       c.shade.cycles_per_light,
                       c.shade.cycles_per_perturbation, c.shade.cycles_per_reflection};
  bool ok = c.interp.reciprocal_latency.value_or(1) >= 1 &&
            c.interp.reciprocal_ii.value_or(1) >= 1 && c.logic.levels_per_cycle >= 1;
  for (int r : rates)
    ok &= r >= 1;
  for (int r : costs)
    ok &= r >= 0;
  for (int t : c.tile_walk.tiles_per_cycle)
    ok &= t >= 1;
  if (!ok) throw std::invalid_argument("timing: a rate below 1 or a cost below 0 in TimingConfig");
  const int fifos[] = {c.clip.fifo,     c.setup.fifo, c.tile_walk.fifo,
                       c.coverage.fifo, c.depth.fifo, c.interp.fifo,
                       c.texture.fifo,  c.shade.fifo, c.rop.fifo};
  for (int f : fifos)
    if (f < 1) throw std::invalid_argument("timing: a FIFO depth below 1 in TimingConfig");
  const MemoryConfig& m = c.memory;
  if (m.bytes_per_cycle < 1 || m.latency < 0 || m.framebuffer_tile < 1)
    throw std::invalid_argument(
        "timing: memory bandwidth below 1, latency below 0 or tile below 1");
  for (const CacheConfig* k : {&m.depth_cache, &m.color_cache, &m.texture_cache}) {
    if (k->queue < 0) throw std::invalid_argument("timing: a cache queue below 0");
    CacheModel check(*k);  // throws for a bad shape or no MSHR
  }
}

}  // namespace

std::vector<StageSpec> build_stages(const TimingConfig& c, const PassTrace& p,
                                    const AddressMap* map) {
  check_config(c);
  if (p.tile_levels.empty() || p.tile_levels.size() > std::size_t(kMaxTileLevels))
    bad_trace(p, "tile levels");
  // The pass's widths; its own structural facts win over its precision block's.
  PrecisionConfig prec = p.precision;
  prec.tile_levels = p.tile_levels;
  prec.interpolation = p.perspective ? InterpMode::Perspective : InterpMode::Affine;
  prec.recip_iterations = p.recip_iterations;
  StageLatencies lat;
  try {
    lat = stage_latencies(c, prec);
  } catch (const ConfigError& e) {
    bad_trace(p, std::string("precision: ") + e.what());
  }
  const UnitTiming recip = lat.reciprocal;
  bool any_interp = false, any_attr = false, any_taps = false;
  for (const QuadWork& q : p.quads)
    any_interp |= q.interpolated > 0;
  for (const SetupWork& s : p.setup)
    any_attr |= s.outcome == SetupOutcome::Accepted && s.attributes > 0;
  for (const FragmentWork& f : p.fragments)
    any_taps |= f.taps() > 0;
  const bool any_program = !p.fragments.empty();

  std::vector<StageSpec> st;
  st.reserve(11);  // every stage (one allocation, before the jobs' large ones)
  if (p.has_front_end) {
    st.push_back({"vertex", c.vertex.latency, 0, vertex_jobs(c, p)});
    st.push_back({"clip", c.clip.latency, c.clip.fifo, clip_jobs(c, p)});
  }
  const int setup_latency = c.setup.latency + (!p.perspective && any_attr ? recip.latency : 0);
  st.push_back({"setup", setup_latency, c.setup.fifo, setup_jobs(c, p, recip)});
  if (c.tile_walk.tile_jobs && !p.walk_groups.empty() &&
      p.walk_tests.size() == p.walk_groups.size()) {
    // The tile sequencer and its classifier pipeline, from the walk's tests.
    const int k = classifier_stages(lat.tile_walk);
    SequencerStages q = sequencer_stages(c, p, lat.tile_walk);
    StageSpec walk{"tile_walk", k, c.tile_walk.fifo, std::move(q.walk)};
    walk.wait_stage = int(st.size()) + 1;
    walk.wait_for = std::move(q.wait_for);
    st.push_back(std::move(walk));
    st.push_back({"tile_class", std::max(1, lat.tile_walk - k), k, std::move(q.classify)});
    st.push_back({"coverage", lat.coverage, c.coverage.fifo, std::move(q.coverage)});
  } else {
    if (!p.walk_tests.empty() && p.walk_tests.size() != p.walk_groups.size())
      bad_trace(p, "tile tests recorded for some triangles only");
    st.push_back({"tile_walk", lat.tile_walk, c.tile_walk.fifo, walk_jobs(c, p)});
    st.push_back({"coverage", lat.coverage, c.coverage.fifo, coverage_jobs(c, p)});
  }

  StageSpec depth{"depth", lat.depth, c.depth.fifo, {}};
  StageSpec interp{"interp", lat.interp + (p.perspective ? recip.latency : 0), c.interp.fifo, {}};
  StageSpec texture{"texture", lat.texture, c.texture.fifo, {}};
  StageSpec shade{"shade", c.shade.latency, c.shade.fifo, {}};
  StageSpec rop{"rop", c.rop.latency, c.rop.fifo, {}};
  // One job per quad (depth) or per live quad (the rest), written in place (sized once).
  std::size_t live_quads = 0;
  for (const QuadWork& q : p.quads)
    live_quads += q.live ? 1 : 0;
  depth.jobs.resize(p.quads.size());
  if (any_interp) interp.jobs.resize(live_quads);
  if (any_taps) texture.jobs.resize(live_quads);
  if (any_program) shade.jobs.resize(live_quads);
  if (!p.depth_only) rop.jobs.resize(live_quads);
  Job* dj = depth.jobs.data();
  Job* ij = interp.jobs.data();
  Job* tj = texture.jobs.data();
  Job* sj = shade.jobs.data();
  Job* rj = rop.jobs.data();
  // The per-quad costs that depend on a pixel count (0..4) alone, as tables of the same
  // ceil_div()s (no division per quad).
  std::uint32_t depth_work[5], rop_work[5], interp_pixels[5];
  for (std::uint64_t n = 0; n <= 4; ++n) {
    depth_work[n] =
        ceil_div(n * std::uint64_t(c.depth.initiation_interval), std::uint64_t(c.depth.units));
    rop_work[n] = ceil_div(n, std::uint64_t(c.rop.pixels_per_cycle));
    interp_pixels[n] = ceil_div(n, std::uint64_t(c.interp.pixels_per_cycle));
    if (p.perspective)  // one reciprocal per interpolated pixel
      interp_pixels[n] =
          std::max(interp_pixels[n], ceil_div(n * std::uint64_t(recip.initiation_interval),
                                              std::uint64_t(c.interp.reciprocal_units)));
  }
  for (const QuadWork& q : p.quads) {
    *dj++ = Job{depth_work[popcount4(q.covered)], q.live ? 1u : 0u, true};
    if (!q.live) continue;
    const int live = popcount4(q.live);
    if (any_interp) {
      std::uint32_t iw = 0;
      if (q.interpolated > 0) {
        if (q.interpolated > 4) bad_trace(p, "a quad with more than 4 interpolated pixels");
        const std::uint64_t n = q.interpolated;
        iw = std::max(interp_pixels[n],
                      ceil_div(n * q.channels, std::uint64_t(c.interp.channels_per_cycle)));
      }
      *ij++ = Job{iw, 1, true};
    }
    const FragmentWork* f = q.fragment != kNoFragment ? &p.fragments.at(q.fragment) : nullptr;
    if (any_taps) {
      const std::uint32_t tw = f ? ceil_div(f->taps(), std::uint64_t(c.texture.taps_per_cycle)) : 0;
      *tj++ = Job{tw, 1, true};
    }
    if (any_program) {
      std::uint32_t sw = 0;
      if (f) {
        const std::uint64_t ops =
            std::uint64_t(live) +
            std::uint64_t(f->light_terms) * std::uint64_t(c.shade.cycles_per_light) +
            std::uint64_t(f->perturbations) * std::uint64_t(c.shade.cycles_per_perturbation) +
            std::uint64_t(f->reflections) * std::uint64_t(c.shade.cycles_per_reflection);
        sw = ceil_div(ops, std::uint64_t(c.shade.lanes));
      }
      *sj++ = Job{sw, 1, true};
    }
    if (!p.depth_only) *rj++ = Job{rop_work[live], 0, true};
  }
  if (map && c.memory.enabled) {
    auto port = [](MemPort p) -> std::shared_ptr<const MemPort> {
      if (p.empty()) return nullptr;
      return std::make_shared<const MemPort>(std::move(p));
    };
    depth.memory = port(depth_port(p, *map, c.memory));
    if (any_taps) texture.memory = port(texture_port(p, *map, c.memory));
    if (!p.depth_only) rop.memory = port(color_port(p, *map, c.memory));
    // The latency FIFO behind a cache: the next stage's FIFO grows by the cache's queue.
    StageSpec* order[] = {&depth, any_interp ? &interp : nullptr, any_taps ? &texture : nullptr,
                          any_program ? &shade : nullptr, p.depth_only ? nullptr : &rop};
    const std::pair<StageSpec*, int> caches[] = {{&depth, c.memory.depth_cache.queue},
                                                 {&texture, c.memory.texture_cache.queue}};
    for (const auto& [stage, queue] : caches) {
      if (!stage->memory) continue;
      bool after = false;
      for (StageSpec* next : order) {
        if (after && next) {
          next->fifo_depth += queue;
          break;
        }
        after = after || next == stage;
      }
    }
  }
  st.push_back(std::move(depth));
  if (any_interp) st.push_back(std::move(interp));
  if (any_taps) st.push_back(std::move(texture));
  if (any_program) st.push_back(std::move(shade));
  if (!p.depth_only) st.push_back(std::move(rop));
  for (Job& j : st.back().jobs)  // results leave the unit
    j.children = 0;
  return st;
}

TimingReport run_timing(const TimingConfig& cfg, const WorkTrace& trace, FrameRecording* rec) {
  TimingReport rep;
  rep.clock_mhz = cfg.clock_mhz;
  std::optional<AddressMap> map;
  const MemoryChannel channel{cfg.memory.bytes_per_cycle, cfg.memory.latency};
  if (cfg.memory.enabled) {
    map.emplace(trace.surfaces, cfg.memory);
    rep.memory.enabled = true;
    rep.memory.bytes_per_cycle = cfg.memory.bytes_per_cycle;
  }
  const AddressMap* const m = map ? &*map : nullptr;
  const MemoryChannel* const mem = map ? &channel : nullptr;
  for (const PassTrace& p : trace.passes) {
    PassTiming pt;
    pt.name = p.name;
    if (rec) {
      PassRecording pr;
      pr.name = p.name;
      pr.offset = rep.cycles;
      pr.stages = build_stages(cfg, p, m);
      pt.chain = simulate_chain(pr.stages, &pr.chain, mem);
      rec->passes.push_back(std::move(pr));
    } else {
      pt.chain = simulate_chain(build_stages(cfg, p, m), nullptr, mem);
    }
    rep.cycles += pt.chain.cycles;
    rep.memory.bytes_read += pt.chain.memory.bytes_read;
    rep.memory.bytes_written += pt.chain.memory.bytes_written;
    for (const CacheResult& c : pt.chain.caches) {
      auto it = std::find_if(rep.caches.begin(), rep.caches.end(),
                             [&](const CacheResult& r) { return r.name == c.name; });
      if (it == rep.caches.end()) {
        rep.caches.push_back(c);
      } else {
        it->stats += c.stats;
        it->mshr_high_water = std::max(it->mshr_high_water, c.mshr_high_water);
      }
    }
    rep.passes.push_back(std::move(pt));
  }
  // Caches in a fixed order.
  static const char* kCaches[] = {"depth", "texture", "color"};
  std::vector<CacheResult> ordered;
  for (const char* n : kCaches)
    for (const CacheResult& c : rep.caches)
      if (c.name == n) ordered.push_back(c);
  rep.caches = std::move(ordered);
  // Summed by stage name in chain order; a stage a pass does not build is idle for that pass.
  static const char* kOrder[] = {"vertex",     "clip",     "setup", "tile_walk",
                                 "tile_class", "coverage", "depth", "interp",
                                 "texture",    "shade",    "rop"};
  for (const char* name : kOrder) {
    StageResult sum;
    sum.name = name;
    bool present = false;
    for (const PassTiming& pt : rep.passes) {
      const auto it = std::find_if(pt.chain.stages.begin(), pt.chain.stages.end(),
                                   [&](const StageResult& s) { return s.name == name; });
      if (it == pt.chain.stages.end()) {
        sum.idle += pt.chain.cycles;
        continue;
      }
      present = true;
      sum.jobs += it->jobs;
      sum.work += it->work;
      sum.busy += it->busy;
      sum.starved += it->starved;
      sum.stalled += it->stalled;
      sum.memory += it->memory;
      sum.idle += it->idle;
      sum.latency = std::max(sum.latency, it->latency);
      sum.fifo_depth = std::max(sum.fifo_depth, it->fifo_depth);
      sum.fifo_high_water = std::max(sum.fifo_high_water, it->fifo_high_water);
    }
    if (present) rep.stages.push_back(sum);
  }
  for (std::size_t s = 0; s < rep.stages.size(); ++s) {
    if (rep.stages[s].busy > 0 &&
        (rep.bottleneck < 0 || rep.stages[s].busy > rep.stages[std::size_t(rep.bottleneck)].busy))
      rep.bottleneck = int(s);
  }
  if (rep.memory.enabled) rep.memory_bound = memory_limits(rep.stages, rep.memory);
  return rep;
}

namespace {

using nlohmann::ordered_json;

ordered_json stages_json(const std::vector<StageResult>& stages, std::uint64_t cycles) {
  ordered_json a = ordered_json::array();
  for (const StageResult& s : stages) {
    a.push_back({{"name", s.name},
                 {"jobs", s.jobs},
                 {"work", s.work},
                 {"busy", s.busy},
                 {"starved", s.starved},
                 {"stalled", s.stalled},
                 {"memory_stalled", s.memory},
                 {"idle", s.idle},
                 {"utilization", s.utilization(cycles)},
                 {"latency", s.latency},
                 {"fifo_depth", s.fifo_depth},
                 {"fifo_high_water", s.fifo_high_water}});
  }
  return a;
}

std::string bottleneck_name(const std::vector<StageResult>& s, int b, bool memory_bound) {
  if (memory_bound) return "memory";
  return b >= 0 ? s[std::size_t(b)].name : std::string("none");
}

ordered_json caches_json(const std::vector<CacheResult>& caches) {
  ordered_json a = ordered_json::array();
  for (const CacheResult& c : caches) {
    const CacheStats& s = c.stats;
    a.push_back({{"name", c.name},
                 {"accesses", s.accesses},
                 {"hits", s.hits},
                 {"misses", s.misses},
                 {"hit_rate", s.hit_rate()},
                 {"reads", s.reads},
                 {"writes", s.writes},
                 {"fills", s.fills},
                 {"writebacks", s.writebacks},
                 {"flushed", s.flushed},
                 {"mshrs", c.mshrs},
                 {"mshr_high_water", c.mshr_high_water}});
  }
  return a;
}

ordered_json memory_json(const MemoryResult& m, std::uint64_t cycles) {
  return {{"enabled", m.enabled},
          {"bytes_per_cycle", m.bytes_per_cycle},
          {"bytes_read", m.bytes_read},
          {"bytes_written", m.bytes_written},
          {"transfer_cycles", m.transfer_cycles()},
          {"bandwidth_utilization", m.utilization(cycles)}};
}

}  // namespace

bool memory_limits(const std::vector<StageResult>& stages, const MemoryResult& memory) {
  const std::uint64_t t = memory.transfer_cycles();
  const StageResult* top = nullptr;  // the most busy + memory-stalled cycles, the first of equals
  for (const StageResult& r : stages)
    if (!top || r.busy + r.memory > top->busy + top->memory) top = &r;
  return top && t > 0 && (t >= top->busy + top->memory || top->memory > top->busy);
}

std::string bottleneck_name(const TimingReport& r) {
  if (r.memory_bound) return "memory";
  return r.bottleneck >= 0 ? r.stages[std::size_t(r.bottleneck)].name : std::string();
}

ordered_json timing_to_json(const TimingReport& r, const TimingConfig& cfg) {
  ordered_json passes = ordered_json::array();
  for (const PassTiming& p : r.passes) {
    ordered_json pj = {
        {"name", p.name},
        {"cycles", p.chain.cycles},
        {"bottleneck", bottleneck_name(p.chain.stages, p.chain.bottleneck, p.chain.memory_bound)},
        {"stages", stages_json(p.chain.stages, p.chain.cycles)}};
    if (r.memory.enabled) {
      pj["memory"] = memory_json(p.chain.memory, p.chain.cycles);
      pj["caches"] = caches_json(p.chain.caches);
    }
    passes.push_back(std::move(pj));
  }
  return {{"clock_mhz", r.clock_mhz},
          {"cycles", r.cycles},
          {"frame_time_us", r.frame_time_us()},
          {"frames_per_s", r.cycles ? r.clock_mhz * 1e6 / double(r.cycles) : 0.0},
          {"bottleneck", bottleneck_name(r.stages, r.bottleneck, r.memory_bound)},
          {"stages", stages_json(r.stages, r.cycles)},
          {"memory", memory_json(r.memory, r.cycles)},
          {"caches", caches_json(r.caches)},
          {"passes", passes},
          {"config", timing_config_to_json(cfg)}};
}

std::string timing_summary(const TimingReport& r) {
  std::string out;
  char buf[256];
  const double util = r.memory_bound ? r.memory.utilization(r.cycles)
                      : r.bottleneck >= 0
                          ? r.stages[std::size_t(r.bottleneck)].utilization(r.cycles)
                          : 0.0;
  std::snprintf(buf, sizeof buf,
                "  timing: %llu cycles = %.1f us per frame at %g MHz (%.0f frames/s); "
                "bottleneck %s (%.0f%% busy)\n",
                (unsigned long long)r.cycles, r.frame_time_us(), r.clock_mhz,
                r.cycles ? r.clock_mhz * 1e6 / double(r.cycles) : 0.0,
                bottleneck_name(r.stages, r.bottleneck, r.memory_bound).c_str(), 100.0 * util);
  out += buf;
  if (r.passes.size() > 1) {
    out += "  timing passes:";
    for (const PassTiming& p : r.passes) {
      std::snprintf(
          buf, sizeof buf, " %s %llu (%s)", p.name.c_str(), (unsigned long long)p.chain.cycles,
          bottleneck_name(p.chain.stages, p.chain.bottleneck, p.chain.memory_bound).c_str());
      out += buf;
    }
    out += "\n";
  }
  const bool mem = r.memory.enabled;
  std::snprintf(buf, sizeof buf, "    %-10s %10s %10s %10s %10s %s%10s %6s %8s %5s\n", "stage",
                "jobs", "busy", "starved", "stalled", mem ? "    memory " : "", "idle", "util",
                "fifo hw", "lat");
  out += buf;
  for (const StageResult& s : r.stages) {
    char m[32] = "";
    if (mem) std::snprintf(m, sizeof m, "%10llu ", (unsigned long long)s.memory);
    std::snprintf(
        buf, sizeof buf, "    %-10s %10llu %10llu %10llu %10llu %s%10llu %5.1f%% %3d/%-4d %5d\n",
        s.name.c_str(), (unsigned long long)s.jobs, (unsigned long long)s.busy,
        (unsigned long long)s.starved, (unsigned long long)s.stalled, m, (unsigned long long)s.idle,
        100.0 * s.utilization(r.cycles), s.fifo_high_water, s.fifo_depth, s.latency);
    out += buf;
  }
  if (mem) {
    std::snprintf(buf, sizeof buf,
                  "  memory: %llu bytes read, %llu written = %llu transfer cycles at %d B/cycle "
                  "(%.1f%% of the frame)\n",
                  (unsigned long long)r.memory.bytes_read,
                  (unsigned long long)r.memory.bytes_written,
                  (unsigned long long)r.memory.transfer_cycles(), r.memory.bytes_per_cycle,
                  100.0 * r.memory.utilization(r.cycles));
    out += buf;
    std::snprintf(buf, sizeof buf, "    %-8s %10s %7s %10s %10s %10s %8s\n", "cache", "accesses",
                  "hit", "fills", "writebacks", "flushed", "mshr hw");
    out += buf;
    for (const CacheResult& c : r.caches) {
      std::snprintf(buf, sizeof buf, "    %-8s %10llu %6.1f%% %10llu %10llu %10llu %3d/%d\n",
                    c.name.c_str(), (unsigned long long)c.stats.accesses,
                    100.0 * c.stats.hit_rate(), (unsigned long long)c.stats.fills,
                    (unsigned long long)c.stats.writebacks, (unsigned long long)c.stats.flushed,
                    c.mshr_high_water, c.mshrs);
      out += buf;
    }
  }
  return out;
}

namespace {

std::string stage_table(const TimingConfig& c, const StageLatencies& lat) {
  const UnitTiming recip = lat.reciprocal;
  std::string tpc;
  for (int t : c.tile_walk.tiles_per_cycle) {
    if (!tpc.empty()) tpc += ',';
    tpc += std::to_string(t);
  }
  struct Row {
    const char* name;
    std::string rate;
    int latency, fifo;
  };
  const Row rows[] = {
      {"vertex",
       std::to_string(c.vertex.cycles_per_vertex) + " cycles/vertex, " +
           std::to_string(c.vertex.cycles_per_lighting) + " cycles/lighting evaluation",
       c.vertex.latency, 0},
      {"clip",
       std::to_string(c.clip.cycles_per_triangle) + " cycle/triangle, +" +
           std::to_string(c.clip.cycles_per_clipped) + " when clipped",
       c.clip.latency, c.clip.fifo},
      {"setup",
       std::to_string(c.setup.cycles_per_triangle) + " cycles/triangle + channels/" +
           std::to_string(c.setup.attributes_per_cycle) + " (affine: + reciprocal II " +
           std::to_string(recip.initiation_interval) + ")",
       c.setup.latency, c.setup.fifo},
      {"tile_walk", "tiles/cycle per level [" + tpc + "]", lat.tile_walk, c.tile_walk.fifo},
      {"coverage",
       std::to_string(c.coverage.units) + " quad(s) / " +
           std::to_string(c.coverage.initiation_interval) + " cycle(s) (coverage_quad)",
       lat.coverage, c.coverage.fifo},
      {"depth",
       std::to_string(c.depth.units) + " pixels / " + std::to_string(c.depth.initiation_interval) +
           " cycle(s) (depth_unit)",
       lat.depth, c.depth.fifo},
      {"interp",
       std::to_string(c.interp.pixels_per_cycle) + " pixels, " +
           std::to_string(c.interp.channels_per_cycle) + " channels, " +
           std::to_string(c.interp.reciprocal_units) + " reciprocal(s) / " +
           std::to_string(recip.initiation_interval) + " cycle(s); latency " +
           std::to_string(lat.interp) + " + reciprocal " + std::to_string(recip.latency) +
           " (perspective)",
       lat.interp + recip.latency, c.interp.fifo},
      {"texture", std::to_string(c.texture.taps_per_cycle) + " taps/cycle", lat.texture,
       c.texture.fifo},
      {"shade",
       std::to_string(c.shade.lanes) + " lanes; per pixel 1 + " +
           std::to_string(c.shade.cycles_per_light) + "/light, " +
           std::to_string(c.shade.cycles_per_perturbation) + "/perturbation, " +
           std::to_string(c.shade.cycles_per_reflection) + "/reflection",
       c.shade.latency, c.shade.fifo},
      {"rop", std::to_string(c.rop.pixels_per_cycle) + " pixels/cycle", c.rop.latency, c.rop.fifo},
  };
  std::string out;
  char buf[320];
  std::snprintf(buf, sizeof buf, "%-10s %5s %5s  %s\n", "stage", "lat", "fifo", "rate");
  out += buf;
  for (const Row& r : rows) {
    std::snprintf(buf, sizeof buf, "%-10s %5d %5s  %s\n", r.name, r.latency,
                  r.fifo ? std::to_string(r.fifo).c_str() : "-", r.rate.c_str());
    out += buf;
  }
  const MemoryConfig& m = c.memory;
  if (!m.enabled) {
    out += "\nmemory: ideal (memory.enabled false: every access on chip, no traffic)\n";
    return out;
  }
  std::snprintf(buf, sizeof buf,
                "\nmemory: %d bytes/cycle, latency %d cycles; framebuffer %s%s, textures %s%s\n",
                m.bytes_per_cycle, m.latency, name(m.framebuffer_layout),
                m.framebuffer_layout == Layout::Tiled ? (" " + std::to_string(m.framebuffer_tile) +
                                                         "x" + std::to_string(m.framebuffer_tile))
                                                            .c_str()
                                                      : "",
                name(m.texture_layout), m.texture_layout == Layout::Tiled ? " 4x4" : "");
  out += buf;
  std::snprintf(buf, sizeof buf, "%-10s %8s %5s %5s %6s %6s  %s\n", "cache", "bytes", "line",
                "ways", "mshrs", "queue", "policy");
  out += buf;
  const std::pair<const char*, const CacheConfig*> caches[] = {
      {"depth", &m.depth_cache}, {"texture", &m.texture_cache}, {"color", &m.color_cache}};
  for (const auto& [n, k] : caches) {
    std::snprintf(buf, sizeof buf, "%-10s %8d %5d %5d %6d %6d  LRU, write-back, write-allocate\n",
                  n, k->size_bytes, k->line_bytes, k->ways, k->mshrs, k->queue);
    out += buf;
  }
  return out;
}

}  // namespace

std::string timing_stage_table(const TimingConfig& c, int k) {
  PrecisionConfig p;
  p.recip_iterations = k;
  return stage_table(c, stage_latencies(c, p));
}

std::string timing_stage_table(const TimingConfig& c, const PrecisionConfig& p) {
  const StageLatencies lat = stage_latencies(c, p);
  std::string out = stage_table(c, lat);
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "\nlogic depth (docs/timing.md \"Logic depth\"; latency = the calibration's + "
                "ceil((levels - calibration levels) / %d levels per cycle) unless given):\n",
                c.logic.levels_per_cycle);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-10s %6s %6s %5s  %s\n", "unit", "levels", "calib", "lat",
                "latency");
  out += buf;
  struct Row {
    const char* name;
    int levels, calibration, latency;
    bool derived;
  };
  const Row rows[] = {
      {"tile_walk", lat.levels.tile_walk, lat.calibration.tile_walk, lat.tile_walk,
       c.tile_walk.latency_from_widths},
      {"coverage", lat.levels.coverage, lat.calibration.coverage, lat.coverage,
       c.coverage.latency_from_widths},
      {"depth", lat.levels.depth, lat.calibration.depth, lat.depth, c.depth.latency_from_widths},
      {"reciprocal", lat.levels.reciprocal, lat.calibration.reciprocal, lat.reciprocal.latency,
       !c.interp.reciprocal_latency},
      {"interp", lat.levels.interp, lat.calibration.interp, lat.interp,
       c.interp.latency_from_widths},
      {"texture", lat.levels.texture, lat.calibration.texture, lat.texture,
       c.texture.latency_from_widths},
  };
  for (const Row& r : rows) {
    std::snprintf(buf, sizeof buf, "%-10s %6d %6d %5d  %s\n", r.name, r.levels, r.calibration,
                  r.latency, r.derived ? "from the widths" : "given");
    out += buf;
  }
  return out;
}

}  // namespace fxr::timing
