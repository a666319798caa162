// fxr/timing/memory.hpp — the timing model's memory system (docs/timing.md, "Memory"): the
// surfaces a frame touches placed in one address space, their layouts, the caches in front of
// memory (depth, colour, texture; LRU, write-back, write-allocate) and what each stage's jobs ask
// of memory.
//
// The model is split in two. The caches are simulated first, in each stage's job order (stages
// are in order, so a cache sees its accesses in that order whatever the timing): for every job
// the line fills and write-backs it issues and the fill whose data its result waits for. The
// chain simulation (engine.cpp) then issues those requests cycle by cycle into one memory with a
// bandwidth, a latency and a bounded number of outstanding fills per cache (MSHRs).
//
// Addresses. Surfaces are placed one after another in WorkTrace order, each at a multiple of
// kSurfaceAlign; a texture's levels follow each other within it, each at a multiple of
// kLevelAlign. A level is linear (row-major, row 0 first) or tiled in T x T element blocks (the
// blocks row-major, the elements of a block row-major; the level padded to whole blocks):
//   linear  addr = base + (y * W + x) * B
//   tiled   addr = base + ((y / T * ceil(W / T) + x / T) * T * T + (y % T) * T + x % T) * B
// with B the surface's bytes per element. Framebuffers use memory.framebuffer_layout and
// framebuffer_tile; textures (and shadow maps read as textures) texture_layout with 4 x 4 blocks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fxr/timing/trace.hpp"

namespace fxr::timing {

inline constexpr std::uint64_t kSurfaceAlign = 4096;
inline constexpr std::uint64_t kLevelAlign = 256;
inline constexpr int kTextureBlock = 4;

enum class Layout : std::uint8_t { Linear, Tiled };
const char* name(Layout l);  // "linear", "tiled"
bool parse(const std::string& s, Layout& out);

struct CacheConfig {
  int size_bytes = 16384;
  int line_bytes = 64;
  int ways = 4;
  int mshrs = 32;  // outstanding line fills
  // Jobs whose results may wait for their fills: a latency FIFO between the cache's stage and the
  // next one, added to that stage's FIFO (results wait there in order, hits behind misses).
  int queue = 128;
  // Replacement: LRU (the only policy; the key exists so that a configuration says so).
};

struct MemoryConfig {
  bool enabled = true;       // false: every access hits an ideal on-chip memory (no traffic)
  int bytes_per_cycle = 32;  // the one memory's bandwidth
  int latency = 100;         // cycles from a fill's transfer to its data in the cache
  Layout framebuffer_layout = Layout::Tiled;
  int framebuffer_tile = 8;  // T of the framebuffer's T x T blocks (tiled)
  Layout texture_layout = Layout::Tiled;
  CacheConfig depth_cache, color_cache, texture_cache;
};

// Where every surface of a frame lives.
class AddressMap {
 public:
  AddressMap(const std::vector<Surface>& surfaces, const MemoryConfig& cfg);
  // One level of one surface as placed: its elements' addresses (the port builders take a view
  // once per surface and level instead of looking both up per element).
  struct LevelView {
    std::uint64_t base = 0;
    std::uint32_t width = 0, height = 0, blocks_x = 0;
    std::uint32_t bytes = 4, block = 1;  // block 1: linear
    int block_shift = -1;                // log2(block) when a power of two
    bool contains(int x, int y) const {
      return x >= 0 && y >= 0 && std::uint32_t(x) < width && std::uint32_t(y) < height;
    }
    // The address of element (x, y) (which must exist: contains()).
    std::uint64_t address(int x, int y) const {
      const std::uint64_t ux = std::uint64_t(x), uy = std::uint64_t(y);
      if (block == 1) return base + (uy * width + ux) * bytes;
      if (block_shift >= 0) {
        const int k = block_shift;
        const std::uint64_t m = block - 1;
        const std::uint64_t b = (uy >> k) * blocks_x + (ux >> k);
        return base + ((((b << k) + (uy & m)) << k) + (ux & m)) * bytes;
      }
      const std::uint64_t T = block;
      const std::uint64_t b = (uy / T) * blocks_x + ux / T;
      return base + (b * T * T + (uy % T) * T + ux % T) * bytes;
    }
    // Whether the four elements of the 2 x 2 block at (x, y), x and y even, all exist and their
    // addresses lie between those of (x, y) and (x + 1, y + 1): linear, or tiled in even
    // blocks (the block then holds all four, row-major). Where so and those two share a line,
    // all four do.
    bool quad_ordered(int x, int y) const {
      return x >= 0 && y >= 0 && ((x | y) & 1) == 0 && std::uint32_t(x) + 1 < width &&
             std::uint32_t(y) + 1 < height && (block == 1 || block % 2 == 0);
    }
    // Whether the addresses of (x, y), (x1, y), (x, y1) and (x1, y1) lie between those of
    // (x, y) and (x1, y1): x <= x1 and y <= y1 (no wrap between them), linear or all four in
    // one block (row-major within it). Where so and those two share a line, all four do.
    bool footprint_ordered(int x, int y, int x1, int y1) const {
      if (x > x1 || y > y1) return false;
      if (block == 1) return true;
      if (block_shift >= 0)
        return (x >> block_shift) == (x1 >> block_shift) &&
               (y >> block_shift) == (y1 >> block_shift);
      const int T = int(block);
      return x / T == x1 / T && y / T == y1 / T;
    }
  };
  // Level `level` of surface `s`; null when there is none.
  const LevelView* level(std::uint32_t s, int level) const {
    if (s >= surfaces_.size() || level < 0 || std::size_t(level) >= surfaces_[s].size())
      return nullptr;
    return &surfaces_[s][std::size_t(level)];
  }
  // The address of element (x, y) of `level` of surface `s` (which must exist: contains()).
  std::uint64_t address(std::uint32_t s, int level, int x, int y) const {
    return surfaces_[s][std::size_t(level)].address(x, y);
  }
  std::uint64_t end() const { return end_; }  // one past the last surface's last byte

