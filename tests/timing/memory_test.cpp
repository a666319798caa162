// The timing model's memory system (fxr/timing/memory.hpp, docs/timing.md "Memory"): addresses,
// the LRU write-back cache, the ports, and the engine with a memory, each against counts derived
// by hand from the stated rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <tuple>

#include "common/seed.hpp"
#include "fxr/timing/memory.hpp"
#include "fxr/timing/timing.hpp"

namespace {

using namespace fxr::timing;

Surface surface(SurfaceKind kind, int bytes, std::vector<Surface::Level> levels) {
  Surface s;
  s.name = "s";
  s.kind = kind;
  s.bytes_per_element = bytes;
  s.levels = std::move(levels);
  return s;
}

// Linear: (y * W + x) * B from the surface's base; tiled T x T: blocks row-major over
// ceil(W / T) blocks a row, elements row-major within a block. The second surface starts at the
// next multiple of 4096 after the first (a 10 x 3 surface of 4-byte elements: 120 bytes, or
// padded to 2 x 1 blocks of 8 x 8: 512 bytes).
TEST(MemoryAddress, LinearAndTiledByHand) {
  MemoryConfig lin;
  lin.framebuffer_layout = Layout::Linear;
  const std::vector<Surface> s = {surface(SurfaceKind::Depth, 4, {{10, 3}}),
                                  surface(SurfaceKind::Color, 2, {{10, 3}})};
  const AddressMap a(s, lin);
  EXPECT_EQ(a.address(0, 0, 0, 0), 0u);
  EXPECT_EQ(a.address(0, 0, 3, 2), (2u * 10 + 3) * 4);
  EXPECT_EQ(a.address(1, 0, 0, 0), 4096u);
  EXPECT_EQ(a.address(1, 0, 9, 1), 4096u + (10u + 9) * 2);

  MemoryConfig tiled;  // framebuffer_tile 8
  const AddressMap t(s, tiled);
  // (9, 2): block (1, 0), element (1, 2) in it: (1 * 64 + 2 * 8 + 1) * 4.
  EXPECT_EQ(t.address(0, 0, 9, 2), (64u + 16 + 1) * 4);
  EXPECT_EQ(t.address(0, 0, 7, 7), (7u * 8 + 7) * 4);
  EXPECT_EQ(t.address(1, 0, 0, 0), 4096u);

  // A texture's levels, 4 x 4 blocks, each level at a multiple of 256: 8 x 8 RGBA8 = 256 bytes,
  // then 4 x 4 = 64, then 2 x 2 padded to one block = 64.
  const std::vector<Surface> tex = {surface(SurfaceKind::Texture, 4, {{8, 8}, {4, 4}, {2, 2}})};
  const AddressMap m(tex, tiled);
  // (5, 6): block (1, 1), two blocks a row: block 3; element (1, 2) in it.
  EXPECT_EQ(m.address(0, 0, 5, 6), (3u * 16 + 2 * 4 + 1) * 4);
  EXPECT_EQ(m.address(0, 1, 0, 0), 256u);
  EXPECT_EQ(m.address(0, 2, 1, 1), 512u + (4u + 1) * 4);
  EXPECT_EQ(m.end(), 512u + 64);
}

// 2 sets x 2 ways of 16-byte lines (64 bytes). Lines 0, 2, 4 map to set 0; 1, 3 to set 1.
//   r 0   miss (fill 0)          set 0: {0}
//   w 2   miss (fill 1), dirty   set 0: {0, 2*}
//   r 0   hit (fill 0)           0 becomes most recent
//   r 4   miss (fill 2): evicts the LRU line 2, dirty -> write-back
//   r 1   miss (fill 3)          set 1: {1}
//   w 4   hit (fill 2), dirty
//   r 2   miss (fill 4): evicts 0 (clean, LRU)
//   flush: 4 is dirty -> 1 write-back
TEST(MemoryCache, LruWriteBackWriteAllocateByHand) {
  CacheConfig c;
  c.size_bytes = 64;
  c.line_bytes = 16;
  c.ways = 2;
  CacheModel m(c);
  struct Step {
    std::uint64_t line;
    bool write, hit, writeback;
    std::int64_t fill;
  };
  const Step steps[] = {{0, false, false, false, 0}, {2, true, false, false, 1},
                        {0, false, true, false, 0},  {4, false, false, true, 2},
                        {1, false, false, false, 3}, {4, true, true, false, 2},
                        {2, false, false, false, 4}};
  for (const Step& s : steps) {
    const CacheModel::Outcome o = m.access(s.line * 16 + 5, s.write);
    EXPECT_EQ(o.hit, s.hit) << s.line;
    EXPECT_EQ(o.writeback, s.writeback) << s.line;
    EXPECT_EQ(o.fill, s.fill) << s.line;
  }
  EXPECT_EQ(m.flush(), 1u);
  EXPECT_EQ(m.flush(), 0u);
  const CacheStats& st = m.stats();
  EXPECT_EQ(st.accesses, 7u);
  EXPECT_EQ(st.hits, 2u);
  EXPECT_EQ(st.misses, 5u);
  EXPECT_EQ(st.fills, 5u);
  EXPECT_EQ(st.writebacks, 2u);
  EXPECT_EQ(st.flushed, 1u);
  EXPECT_EQ(st.writes, 2u);
  EXPECT_EQ(st.reads, 5u);
}

TEST(MemoryCache, RejectsABadShape) {
  CacheConfig c;
  c.size_bytes = 100;  // not a multiple of 64 * 4
  EXPECT_THROW(CacheModel{c}, std::invalid_argument);
  c.size_bytes = 128;  // smaller than one set
  EXPECT_THROW(CacheModel{c}, std::invalid_argument);
}

// One stage (the last) of N one-cycle jobs, each with one 64-byte fill, one MSHR, memory 64
// bytes a cycle and latency L. Fill i is issued in cycle t_i, its transfer ends in t_i + 1, its
// data is there at t_i + 1 + L, when the MSHR frees: t_i = i (L + 1). Each job is done in its
// issue cycle; its result is valid at max(t_i + 1, t_i + 1 + L). So the frame is
// (N - 1)(L + 1) + 1 + L = N (L + 1) cycles, the stage busy N cycles and stalled on memory
// (N - 1) L of them.
std::shared_ptr<const MemPort> fills_port(std::uint32_t n, int mshrs, std::uint32_t bytes) {
  MemPort p;
  p.cache = "texture";
  p.mshrs = mshrs;
  for (std::uint32_t i = 0; i < n; ++i) {
    p.requests.push_back(MemRequest{false, bytes});
    p.jobs.push_back(MemJob{i, 1, std::int64_t(i)});
  }
  p.stats.fills = n;
  return std::make_shared<const MemPort>(std::move(p));
}

TEST(MemoryEngine, OneMshrSerializesTheLatencyByHand) {
  for (const auto& [n, L] : {std::pair{10u, 100}, {1u, 5}, {7u, 0}}) {
    StageSpec s{"texture", 1, 0, std::vector<Job>(n, Job{1, 0, true}), fills_port(n, 1, 64)};
    const MemoryChannel mem{64, L};
    const ChainResult r = simulate_chain({s}, nullptr, &mem);
    EXPECT_EQ(r.cycles, std::uint64_t(n) * std::uint64_t(L + 1)) << n << " " << L;
    EXPECT_EQ(r.stages[0].busy, n);
    EXPECT_EQ(r.stages[0].memory, std::uint64_t(n - 1) * std::uint64_t(L));
    EXPECT_EQ(r.stages[0].stalled, 0u);
    EXPECT_EQ(r.memory.bytes_read, 64u * n);
    ASSERT_EQ(r.caches.size(), 1u);
    EXPECT_EQ(r.caches[0].mshr_high_water, 1);
  }
}

// The same with MSHRs enough and 16 bytes a cycle: a fill issued every cycle, the transfers back
// to back, transfer i ends in 4 (i + 1), its data at 4 (i + 1) + L; the frame ends with the last:
// 4 N + L, the memory busy 4 N of them (bandwidth-bound).
TEST(MemoryEngine, BandwidthBoundByHand) {
  const std::uint32_t n = 50;
  const int L = 30;
  StageSpec s{"texture", 1, 0, std::vector<Job>(n, Job{1, 0, true}), fills_port(n, 1000, 64)};
  const MemoryChannel mem{16, L};
  const ChainResult r = simulate_chain({s}, nullptr, &mem);
  EXPECT_EQ(r.cycles, 4u * n + std::uint64_t(L));
  EXPECT_EQ(r.memory.transfer_cycles(), 4u * n);
  EXPECT_EQ(r.stages[0].memory, 0u);
  EXPECT_TRUE(r.memory_bound);
  // 24 bytes a cycle (not a power of two): transfer i ends at byte 64 (i + 1), in cycle
  // ceil(64 (i + 1) / 24); the last in ceil(3200 / 24) = 134, its data at 134 + L.
  const MemoryChannel narrow{24, L};
  const ChainResult q = simulate_chain({s}, nullptr, &narrow);
  EXPECT_EQ(q.cycles, 134u + std::uint64_t(L));
  EXPECT_EQ(q.memory.bytes_read, 64u * n);
  EXPECT_TRUE(q.memory_bound);
}

// An item handed on waits for its fill: a producer whose one job fills a line (latency 40, 64
// bytes at 64 a cycle: data at 1 + 40) feeds a consumer of one one-cycle job, which can take the
// item from cycle 41 and whose result (latency 1) is valid at 42.
TEST(MemoryEngine, AnItemWaitsForItsFill) {
  StageSpec a{"depth", 1, 0, {Job{1, 1, true}}, fills_port(1, 4, 64)};
  StageSpec b{"rop", 1, 4, {Job{1, 0, true}}};
  const MemoryChannel mem{64, 40};
  const ChainResult r = simulate_chain({a, b}, nullptr, &mem);
  EXPECT_EQ(r.cycles, 42u);
  EXPECT_EQ(r.stages[1].starved, 41u);
}

// Random chains with memory ports (two ports sharing a narrow channel, one MSHR, reads queued
// behind each other's transfers): simulated with a recording and without, the same cycles and
// the same counters of every stage, cache and the channel; and none is taken for a chain that
// makes no progress (a fill queued behind others returns long after its issue: the engine's
// no-progress check once fired on such chains).
TEST(MemoryEngine, RandomChainsWithPortsRecordedOrNot) {
  std::mt19937_64 rng(fxr::test::test_seed(20261223));
  const auto next = [&](std::uint64_t n) { return std::uint32_t(rng() % n); };
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t S = 2 + next(3);
    std::vector<StageSpec> st(S);
    std::uint64_t items = 1 + next(60);
    for (std::size_t s = 0; s < S; ++s) {
      st[s].name = std::string(1, char('a' + s));
      st[s].latency = 1 + int(next(6));
      st[s].fifo_depth = 1 + int(next(5));
      std::uint64_t out = 0;
      for (std::uint64_t j = 0; j < items; ++j) {
        Job job{next(4), s + 1 < S ? next(3) : 0, true};
        out += job.children;
        st[s].jobs.push_back(job);
      }
      items = out;
      if (next(2) == 0 && !st[s].jobs.empty()) {  // a port: 0-3 requests a job, some writes
        MemPort port;
        port.cache = "texture";
        port.mshrs = 1 + int(next(4));
        std::int64_t fills = 0;
        for (std::size_t j = 0; j < st[s].jobs.size(); ++j) {
          MemJob mj;
          mj.first = std::uint32_t(port.requests.size());
          mj.count = next(4);
          for (std::uint32_t q = 0; q < mj.count; ++q) {
            const bool write = next(3) == 0;
            port.requests.push_back(MemRequest{write, 16u << next(3)});
            if (!write) mj.needs = fills++;
          }
          port.jobs.push_back(mj);
        }
        port.stats.fills = std::uint64_t(fills);
        port.flush_bytes = 64 * next(3);
        st[s].memory = std::make_shared<const MemPort>(std::move(port));
      }
    }
    const MemoryChannel mem{int(8u << next(3)), int(next(120))};
    const bool ports = std::any_of(
        st.begin(), st.end(), [](const StageSpec& x) { return x.memory && !x.memory->empty(); });
    const ChainResult plain = simulate_chain(st, nullptr, ports ? &mem : nullptr);
    ChainRecording rec;
    const ChainResult full = simulate_chain(st, &rec, ports ? &mem : nullptr);
    ASSERT_EQ(plain.cycles, full.cycles) << trial;
    for (std::size_t s = 0; s < S; ++s) {
      const StageResult &a = plain.stages[s], &b = full.stages[s];
      EXPECT_EQ(a.busy, b.busy) << trial << " " << s;
      EXPECT_EQ(a.stalled, b.stalled) << trial << " " << s;
      EXPECT_EQ(a.starved, b.starved) << trial << " " << s;
      EXPECT_EQ(a.idle, b.idle) << trial << " " << s;
      EXPECT_EQ(a.memory, b.memory) << trial << " " << s;
      EXPECT_EQ(a.fifo_high_water, b.fifo_high_water) << trial << " " << s;
    }
    EXPECT_EQ(plain.memory.bytes_read, full.memory.bytes_read) << trial;
    EXPECT_EQ(plain.memory.bytes_written, full.memory.bytes_written) << trial;
    ASSERT_EQ(plain.caches.size(), full.caches.size());
    for (std::size_t c = 0; c < plain.caches.size(); ++c)
      EXPECT_EQ(plain.caches[c].mshr_high_water, full.caches[c].mshr_high_water) << trial;
    EXPECT_EQ(plain.bottleneck, full.bottleneck) << trial;
    EXPECT_EQ(plain.memory_bound, full.memory_bound) << trial;
  }
}

