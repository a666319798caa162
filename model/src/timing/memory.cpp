// The memory system's addresses, caches and ports (fxr/timing/memory.hpp, docs/timing.md
// "Memory").
#include "fxr/timing/memory.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace fxr::timing {
namespace {

std::uint64_t align_up(std::uint64_t v, std::uint64_t a) {
  return (v + a - 1) / a * a;
}

// The distinct lines a job touches, in first-touch order, each with whether it is written.
class LineSet {
 public:
  void add(std::uint64_t line, bool write) {
    if (!lines_.empty() && lines_.back().first == line) {  // most often the line just added
      lines_.back().second = lines_.back().second || write;
      return;
    }
    for (auto& [l, w] : lines_) {
      if (l == line) {
        w = w || write;
        return;
      }
    }
    lines_.emplace_back(line, write);
  }
  void clear() { lines_.clear(); }
  const std::vector<std::pair<std::uint64_t, bool>>& lines() const { return lines_; }

 private:
  std::vector<std::pair<std::uint64_t, bool>> lines_;
};

// The port of one cache: the job's lines through the cache, in order.
class PortBuilder {
 public:
  PortBuilder(const char* name, const CacheConfig& cfg) : cache_(cfg), line_(cfg.line_bytes) {
    port_.cache = name;
    port_.mshrs = cfg.mshrs;
  }
  LineSet& lines() { return set_; }
  void reserve(std::size_t jobs) {
    port_.jobs.reserve(jobs);
    port_.requests.reserve(jobs / 2);
  }
  std::uint64_t line_of(std::uint64_t address) const { return cache_.line_of(address); }
  void end_job() {
    MemJob j = begin_job();
    for (const auto& [line, write] : set_.lines())
      access(j, line, write);
    finish_job(j);
    set_.clear();
  }
  // A job whose accesses all fall in one line (most quads: a quad lies in one line of a tiled
  // framebuffer): the same as lines().add() for each of them and end_job().
  void one_line(std::uint64_t line, bool write) {
    MemJob j = begin_job();
    access(j, line, write);
    finish_job(j);
  }
  // A job of n accesses (line, write) in order: one_line() where they share a line.
  void job(const std::uint64_t* line, const bool* write, int n) {
    bool same = n > 0, any_write = false;
    for (int i = 0; i < n; ++i) {
      same = same && line[i] == line[0];
      any_write = any_write || write[i];
    }
    if (same) {
      one_line(line[0], any_write);
      return;
    }
    for (int i = 0; i < n; ++i)
      set_.add(line[i], write[i]);
    end_job();
  }
  MemPort finish() {
    port_.flush_bytes = cache_.flush() * std::uint64_t(line_);
    port_.stats = cache_.stats();
    return std::move(port_);
  }

 private:
  MemJob begin_job() const {
    MemJob j;
    j.first = std::uint32_t(port_.requests.size());
    return j;
  }
  // One line of the job through the cache: its write-back and fill requests, in that order.
  void access(MemJob& j, std::uint64_t line, bool write) {
    const CacheModel::Outcome o = cache_.access_line(line, write);
    ++j.accesses;
    j.hits += o.hit ? 1 : 0;
    if (o.writeback) port_.requests.push_back(MemRequest{true, std::uint32_t(line_)});
    if (!o.hit) port_.requests.push_back(MemRequest{false, std::uint32_t(line_)});
    j.needs = std::max(j.needs, o.fill);
  }
  void finish_job(MemJob& j) {
    j.count = std::uint32_t(port_.requests.size()) - j.first;
    port_.jobs.push_back(j);
  }

  CacheModel cache_;
  int line_;
  LineSet set_;
  MemPort port_;
};

constexpr int kQuadDx[4] = {0, 1, 0, 1}, kQuadDy[4] = {0, 0, 1, 1};

[[noreturn]] void outside_framebuffer(const PassTrace& p) {
  throw std::invalid_argument("timing: pass " + p.name +
                              ": inconsistent trace: a quad's pixel outside the framebuffer "
                              "surface");
}

// The framebuffer surface `s` of the pass (a single level).
const AddressMap::LevelView& framebuffer_level(const PassTrace& p, const AddressMap& map,
                                               std::uint32_t s) {
  const AddressMap::LevelView* l = map.level(s, 0);
  if (!l) outside_framebuffer(p);
  return *l;
}

}  // namespace

const char* name(Layout l) {
  return l == Layout::Linear ? "linear" : "tiled";
}

bool parse(const std::string& s, Layout& out) {
  if (s == "linear") {
    out = Layout::Linear;
  } else if (s == "tiled") {
    out = Layout::Tiled;
  } else {
    return false;
  }
  return true;
}