  // Whether element (x, y) of `level` of surface `s` exists (a trace's tap is checked with it).
  bool contains(std::uint32_t s, int level, int x, int y) const {
    const LevelView* l = this->level(s, level);
    return l && l->contains(x, y);
  }

 private:
  std::vector<std::vector<LevelView>> surfaces_;  // per surface its levels
  std::uint64_t end_ = 0;
};

// The cache counters.
struct CacheStats {
  std::uint64_t accesses = 0, hits = 0, misses = 0;  // line accesses (one per line per job)
  std::uint64_t reads = 0, writes = 0;               // line accesses that read / write data
  std::uint64_t fills = 0, writebacks = 0;           // lines read from / written to memory
  std::uint64_t flushed = 0;                         // of the write-backs: at the end of a pass
  double hit_rate() const { return accesses ? double(hits) / double(accesses) : 0.0; }
  CacheStats& operator+=(const CacheStats& o);
};

// A set-associative cache of line tags, LRU, write-back, write-allocate. sets = size / (line *
// ways); line and sets need not be powers of two. A miss picks an invalid way, else the least
// recently used one; a dirty victim is written back before the fill.
class CacheModel {
 public:
  explicit CacheModel(const CacheConfig& cfg);  // throws std::invalid_argument on a bad shape
  struct Outcome {
    bool hit = false;
    bool writeback = false;  // a dirty victim was evicted (before the fill)
    std::int64_t fill = -1;  // the fill that brought this line in (index in fill order)
  };
  // One line access (the address of any byte of the line).
  Outcome access(std::uint64_t address, bool write) {
    return access_line(line_shift_ >= 0 ? address >> line_shift_ : address / std::uint64_t(line_),
                       write);
  }
  // The same by line number (address / line_bytes). A repeat of the previous access's line
  // (most often: neighbouring quads in one line) is a hit on the way that access left most
  // recently used, decided without the set's search; the same outcome and counts.
  Outcome access_line(std::uint64_t line, bool write) {
    if (mru_ != kNoWay && line == mru_line_) {
      Way& w = ways_v_[mru_];
      ++clock_;
      ++stats_.accesses;
      ++(write ? stats_.writes : stats_.reads);
      ++stats_.hits;
      w.used = clock_;
      w.dirty = w.dirty || write;
      Outcome o;
      o.hit = true;
      o.fill = w.fill;
      return o;
    }
    return access_search(line, write);
  }
  // The line number of an address.
  std::uint64_t line_of(std::uint64_t address) const {
    return line_shift_ >= 0 ? address >> line_shift_ : address / std::uint64_t(line_);
  }
  // Writes back every dirty line (the count) and keeps the lines clean.
  std::uint64_t flush();
  const CacheStats& stats() const { return stats_; }
  int line_bytes() const { return line_; }

 private:
  struct Way {
    std::uint64_t tag = 0, used = 0;
    std::int64_t fill = -1;
    bool valid = false, dirty = false;
  };
  Outcome access_search(std::uint64_t line, bool write);

  int line_, ways_;
  std::uint64_t sets_;
  int set_shift_ = -1;   // log2(sets_) when a power of two
  int line_shift_ = -1;  // log2(line_) when a power of two
  std::vector<Way> ways_v_;
  static constexpr std::size_t kNoWay = ~std::size_t(0);
  std::size_t mru_ = kNoWay;  // the way of the previous access (holding mru_line_), if any
  std::uint64_t mru_line_ = 0;
  std::uint64_t clock_ = 0, fills_ = 0;
  CacheStats stats_;
};

// What one stage asks of memory: per job, its requests (in issue order) and the fill its result
// waits for. The engine issues a port's requests one per cycle; a fill needs a free MSHR.
struct MemRequest {
  bool write = false;  // a write-back (posted: nothing waits for it)
  std::uint32_t bytes = 0;
};
struct MemJob {
  std::uint32_t first = 0, count = 0;    // requests [first, first + count) of the port
  std::int64_t needs = -1;               // the port's fill (in fill order) the result waits for
  std::uint32_t accesses = 0, hits = 0;  // the job's line accesses and hits (for the views)
};
struct MemPort {
  std::string cache;  // "depth", "color", "texture"
  int mshrs = 1;
  PassTrace::Buffer<MemRequest> requests;  // (huge-page buffers: fxr/common/big_buffer.hpp)
  PassTrace::Buffer<MemJob> jobs;  // one per job of the stage (empty: the stage has no port)
  std::uint64_t flush_bytes = 0;   // dirty lines written back when the pass ends
  CacheStats stats;                // the cache simulation's counters, flush included
  bool empty() const { return jobs.empty(); }
};

}  // namespace fxr::timing

namespace fxr::timing {

// The ports of a pass's stages (docs/timing.md, "Memory"), each from its cache's simulation over
// the pass's accesses in job order; the cache starts empty and is flushed at the end.
//   depth    one job per quad: a line access per distinct line of its covered pixels (a read,
//            and a write when a live pixel of the line stores its depth)
//   color    one job per live quad: a write per distinct line of its live pixels
//   texture  one job per live quad: a read per distinct line of its fragment's texel taps
// An empty port when the pass has no such surface (or no taps recorded).
MemPort depth_port(const PassTrace& p, const AddressMap& map, const MemoryConfig& cfg);
MemPort color_port(const PassTrace& p, const AddressMap& map, const MemoryConfig& cfg);
MemPort texture_port(const PassTrace& p, const AddressMap& map, const MemoryConfig& cfg);

}  // namespace fxr::timing