TEST(MemoryEngine, PortsWithoutAMemoryOrWithTheWrongJobsAreErrors) {
  StageSpec s{"texture", 1, 0, std::vector<Job>(3, Job{1, 0, true}), fills_port(3, 1, 64)};
  EXPECT_THROW(simulate_chain({s}), std::invalid_argument);
  s.jobs.pop_back();
  const MemoryChannel mem{64, 1};
  EXPECT_THROW(simulate_chain({s}, nullptr, &mem), std::invalid_argument);
}

// A pass of W x H pixels in full quads: one covered, live quad per 2 x 2 block, row by row.
PassTrace full_screen(int w, int h) {
  PassTrace p;
  p.width = w;
  p.height = h;
  p.depth_surface = 0;
  p.color_surface = 1;
  p.has_front_end = false;
  p.tile_levels = {4};
  p.setup.push_back(SetupWork{});
  p.walk_groups.push_back(0);
  for (int ty = 0; ty < h; ty += 4) {
    for (int tx = 0; tx < w; tx += 4) {
      TileGroupWork g;
      g.tested[0] = 1;
      g.accepted[0] = 1;
      g.quads = 4;
      p.groups.push_back(g);
      ++p.walk_groups.back();
      for (int qy = ty; qy < ty + 4; qy += 2)
        for (int qx = tx; qx < tx + 4; qx += 2) {
          QuadWork q;
          q.x = std::uint16_t(qx);
          q.y = std::uint16_t(qy);
          q.covered = q.live = 0xF;
          p.quads.push_back(q);
        }
    }
  }
  return p;
}