AddressMap::AddressMap(const std::vector<Surface>& surfaces, const MemoryConfig& cfg) {
  std::uint64_t at = 0;
  for (const Surface& s : surfaces) {
    LevelView p;
    p.bytes = std::uint32_t(std::max(s.bytes_per_element, 1));
    const bool fb = s.kind != SurfaceKind::Texture;
    const Layout layout = fb ? cfg.framebuffer_layout : cfg.texture_layout;
    p.block = layout == Layout::Linear
                  ? 1u
                  : std::uint32_t(fb ? std::max(cfg.framebuffer_tile, 1) : kTextureBlock);
    if ((p.block & (p.block - 1)) == 0) p.block_shift = __builtin_ctz(p.block);
    at = align_up(at, kSurfaceAlign);
    std::vector<LevelView> levels;
    for (const Surface::Level& l : s.levels) {
      at = align_up(at, kLevelAlign);
      LevelView lv = p;
      lv.base = at;
      lv.width = std::uint32_t(std::max(l.width, 1));
      lv.height = std::uint32_t(std::max(l.height, 1));
      lv.blocks_x = (lv.width + p.block - 1) / p.block;
      const std::uint64_t rows = align_up(std::uint64_t(std::max(l.height, 1)), p.block);
      at += std::uint64_t(lv.blocks_x) * p.block * rows * p.bytes;
      levels.push_back(lv);
    }
    surfaces_.push_back(std::move(levels));
  }
  end_ = at;
}

CacheStats& CacheStats::operator+=(const CacheStats& o) {
  accesses += o.accesses;
  hits += o.hits;
  misses += o.misses;
  reads += o.reads;
  writes += o.writes;
  fills += o.fills;
  writebacks += o.writebacks;
  flushed += o.flushed;
  return *this;
}

CacheModel::CacheModel(const CacheConfig& cfg) : line_(cfg.line_bytes), ways_(cfg.ways) {
  if (cfg.line_bytes < 1 || cfg.ways < 1 || cfg.mshrs < 1 ||
      cfg.size_bytes < cfg.line_bytes * cfg.ways ||
      cfg.size_bytes % (cfg.line_bytes * cfg.ways) != 0)
    throw std::invalid_argument(
        "timing: a cache's size must be a positive multiple of line_bytes * ways");
  sets_ = std::uint64_t(cfg.size_bytes / (cfg.line_bytes * cfg.ways));
  if ((sets_ & (sets_ - 1)) == 0) set_shift_ = __builtin_ctzll(sets_);
  if ((line_ & (line_ - 1)) == 0) line_shift_ = __builtin_ctz(unsigned(line_));
  ways_v_.resize(std::size_t(sets_) * std::size_t(ways_));
}

CacheModel::Outcome CacheModel::access_search(std::uint64_t line, bool write) {
  const std::uint64_t set = set_shift_ >= 0 ? line & (sets_ - 1) : line % sets_;
  const std::uint64_t tag = set_shift_ >= 0 ? line >> set_shift_ : line / sets_;
  Way* w = &ways_v_[std::size_t(set) * std::size_t(ways_)];
  ++clock_;
  ++stats_.accesses;
  ++(write ? stats_.writes : stats_.reads);
  Outcome o;
  for (int i = 0; i < ways_; ++i) {
    if (w[i].valid && w[i].tag == tag) {
      w[i].used = clock_;
      w[i].dirty = w[i].dirty || write;
      ++stats_.hits;
      o.hit = true;
      o.fill = w[i].fill;
      mru_ = std::size_t(&w[i] - ways_v_.data());
      mru_line_ = line;
      return o;
    }
  }
  // A miss: the first invalid way, else the least recently used.
  Way* victim = &w[0];
  for (int i = 1; i < ways_; ++i)
    if (victim->valid && (!w[i].valid || w[i].used < victim->used)) victim = &w[i];
  ++stats_.misses;
  if (victim->valid && victim->dirty) {
    o.writeback = true;
    ++stats_.writebacks;
  }
  victim->valid = true;
  victim->tag = tag;
  victim->used = clock_;
  victim->dirty = write;
  victim->fill = std::int64_t(fills_++);
  ++stats_.fills;
  o.fill = victim->fill;
  mru_ = std::size_t(victim - ways_v_.data());
  mru_line_ = line;
  return o;
}

std::uint64_t CacheModel::flush() {
  std::uint64_t n = 0;
  for (Way& w : ways_v_) {
    if (w.valid && w.dirty) {
      w.dirty = false;
      ++n;
    }
  }
  stats_.writebacks += n;
  stats_.flushed += n;
  return n;
}

// depth_port and color_port check that every covered pixel of the pass's quads lies in their
// framebuffer surface (an inconsistent trace is refused).
MemPort depth_port(const PassTrace& p, const AddressMap& map, const MemoryConfig& cfg) {
  if (p.depth_surface < 0) return {};
  PortBuilder b("depth", cfg.depth_cache);
  const AddressMap::LevelView& l = framebuffer_level(p, map, std::uint32_t(p.depth_surface));
  b.reserve(p.quads.size());
  for (const QuadWork& q : p.quads) {
    if (q.covered && l.quad_ordered(q.x, q.y)) {  // the quad in one line: its one access
      const std::uint64_t first = b.line_of(l.address(q.x, q.y));
      if (first == b.line_of(l.address(q.x + 1, q.y + 1))) {
        b.one_line(first, p.depth_write && (q.live & q.covered) != 0);
        continue;
      }
    }
    std::uint64_t line[4];
    bool write[4];
    int n = 0;
    for (int i = 0; i < 4; ++i) {
      if (!(q.covered & (1u << i))) continue;
      const int x = q.x + kQuadDx[i], y = q.y + kQuadDy[i];
      if (!l.contains(x, y)) outside_framebuffer(p);
      line[n] = b.line_of(l.address(x, y));
      write[n++] = p.depth_write && (q.live & (1u << i));
    }
    b.job(line, write, n);
  }
  return b.finish();
}