WorkTrace full_screen_trace(int w, int h, int depth_bytes) {
  WorkTrace t;
  t.surfaces = {surface(SurfaceKind::Depth, depth_bytes, {{w, h}}),
                surface(SurfaceKind::Color, 4, {{w, h}})};
  t.passes.push_back(full_screen(w, h));
  return t;
}

// A full-screen D24 quad with linear layouts and 8-byte lines (one row of a quad): no line is
// touched twice, so every depth and colour line is read once (the fill; write-allocate for
// colour) and written once (evicted or flushed): 4 W H bytes each way for each buffer, 16 W H
// in all. At 8 bytes a cycle that is 2 W H transfer cycles, twice the pipeline's one quad (4
// pixels, 64 bytes) a cycle: memory-bound, the memory never idle once the requests back up. It
// idles only before the first request (the upstream latencies and set-up: under 32 cycles),
// while the last quads' colour writes wait for their depth reads (one latency), and while the
// last colour fill's data travels back (one more): the frame is the transfers plus at most
// 32 + 2 latencies.
TEST(MemoryMicro, FullScreenD24IsBandwidthBound) {
  const int W = 64, H = 32;
  TimingConfig c;
  c.memory.framebuffer_layout = Layout::Linear;
  c.memory.bytes_per_cycle = 8;
  for (CacheConfig* k : {&c.memory.depth_cache, &c.memory.color_cache}) {
    k->size_bytes = 64;
    k->line_bytes = 8;
    k->ways = 2;
    k->mshrs = 64;
  }
  const TimingReport r = run_timing(c, full_screen_trace(W, H, 4));
  const std::uint64_t bytes = 16ull * W * H;
  EXPECT_EQ(r.memory.bytes_read, bytes / 2);
  EXPECT_EQ(r.memory.bytes_written, bytes / 2);
  const std::uint64_t transfer = bytes / 8;
  EXPECT_EQ(r.memory.transfer_cycles(), transfer);
  ASSERT_EQ(r.caches.size(), 2u);
  for (const CacheResult& k : r.caches) {
    EXPECT_EQ(k.stats.hits, 0u) << k.name;
    EXPECT_EQ(k.stats.fills, 2ull * W * H / 4) << k.name;  // two 8-byte lines a quad
  }
  EXPECT_TRUE(r.memory_bound);
  const std::uint64_t head = 32 + 2 * std::uint64_t(c.memory.latency);
  EXPECT_GE(r.cycles, transfer);
  EXPECT_LE(r.cycles, transfer + head);
  // D16: the depth traffic halves (2 bytes a pixel, 4-byte lines would be needed for one line a
  // row; with 8-byte lines two quads' rows share a line in D16, so count bytes, not lines).
  const TimingReport r16 = run_timing(c, full_screen_trace(W, H, 2));
  EXPECT_EQ(r16.memory.bytes_read + r16.memory.bytes_written, bytes - 4ull * W * H);
}

// A texture walk with a known stride: N quads each read one texel at (k s, 0) of a linear
// 4096 x 1 RGBA8 texture, 64-byte lines of 16 texels and a cache larger than the walk. Stride 1:
// one miss per 16 texels; stride 16 or more: every tap a new line.
TEST(MemoryMicro, TextureStrideGivesItsMissCount) {
  for (const int stride : {1, 2, 4, 16, 32}) {
    PassTrace p;
    const int n = 128;
    for (int k = 0; k < n; ++k) {
      QuadWork q;
      q.covered = q.live = 1;
      q.fragment = std::uint32_t(k);
      p.quads.push_back(q);
      FragmentWork f;
      f.texture_taps = 1;
      f.first_tap = std::uint32_t(k);
      f.tap_count = 1;
      p.fragments.push_back(f);
      TexelTap t;  // one texel (texels 1)
      t.x = std::uint16_t(k * stride);
      p.taps.push_back(t);
    }
    MemoryConfig m;
    m.texture_layout = Layout::Linear;
    m.texture_cache.size_bytes = 1 << 16;
    const AddressMap map({surface(SurfaceKind::Texture, 4, {{4096, 1}})}, m);
    const MemPort port = texture_port(p, map, m);
    const std::uint64_t texels_per_line = 16;
    const std::uint64_t misses =
        stride >= 16 ? n : (std::uint64_t(n) * stride + texels_per_line - 1) / texels_per_line;
    EXPECT_EQ(port.stats.misses, misses) << stride;
    EXPECT_EQ(port.stats.accesses, std::uint64_t(n)) << stride;
    EXPECT_EQ(port.requests.size(), misses) << stride;
    EXPECT_EQ(port.flush_bytes, 0u);
  }
}