MemPort color_port(const PassTrace& p, const AddressMap& map, const MemoryConfig& cfg) {
  if (p.color_surface < 0 || p.depth_only) return {};
  PortBuilder b("color", cfg.color_cache);
  const AddressMap::LevelView& l = framebuffer_level(p, map, std::uint32_t(p.color_surface));
  b.reserve(p.quads.size());
  for (const QuadWork& q : p.quads) {
    if (q.live && l.quad_ordered(q.x, q.y)) {  // the quad in one line: its one write
      const std::uint64_t first = b.line_of(l.address(q.x, q.y));
      if (first == b.line_of(l.address(q.x + 1, q.y + 1))) {
        b.one_line(first, true);
        continue;
      }
    }
    std::uint64_t line[4];
    const bool write[4] = {true, true, true, true};
    int n = 0;
    for (int i = 0; i < 4; ++i) {
      if (!((q.covered | q.live) & (1u << i))) continue;
      const int x = q.x + kQuadDx[i], y = q.y + kQuadDy[i];
      if (!l.contains(x, y)) outside_framebuffer(p);
      if (q.live & (1u << i)) line[n++] = b.line_of(l.address(x, y));
    }
    if (q.live) b.job(line, write, n);
  }
  return b.finish();
}

MemPort texture_port(const PassTrace& p, const AddressMap& map, const MemoryConfig& cfg) {
  if (p.taps.empty()) return {};
  PortBuilder b("texture", cfg.texture_cache);
  b.reserve(p.quads.size());
  const AddressMap::LevelView* l = nullptr;  // the level of the previous tap
  std::uint32_t ls = 0, ll = 0;
  // Where a level's blocks are its lines (a power-of-two block of exactly line_bytes, the level
  // at a multiple of line_bytes: 4 x 4 RGBA8 in 64-byte lines), the line of (x, y) is the
  // level's first line plus its block's index: no address formed.
  const std::uint64_t line_bytes = std::uint64_t(cfg.texture_cache.line_bytes);
  bool block_lines = false;
  std::uint64_t first_line = 0;
  auto block_line = [&](int x, int y) {
    const int k = l->block_shift;
    return first_line + (std::uint64_t(y) >> k) * l->blocks_x + (std::uint64_t(x) >> k);
  };
  for (const QuadWork& q : p.quads) {
    if (!q.live) continue;
    if (q.fragment != kNoFragment) {
      const FragmentWork& f = p.fragments.at(q.fragment);
      if (std::uint64_t(f.first_tap) + f.tap_count > p.taps.size())
        throw std::invalid_argument("timing: pass " + p.name +
                                    ": inconsistent trace: texel taps beyond the tap records");
      for (std::uint32_t i = 0; i < f.tap_count; ++i) {
        const TexelTap& t = p.taps[f.first_tap + i];
        if (!l || t.surface != ls || t.level != ll) {
          l = map.level(t.surface, t.level);
          ls = t.surface;
          ll = t.level;
          block_lines = l && l->block > 1 && l->block_shift >= 0 &&
                        std::uint64_t(l->block) * l->block * l->bytes == line_bytes &&
                        l->base % line_bytes == 0;
          first_line = block_lines ? l->base / line_bytes : 0;
        }
        // A footprint's four texels lie inside the level when its two corners do.
        if (!l || (t.texels != 1 && t.texels != 4) || !l->contains(t.x, t.y) ||
            (t.texels == 4 && !l->contains(t.x1, t.y1)))
          throw std::invalid_argument("timing: pass " + p.name +
                                      ": inconsistent trace: a texel tap outside its surface");
        if (block_lines) {
          b.lines().add(block_line(t.x, t.y), false);
          if (t.texels == 4 && !l->footprint_ordered(t.x, t.y, t.x1, t.y1))
            for (int k = 1; k < 4; ++k)
              b.lines().add(block_line(t.tx(k), t.ty(k)), false);
          continue;
        }
        if (t.texels == 4 && l->footprint_ordered(t.x, t.y, t.x1, t.y1)) {
          const std::uint64_t first = b.line_of(l->address(t.x, t.y));
          if (first == b.line_of(l->address(t.x1, t.y1))) {  // the footprint in one line
            b.lines().add(first, false);
            continue;
          }
        }
        for (int k = 0; k < t.texels; ++k)
          b.lines().add(b.line_of(l->address(t.tx(k), t.ty(k))), false);
      }
    }
    b.end_job();
  }
  return b.finish();
}

}  // namespace fxr::timing