// A bilinear footprint record (texels 4) is the same four texels as four one-texel records, in
// the filter's order: random quads of footprints and single texels on a tiled and a linear
// two-level texture give the same port (every job's accesses, hits and requests, the cache's
// counters); a footprint whose far corner lies outside the level is refused.
TEST(MemoryPorts, AFootprintIsItsFourTexels) {
  std::mt19937_64 rng(fxr::test::test_seed(0xf007u));
  for (const Layout layout : {Layout::Tiled, Layout::Linear}) {
    PassTrace packed, single;
    for (int k = 0; k < 400; ++k) {
      QuadWork q;
      q.covered = q.live = 0xF;
      q.fragment = std::uint32_t(k);
      FragmentWork fp, fs;
      fp.first_tap = std::uint32_t(packed.taps.size());
      fs.first_tap = std::uint32_t(single.taps.size());
      const int reads = 1 + int(rng() % 8);
      for (int r = 0; r < reads; ++r) {
        TexelTap t;
        t.level = std::uint8_t(rng() % 2);
        const int size = t.level == 0 ? 64 : 32;
        t.x = std::uint16_t(rng() % std::uint64_t(size));
        t.y = std::uint16_t(rng() % std::uint64_t(size));
        t.texels = rng() % 3 == 0 ? 1 : 4;
        t.x1 = std::uint16_t((t.x + 1) % size);             // repeat wrap
        t.y1 = std::uint16_t(std::min(t.y + 1, size - 1));  // clamp
        packed.taps.push_back(t);
        for (int i = 0; i < t.texels; ++i) {
          TexelTap one;
          one.level = t.level;
          one.x = std::uint16_t(t.tx(i));
          one.y = std::uint16_t(t.ty(i));
          single.taps.push_back(one);
        }
        fp.texture_taps = fs.texture_taps += t.texels;
      }
      fp.tap_count = std::uint32_t(packed.taps.size()) - fp.first_tap;
      fs.tap_count = std::uint32_t(single.taps.size()) - fs.first_tap;
      packed.quads.push_back(q);
      single.quads.push_back(q);
      packed.fragments.push_back(fp);
      single.fragments.push_back(fs);
    }
    MemoryConfig m;
    m.texture_layout = layout;
    m.texture_cache.size_bytes = 4096;  // small: misses and evictions
    const AddressMap map({surface(SurfaceKind::Texture, 4, {{64, 64}, {32, 32}})}, m);
    const MemPort a = texture_port(packed, map, m), b = texture_port(single, map, m);
    ASSERT_EQ(a.jobs.size(), b.jobs.size());
    for (std::size_t j = 0; j < a.jobs.size(); ++j) {
      EXPECT_EQ(a.jobs[j].accesses, b.jobs[j].accesses) << j;
      EXPECT_EQ(a.jobs[j].hits, b.jobs[j].hits) << j;
      EXPECT_EQ(a.jobs[j].count, b.jobs[j].count) << j;
      EXPECT_EQ(a.jobs[j].needs, b.jobs[j].needs) << j;
    }
    EXPECT_EQ(a.requests.size(), b.requests.size());
    EXPECT_EQ(a.stats.accesses, b.stats.accesses);
    EXPECT_EQ(a.stats.misses, b.stats.misses);
    EXPECT_GT(a.stats.misses, 0u);
    EXPECT_GT(a.stats.hits, 0u);
    packed.taps[0].texels = 4;
    packed.taps[0].x1 = 64;  // beyond level 0 and level 1
    EXPECT_THROW(texture_port(packed, map, m), std::invalid_argument);
  }
}

// The depth port reads each covered pixel's line and writes those of live pixels when depth
// writes are on; a quad in one 8 x 8 tile touches one line of 64 bytes (two rows of 8 D24
// pixels), and the next three quads along the row hit it.
TEST(MemoryPorts, DepthQuadsShareATiledLine) {
  WorkTrace t = full_screen_trace(8, 8, 4);
  MemoryConfig m;  // tiled 8 x 8, 64-byte lines
  const AddressMap map(t.surfaces, m);
  const MemPort d = depth_port(t.passes[0], map, m);
  // 16 quads; the 8 x 8 block is 4 lines (rows 0-1, 2-3, 4-5, 6-7), quad (x, y) touches line
  // y / 2: 4 misses, 12 hits.
  EXPECT_EQ(d.stats.accesses, 16u);
  EXPECT_EQ(d.stats.misses, 4u);
  EXPECT_EQ(d.flush_bytes, 4u * 64);
  t.passes[0].depth_write = false;
  EXPECT_EQ(depth_port(t.passes[0], map, m).flush_bytes, 0u);
}

// A footprint that wraps (x1 < x) is not ordered between its corners: on a linear 3-wide RGBA8
// level (12-byte rows, 64-byte lines) the footprint x 2 -> 0 (repeat), y 4 -> 5 has its corners
// (2, 4) at byte 56 and (0, 5) at 60, both in line 0, but texel (2, 5) at 68, in line 1: two line
// accesses, as for its four texels one by one.
TEST(MemoryPorts, AWrappedFootprintTouchesEveryLineOfItsTexels) {
  MemoryConfig m;
  m.texture_layout = Layout::Linear;
  const AddressMap map({surface(SurfaceKind::Texture, 4, {{3, 8}})}, m);
  PassTrace p;
  QuadWork q;
  q.covered = q.live = 0x1;
  q.fragment = 0;
  p.quads = {q};
  TexelTap t;
  t.texels = 4;
  t.x = 2;
  t.x1 = 0;
  t.y = 4;
  t.y1 = 5;
  p.taps = {t};
  FragmentWork f;
  f.first_tap = 0;
  f.tap_count = 1;
  f.texture_taps = 4;
  p.fragments = {f};
  const MemPort port = texture_port(p, map, m);
  ASSERT_EQ(port.jobs.size(), 1u);
  EXPECT_EQ(port.jobs[0].accesses, 2u);
  EXPECT_EQ(port.stats.misses, 2u);
}

// The reference cache of the port tests below, written as plainly as the rules read.
struct RefCache {  // set-associative LRU, write-back, write-allocate: a list per set
  struct Line {
    std::uint64_t line;
    std::int64_t fill;
    bool dirty;
  };
  std::vector<std::vector<Line>> sets;  // most recently used first
  std::size_t ways;
  std::int64_t fills = 0;
  std::uint64_t hits = 0, misses = 0, writebacks = 0;
  RefCache(std::size_t n_sets, std::size_t w) : sets(n_sets), ways(w) {}
  // hit, write-back of a dirty victim, the fill holding the line
  std::tuple<bool, bool, std::int64_t> access(std::uint64_t line, bool write) {
    std::vector<Line>& set = sets[line % sets.size()];
    for (std::size_t i = 0; i < set.size(); ++i) {
      if (set[i].line != line) continue;
      Line l = set[i];
      l.dirty = l.dirty || write;
      set.erase(set.begin() + std::ptrdiff_t(i));
      set.insert(set.begin(), l);
      ++hits;
      return {true, false, l.fill};
    }
    ++misses;
    bool wb = false;
    if (set.size() == ways) {
      wb = set.back().dirty;
      writebacks += wb ? 1 : 0;
      set.pop_back();
    }
    set.insert(set.begin(), Line{line, fills++, write});
    return {false, wb, set.front().fill};
  }
};

// The depth and colour ports against a plain reference of their stated rules: per quad, the
// distinct lines of its pixels (every covered pixel read by the depth port, written when live
// and depth writes are on; every live pixel written by the colour port) in first-touch order,
// each through a set-associative LRU cache written out here as a list per set (most recent
// first). Random quads (x, y even; masks inside a 37 x 22 framebuffer, so the right and top
// quads are partial) over linear and tiled layouts (T = 2, 3, 4, 8: odd T lets a quad straddle
// blocks), 2- and 4-byte depth, lines of 16, 48 and 64 bytes and caches small enough to evict:
// every job's accesses, hits, needed fill and requests, the counters and the flush agree.
TEST(MemoryPorts, FramebufferPortsEqualAPlainReference) {
  std::mt19937_64 rng(fxr::test::test_seed(0xfb90u));
  const int W = 37, H = 22;
  struct Shape {
    Layout layout;
    int tile, line, depth_bytes;
  };
  const Shape shapes[] = {{Layout::Linear, 8, 64, 4}, {Layout::Tiled, 8, 64, 4},
                          {Layout::Tiled, 8, 16, 2},  {Layout::Tiled, 4, 48, 4},
                          {Layout::Tiled, 3, 64, 4},  {Layout::Tiled, 2, 16, 4},
                          {Layout::Linear, 8, 48, 2}};
  for (const Shape& sh : shapes) {
    for (const bool depth_write : {true, false}) {
      SCOPED_TRACE(testing::Message() << name(sh.layout) << " T " << sh.tile << " line " << sh.line
                                      << " depth " << sh.depth_bytes << " write " << depth_write);
      MemoryConfig m;
      m.framebuffer_layout = sh.layout;
      m.framebuffer_tile = sh.tile;
      for (CacheConfig* c : {&m.depth_cache, &m.color_cache}) {
        c->line_bytes = sh.line;
        c->ways = 2;
        c->size_bytes = sh.line * 2 * 6;  // 6 sets
      }
      const std::vector<Surface> surfaces = {surface(SurfaceKind::Depth, sh.depth_bytes, {{W, H}}),
                                             surface(SurfaceKind::Color, 4, {{W, H}})};
      const AddressMap map(surfaces, m);
      PassTrace p;
      p.depth_surface = 0;
      p.color_surface = 1;
      p.depth_write = depth_write;
      for (int k = 0; k < 3000; ++k) {
        QuadWork q;
        // Mostly walks along a row (neighbours share lines), sometimes a jump.
        if (k % 7 == 0 || p.quads.empty()) {
          q.x = std::uint16_t(2 * (rng() % ((W + 1) / 2)));
          q.y = std::uint16_t(2 * (rng() % ((H + 1) / 2)));
        } else {
          q = p.quads.back();
          q.x = std::uint16_t(q.x + 2 >= W ? 0 : q.x + 2);
        }
        unsigned inside = 0;
        for (int i = 0; i < 4; ++i)
          if (q.x + (i & 1) < W && q.y + (i >> 1) < H) inside |= 1u << i;
        q.covered = std::uint8_t(rng() % 3 == 0 ? inside : (rng() & inside));
        q.live = std::uint8_t(rng() % 2 == 0 ? q.covered : (rng() & q.covered));
        p.quads.push_back(q);
      }
      for (const bool depth : {true, false}) {
        const MemPort port = depth ? depth_port(p, map, m) : color_port(p, map, m);
        const CacheConfig& c = depth ? m.depth_cache : m.color_cache;
        RefCache ref(6, 2);
        std::size_t job = 0, req = 0;
        for (const QuadWork& q : p.quads) {
          std::vector<std::pair<std::uint64_t, bool>> lines;  // first-touch order
          for (int i = 0; i < 4; ++i) {
            const bool covered = q.covered & (1u << i), live = q.live & (1u << i);
            if (depth ? !covered : !live) continue;
            const std::uint64_t line =
                map.address(depth ? 0 : 1, 0, q.x + (i & 1), q.y + (i >> 1)) /
                std::uint64_t(c.line_bytes);
            const bool write = depth ? depth_write && live : true;
            auto it = std::find_if(lines.begin(), lines.end(),
                                   [&](const auto& l) { return l.first == line; });
            if (it == lines.end())
              lines.emplace_back(line, write);
            else
              it->second = it->second || write;
          }
          if (!depth && !q.live) continue;  // no colour job
          ASSERT_LT(job, port.jobs.size());
          const MemJob& j = port.jobs[job++];
          std::uint32_t hits = 0;
          std::int64_t needs = -1;
          std::vector<bool> requests;  // write?
          for (const auto& [line, write] : lines) {
            const auto [hit, wb, fill] = ref.access(line, write);
            hits += hit ? 1 : 0;
            if (wb) requests.push_back(true);
            if (!hit) requests.push_back(false);
            needs = std::max(needs, fill);
          }
          ASSERT_EQ(j.accesses, lines.size()) << "job " << job - 1;
          ASSERT_EQ(j.hits, hits) << "job " << job - 1;
          ASSERT_EQ(j.needs, needs) << "job " << job - 1;
          ASSERT_EQ(j.first, req) << "job " << job - 1;
          ASSERT_EQ(j.count, requests.size()) << "job " << job - 1;
          for (const bool w : requests) {
            EXPECT_EQ(port.requests[req].write, w);
            EXPECT_EQ(port.requests[req++].bytes, std::uint32_t(c.line_bytes));
          }
        }
        EXPECT_EQ(job, port.jobs.size());
        EXPECT_EQ(req, port.requests.size());
        std::uint64_t dirty = 0;
        for (const auto& set : ref.sets)
          for (const auto& l : set)
            dirty += l.dirty ? 1 : 0;
        EXPECT_EQ(port.stats.hits, ref.hits);
        EXPECT_EQ(port.stats.misses, ref.misses);
        EXPECT_EQ(port.stats.writebacks, ref.writebacks + dirty);
        EXPECT_EQ(port.flush_bytes, dirty * std::uint64_t(c.line_bytes));
        EXPECT_GT(ref.hits, 0u);
        if (depth_write || !depth) {  // else nothing is dirty
          EXPECT_GT(ref.writebacks, 0u);
        }
      }
    }
  }
}

// The texture port against the same plain reference: per live quad with a fragment, the
// distinct lines of its taps' texels (a footprint's four in the filter's order) in first-touch
// order, each a read. Random footprints (wrapping and clamped) and single texels on a two-level
// texture, tiled and linear, RGBA8 and 2-byte texels, lines of 64, 16 and 48 bytes: the tiled
// RGBA8 level in 64-byte lines is the case whose texel blocks are its lines.
TEST(MemoryPorts, TexturePortEqualsAPlainReference) {
  std::mt19937_64 rng(fxr::test::test_seed(0x7e47u));
  struct Shape {
    Layout layout;
    int bytes, line;
  };
  const Shape shapes[] = {{Layout::Tiled, 4, 64},
                          {Layout::Tiled, 2, 64},
                          {Layout::Tiled, 4, 16},
                          {Layout::Tiled, 4, 48},
                          {Layout::Linear, 4, 64}};
  for (const Shape& sh : shapes) {
    SCOPED_TRACE(testing::Message()
                 << name(sh.layout) << " bytes " << sh.bytes << " line " << sh.line);
    MemoryConfig m;
    m.texture_layout = sh.layout;
    m.texture_cache.line_bytes = sh.line;
    m.texture_cache.ways = 2;
    m.texture_cache.size_bytes = sh.line * 2 * 8;  // 8 sets
    const int sizes[2] = {40, 20};
    const AddressMap map({surface(SurfaceKind::Texture, sh.bytes, {{40, 40}, {20, 20}})}, m);
    PassTrace p;
    for (int k = 0; k < 600; ++k) {
      QuadWork q;
      q.covered = 0xF;
      q.live = k % 9 == 0 ? 0 : 0xF;
      q.fragment = k % 5 == 0 ? kNoFragment : std::uint32_t(p.fragments.size());
      if (q.fragment != kNoFragment) {
        FragmentWork f;
        f.first_tap = std::uint32_t(p.taps.size());
        const int n = int(rng() % 6);
        for (int i = 0; i < n; ++i) {
          TexelTap t;
          t.level = std::uint8_t(rng() % 2);
          const int size = sizes[t.level];
          t.x = std::uint16_t(rng() % std::uint64_t(size));
          t.y = std::uint16_t(rng() % std::uint64_t(size));
          t.texels = rng() % 4 == 0 ? 1 : 4;
          t.x1 = std::uint16_t((t.x + 1) % size);  // repeat
          t.y1 = std::uint16_t(rng() % 2 ? (t.y + 1) % size : std::min(t.y + 1, size - 1));
          p.taps.push_back(t);
          f.texture_taps += t.texels;
        }
        f.tap_count = std::uint32_t(p.taps.size()) - f.first_tap;
        p.fragments.push_back(f);
      }
      p.quads.push_back(q);
    }
    const MemPort port = texture_port(p, map, m);
    RefCache ref(8, 2);
    std::size_t job = 0, req = 0;
    for (const QuadWork& q : p.quads) {
      if (!q.live) continue;
      std::vector<std::uint64_t> lines;
      if (q.fragment != kNoFragment) {
        const FragmentWork& f = p.fragments[q.fragment];
        for (std::uint32_t i = 0; i < f.tap_count; ++i) {
          const TexelTap& t = p.taps[f.first_tap + i];
          for (int k = 0; k < t.texels; ++k) {
            const std::uint64_t line =
                map.address(0, t.level, t.tx(k), t.ty(k)) / std::uint64_t(sh.line);
            if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
          }
        }
      }
      ASSERT_LT(job, port.jobs.size());
      const MemJob& j = port.jobs[job++];
      std::uint32_t hits = 0;
      std::int64_t needs = -1;
      std::size_t misses = 0;
      for (const std::uint64_t line : lines) {
        const auto [hit, wb, fill] = ref.access(line, false);
        EXPECT_FALSE(wb);
        hits += hit ? 1 : 0;
        misses += hit ? 0 : 1;
        needs = std::max(needs, fill);
      }
      ASSERT_EQ(j.accesses, lines.size()) << "job " << job - 1;
      ASSERT_EQ(j.hits, hits) << "job " << job - 1;
      ASSERT_EQ(j.needs, needs) << "job " << job - 1;
      ASSERT_EQ(j.first, req) << "job " << job - 1;
      ASSERT_EQ(j.count, misses) << "job " << job - 1;
      req += misses;
    }
    EXPECT_EQ(job, port.jobs.size());
    EXPECT_EQ(req, port.requests.size());
    EXPECT_EQ(port.stats.hits, ref.hits);
    EXPECT_EQ(port.stats.misses, ref.misses);
    EXPECT_GT(ref.hits, 0u);
    EXPECT_GT(ref.misses, 8u);
  }
}

// A quad pixel outside the framebuffer is an inconsistent trace: the depth port refuses a
// covered one (live or not), the colour port a covered or a live one; the same pixel inside, or
// outside but neither covered nor live, is accepted.
TEST(MemoryPorts, APixelOutsideTheFramebufferIsRefused) {
  WorkTrace t = full_screen_trace(8, 8, 4);
  MemoryConfig m;
  const AddressMap map(t.surfaces, m);
  PassTrace p = t.passes[0];
  p.quads.clear();
  QuadWork q;
  q.x = 6;  // pixels 0 and 2 at x = 6, inside
  q.y = 6;
  q.covered = q.live = 0x5;
  p.quads = {q};
  EXPECT_NO_THROW(depth_port(p, map, m));
  EXPECT_NO_THROW(color_port(p, map, m));
  q.x = 8;  // pixels 0 and 2 at x = 8: outside
  p.quads = {q};
  EXPECT_THROW(depth_port(p, map, m), std::invalid_argument);
  EXPECT_THROW(color_port(p, map, m), std::invalid_argument);
  p.quads[0].live = 0;  // covered, failing depth: still read by the depth port
  EXPECT_THROW(depth_port(p, map, m), std::invalid_argument);
  EXPECT_THROW(color_port(p, map, m), std::invalid_argument);
  p.quads[0].covered = 0;
  EXPECT_NO_THROW(depth_port(p, map, m));
  EXPECT_NO_THROW(color_port(p, map, m));
  q.x = 6;
  q.covered = q.live = 0x2;  // pixel 1 only: x = 7, inside
  p.quads = {q};
  EXPECT_NO_THROW(color_port(p, map, m));
}

TEST(MemoryConfig, ParsesAndRejectsWithTheKeyPath) {
  const TimingConfig c = parse_timing_config(
      R"({"memory": {"bytes_per_cycle": 16, "texture_layout": "linear",
          "depth_cache": {"size_bytes": 8192, "ways": 2, "replacement": "lru"}}})",
      "t.json");
  EXPECT_EQ(c.memory.bytes_per_cycle, 16);
  EXPECT_EQ(c.memory.texture_layout, Layout::Linear);
  EXPECT_EQ(c.memory.depth_cache.size_bytes, 8192);
  EXPECT_EQ(c.memory.depth_cache.ways, 2);
  const auto fails = [](const std::string& text, const std::string& what) {
    try {
      parse_timing_config(text, "t.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails(R"({"memory": {"depth_cache": {"size_bytes": 1000}}})", "memory.depth_cache.size_bytes");
  fails(R"({"memory": {"texture_layout": "swizzled"}})", "memory.texture_layout");
  fails(R"({"memory": {"color_cache": {"assoc": 2}}})", "assoc");
  fails(R"({"memory": {"color_cache": {"replacement": "random"}}})", "replacement");
  fails(R"({"memory": {"bytes_per_cycle": 0}})", "memory.bytes_per_cycle");
  const TimingConfig o = timing_config_from_overrides({"memory.enabled=false"});
  EXPECT_FALSE(o.memory.enabled);
}

}  // namespace
