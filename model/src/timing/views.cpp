// The trace files of a recorded frame (fxr/timing/views.hpp, docs/timing.md "Traces").
#include "fxr/timing/views.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace fxr::timing {
namespace {

// Appends a run, merging it with the previous one when they are the same state and adjacent.
void append(std::vector<StateRun>& v, const StateRun& r) {
  if (r.length == 0) return;
  if (!v.empty() && v.back().state == r.state && v.back().start + v.back().length == r.start) {
    v.back().length += r.length;
  } else {
    v.push_back(r);
  }
}

void append(std::vector<FifoSample>& v, const FifoSample& s) {
  if (!v.empty() && v.back().occupancy == s.occupancy) return;
  if (!v.empty() && v.back().cycle == s.cycle) {
    v.back() = s;
    if (v.size() > 1 && v[v.size() - 2].occupancy == s.occupancy) v.pop_back();
    return;
  }
  v.push_back(s);
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", unsigned(c));
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string u64(std::uint64_t v) {
  return std::to_string(v);
}

int stage_index(const PassRecording& p, const std::string& name) {
  for (std::size_t i = 0; i < p.stages.size(); ++i)
    if (p.stages[i].name == name) return int(i);
  return -1;
}

CycleWindow clip(CycleWindow w, std::uint64_t cycles) {
  w.last = std::min(w.last, cycles);
  w.first = std::min(w.first, w.last);
  return w;
}

}  // namespace

std::vector<StageTimeline> frame_timelines(const TimingReport& rep, const FrameRecording& rec) {
  if (rec.passes.size() != rep.passes.size())
    throw std::invalid_argument("timing: the recording is not the report's");
  std::vector<StageTimeline> out;
  for (const StageResult& sr : rep.stages) {
    StageTimeline t;
    t.name = sr.name;
    bool fifo = false;
    for (const PassRecording& p : rec.passes) {
      const int i = stage_index(p, sr.name);
      if (i > 0) {
        fifo = true;
        t.fifo_depth = std::max(t.fifo_depth, p.stages[std::size_t(i)].fifo_depth);
      }
    }
    for (std::size_t k = 0; k < rec.passes.size(); ++k) {
      const PassRecording& p = rec.passes[k];
      const std::uint64_t cycles = rep.passes[k].chain.cycles;
      const int i = stage_index(p, sr.name);
      if (i < 0) {
        append(t.runs, StateRun{p.offset, cycles, StageState::Idle});
      } else {
        for (const StateRun& r : p.chain.stages[std::size_t(i)].runs)
          append(t.runs, StateRun{p.offset + r.start, r.length, r.state});
      }
      if (!fifo) continue;
      append(t.fifo, FifoSample{p.offset, 0});  // every pass starts with its FIFOs empty
      if (i > 0) {
        for (const FifoSample& s : p.chain.stages[std::size_t(i)].fifo)
          append(t.fifo, FifoSample{p.offset + s.cycle, s.occupancy});
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

// ---- memory ------------------------------------------------------------------------------

namespace {

// The bytes the memory moved in each bin of `bin` cycles from cycle `a` (bins.size() of them):
// each transfer's bytes where its byte-time interval falls, pass offsets applied.
void spread_transfers(const TimingReport& rep, const FrameRecording& rec, std::uint64_t a,
                      std::uint64_t bin, std::vector<std::uint64_t>& bins) {
  const std::uint64_t bw = std::uint64_t(std::max(rep.memory.bytes_per_cycle, 1));
  const std::uint64_t lo = a * bw, hi = (a + bin * bins.size()) * bw, step = bin * bw;
  for (const PassRecording& p : rec.passes) {
    const std::uint64_t off = p.offset * bw;
    for (const Transfer& t : p.chain.transfers) {
      std::uint64_t s = std::max(off + t.begin, lo);
      const std::uint64_t e = std::min(off + t.end, hi);
      while (s < e) {
        const std::uint64_t k = (s - lo) / step;
        const std::uint64_t bin_end = lo + (k + 1) * step;
        const std::uint64_t n = std::min(e, bin_end) - s;
        bins[std::size_t(k)] += n;
        s += n;
      }
    }
  }
}

}  // namespace

// ---- Chrome trace ------------------------------------------------------------------------

ChromeTrace::ChromeTrace(const TimingReport& rep, const FrameRecording& rec, CycleWindow window,
                         const std::string& title)
    : title_(title), window_(clip(window, rep.cycles)), clock_mhz_(rep.clock_mhz) {
  const std::uint64_t a = window_.first, b = window_.last;
  for (std::size_t k = 0; k < rep.passes.size(); ++k) {
    passes_.push_back(rep.passes[k].name);
    const std::uint64_t s = std::max(a, rec.passes[k].offset);
    const std::uint64_t e = std::min(b, rec.passes[k].offset + rep.passes[k].chain.cycles);
    if (s < e) events_.push_back(Event{s, e - s, 0, 'X', std::uint8_t(k)});
  }
  const std::vector<StageTimeline> tl = frame_timelines(rep, rec);
  for (std::size_t i = 0; i < tl.size(); ++i) {
    stages_.push_back(tl[i].name);
    for (const StateRun& r : tl[i].runs) {
      if (r.state == StageState::Idle) continue;
      const std::uint64_t s = std::max(a, r.start), e = std::min(b, r.start + r.length);
      if (s < e)
        events_.push_back(Event{s, e - s, std::uint32_t(1 + i), 'X', std::uint8_t(r.state)});
    }
  }
  if (rep.memory.enabled && a < b) memory_counters(rep, rec);
  for (std::size_t i = 0; i < tl.size(); ++i) {
    if (tl[i].fifo.empty() || a >= b) continue;
    const std::uint32_t c = std::uint32_t(counters_.size());
    counters_.push_back(tl[i].name + " FIFO");
    counter_arg_.push_back("occupancy");
    // The occupancy at the window's first cycle, then every change inside the window.
    std::uint32_t at_first = 0;
    for (const FifoSample& f : tl[i].fifo)
      if (f.cycle <= a) at_first = f.occupancy;
    events_.push_back(Event{a, at_first, c, 'C', 0});
    for (const FifoSample& f : tl[i].fifo)
      if (f.cycle > a && f.cycle < b) events_.push_back(Event{f.cycle, f.occupancy, c, 'C', 0});
  }
}

// Per cache its hit rate, and the memory's bandwidth use, over kMemoryCounterBins bins of the
// window: a cache's accesses counted at the first cycle of the job that made them, a transfer's
// bytes in the cycles the memory moved them.
void ChromeTrace::memory_counters(const TimingReport& rep, const FrameRecording& rec) {
  const std::uint64_t a = window_.first, b = window_.last;
  const std::uint64_t bin =
      std::max<std::uint64_t>(1, (b - a + kMemoryCounterBins - 1) / kMemoryCounterBins);
  const std::size_t bins = std::size_t((b - a + bin - 1) / bin);
  std::vector<std::string> caches;
  std::vector<std::vector<std::uint64_t>> acc, hit;
  std::vector<std::uint64_t> bytes(bins, 0);
  for (const PassRecording& p : rec.passes) {
    for (std::size_t s = 0; s < p.stages.size(); ++s) {
      const MemPort* port = p.stages[s].memory.get();
      if (!port || port->empty()) continue;
      std::size_t c = 0;
      while (c < caches.size() && caches[c] != port->cache)
        ++c;
      if (c == caches.size()) {
        caches.push_back(port->cache);
        acc.emplace_back(bins, 0);
        hit.emplace_back(bins, 0);
      }
      const std::vector<JobSpan>& spans = p.chain.stages[s].jobs;
      for (std::size_t j = 0; j < port->jobs.size() && j < spans.size(); ++j) {
        const std::uint64_t t = p.offset + spans[j].first;
        if (t < a || t >= b) continue;
        acc[c][std::size_t((t - a) / bin)] += port->jobs[j].accesses;
        hit[c][std::size_t((t - a) / bin)] += port->jobs[j].hits;
      }
    }
  }
  spread_transfers(rep, rec, a, bin, bytes);
  // Values in parts per million (the events hold integers).
  for (std::size_t c = 0; c < caches.size(); ++c) {
    const std::uint32_t id = std::uint32_t(counters_.size());
    counters_.push_back(caches[c] + " cache hit rate");
    counter_arg_.push_back("ppm");
    for (std::size_t k = 0; k < bins; ++k) {
      if (acc[c][k] == 0) continue;
      events_.push_back(Event{a + k * bin, hit[c][k] * 1'000'000 / acc[c][k], id, 'C', 0});
    }
  }
  const std::uint32_t id = std::uint32_t(counters_.size());
  counters_.push_back("memory bandwidth use");
  counter_arg_.push_back("ppm");
  const std::uint64_t bw = std::uint64_t(std::max(rep.memory.bytes_per_cycle, 1));
  for (std::size_t k = 0; k < bins; ++k) {
    const std::uint64_t len = std::min(bin, b - (a + k * bin));
    events_.push_back(Event{a + k * bin, bytes[k] * 1'000'000 / (bw * len), id, 'C', 0});
  }
}

std::uint64_t ChromeTrace::events() const {
  return 1 + 2 * (1 + stages_.size()) + events_.size();  // process name, thread names and orders
}

void ChromeTrace::write(std::ostream& os) const {
  char clock[64];
  std::snprintf(clock, sizeof clock, "%g", clock_mhz_);
  os << "{\"displayTimeUnit\":\"ns\",\"otherData\":{\"time_unit\":\"1 us of trace time = 1 "
        "cycle\",\"clock_mhz\":"
     << clock << ",\"window_first_cycle\":" << window_.first
     << ",\"window_last_cycle\":" << window_.last << "},\"traceEvents\":[\n";
  os << "{\"name\":\"process_name\",\"ph\":\"M\",\"pid\":1,\"tid\":0,\"args\":{\"name\":"
     << json_string("fxraster timing " + title_) << "}}";
  auto thread = [&](std::uint32_t tid, const std::string& name) {
    os << ",\n{\"name\":\"thread_name\",\"ph\":\"M\",\"pid\":1,\"tid\":" << tid
       << ",\"args\":{\"name\":" << json_string(name) << "}}";
    os << ",\n{\"name\":\"thread_sort_index\",\"ph\":\"M\",\"pid\":1,\"tid\":" << tid
       << ",\"args\":{\"sort_index\":" << tid << "}}";
  };
  thread(0, "passes");
  for (std::size_t i = 0; i < stages_.size(); ++i)
    thread(std::uint32_t(1 + i), stages_[i]);
  for (const Event& e : events_) {
    if (e.ph == 'X') {
      const std::string n = e.track == 0 ? json_string(passes_[e.state])
                                         : std::string("\"") + name(StageState(e.state)) + "\"";
      os << ",\n{\"name\":" << n << ",\"cat\":\"" << (e.track == 0 ? "pass" : "stage")
         << "\",\"ph\":\"X\",\"pid\":1,\"tid\":" << e.track << ",\"ts\":" << e.ts
         << ",\"dur\":" << e.dur_or_value << "}";
    } else {
      os << ",\n{\"name\":" << json_string(counters_[e.track])
         << ",\"ph\":\"C\",\"pid\":1,\"tid\":0,\"ts\":" << e.ts << ",\"args\":{\""
         << counter_arg_[e.track] << "\":" << e.dur_or_value << "}}";
    }
  }
  os << "\n]}\n";
}

// ---- Kanata pipeview ---------------------------------------------------------------------

namespace {

enum Order : std::uint32_t { kI = 0, kL = 1, kE = 2, kS = 3, kR = 4 };

struct Span {
  std::uint64_t first = UINT64_MAX, last = 0;
  std::uint64_t jobs = 0;
  bool empty() const { return jobs == 0; }
};

}  // namespace

Pipeview::Pipeview(const TimingReport& rep, const FrameRecording& rec, CycleWindow window,
                   PipeviewUnit unit) {
  if (rec.passes.size() != rep.passes.size())
    throw std::invalid_argument("timing: the recording is not the report's");
  window = clip(window, rep.cycles);
  std::uint64_t file_id = 0, retired = 0;
  for (std::size_t k = 0; k < rec.passes.size(); ++k) {
    const PassRecording& p = rec.passes[k];
    const std::size_t S = p.stages.size();
    if (S == 0) continue;
    std::size_t root = 0;
    if (unit == PipeviewUnit::Quad) {
      const int d = stage_index(p, "depth");
      if (d < 0) continue;
      root = std::size_t(d);
    }
    const std::size_t n = p.stages[root].jobs.size();
    // owner[s][j]: the root job (instruction) that job j of stage s works for. Item m of the FIFO
    // in front of stage s is the m-th item stage s - 1 handed over (the chain is in order); a
    // continuation job works for the same instruction as the job before it.
    std::vector<std::vector<std::uint32_t>> owner(S);
    owner[root].resize(n);
    for (std::size_t j = 0; j < n; ++j)
      owner[root][j] = std::uint32_t(j);
    for (std::size_t s = root + 1; s < S; ++s) {
      std::vector<std::uint32_t> items;
      const std::vector<Job>& up = p.stages[s - 1].jobs;
      for (std::size_t j = 0; j < up.size(); ++j)
        items.insert(items.end(), up[j].children, owner[s - 1][j]);
      const std::vector<Job>& jobs = p.stages[s].jobs;
      owner[s].resize(jobs.size());
      std::size_t m = 0;
      for (std::size_t j = 0; j < jobs.size(); ++j) {
        if (jobs[j].pops) {
          owner[s][j] = items.at(m++);
        } else {
          if (j == 0) throw std::invalid_argument("timing: a first job that takes no item");
          owner[s][j] = owner[s][j - 1];
        }
      }
    }
    // Per instruction and stage: the cycles of its jobs there.
    const std::size_t first_stage = unit == PipeviewUnit::Quad && root > 0 ? root - 1 : root;
    std::vector<std::vector<Span>> span(S, std::vector<Span>(n));
    for (std::size_t s = root; s < S; ++s) {
      for (std::size_t j = 0; j < p.stages[s].jobs.size(); ++j) {
        Span& sp = span[s][owner[s][j]];
        const JobSpan& js = p.chain.stages[s].jobs[j];
        sp.first = std::min(sp.first, js.first);
        sp.last = std::max(sp.last, js.last);
        ++sp.jobs;
      }
    }
    if (first_stage < root) {
      // Quads: the coverage cycles since the previous quad of the same tile job (or the job's
      // start) up to this quad's hand-over.
      const std::vector<Job>& cj = p.stages[first_stage].jobs;
      const std::vector<std::uint64_t>& ho = p.chain.stages[first_stage].handovers;
      std::size_t m = 0;
      for (std::size_t j = 0; j < cj.size(); ++j) {
        for (std::uint32_t c = 0; c < cj[j].children; ++c, ++m) {
          Span& sp = span[first_stage][m];
          sp.first = c == 0 ? p.chain.stages[first_stage].jobs[j].first : ho[m - 1] + 1;
          sp.last = ho[m];
          sp.jobs = 1;
        }
      }
    }
    std::vector<std::vector<StateRun>> stall_runs(S);
    for (std::size_t s = 0; s < S; ++s)
      for (const StateRun& r : p.chain.stages[s].runs)
        if (r.state == StageState::Stalled || r.state == StageState::Memory)
          stall_runs[s].push_back(r);
    const char* unit_name = unit == PipeviewUnit::Quad ? "quad" : "triangle";
    for (std::size_t id = 0; id < n; ++id) {
      // The stages it reached, in order; a stage is drawn until the next one starts.
      std::vector<std::size_t> reached;
      for (std::size_t s = first_stage; s < S; ++s)
        if (!span[s][id].empty()) reached.push_back(s);
      if (reached.empty()) continue;
      std::vector<std::uint64_t> b(reached.size()), e(reached.size());
      for (std::size_t r = 0; r < reached.size(); ++r) {
        b[r] = p.offset + span[reached[r]][id].first;
        e[r] = p.offset + span[reached[r]][id].last + 1;
      }
      for (std::size_t r = 0; r + 1 < reached.size(); ++r)
        e[r] = std::min(e[r], b[r + 1]);
      const std::uint64_t start = b.front(), end = e.back();
      if (end <= window.first || start >= window.last) continue;
      const std::uint64_t f = file_id++;
      const std::string fs = u64(f) + "\t";
      lines_.push_back({start, kI, f, "I\t" + fs + u64(id) + "\t" + u64(k)});
      lines_.push_back(
          {start, kL, f, "L\t" + fs + "0\t" + p.name + " " + unit_name + " " + u64(id)});
      std::string detail = "L\t" + fs + "1\t";
      for (std::size_t r = 0; r < reached.size(); ++r) {
        const Span& sp = span[reached[r]][id];
        detail += (r ? "; " : "") + p.stages[reached[r]].name + " " + u64(sp.jobs) + " job(s) " +
                  u64(p.offset + sp.first) + ".." + u64(p.offset + sp.last);
      }
      lines_.push_back({start, kL, f, detail});
      for (std::size_t r = 0; r < reached.size(); ++r) {
        const std::string& sn = p.stages[reached[r]].name;
        lines_.push_back({b[r], kS, f, "S\t" + fs + "0\t" + sn});
        lines_.push_back({e[r], kE, f, "E\t" + fs + "0\t" + sn});
        // Lane 1: the stage's stalled cycles while it worked for this instruction.
        if (b[r] >= e[r]) continue;
        const std::vector<StateRun>& st = stall_runs[reached[r]];
        const std::uint64_t lo = b[r] - p.offset, hi = e[r] - p.offset;
        auto it = std::lower_bound(
            st.begin(), st.end(), lo,
            [](const StateRun& x, std::uint64_t c) { return x.start + x.length <= c; });
        for (; it != st.end() && it->start < hi; ++it) {
          const std::uint64_t s0 = std::max(lo, it->start) + p.offset;
          const std::uint64_t s1 = std::min(hi, it->start + it->length) + p.offset;
          lines_.push_back({s0, kS, f, "S\t" + fs + "1\tstall"});
          lines_.push_back({s1, kE, f, "E\t" + fs + "1\tstall"});
        }
      }
      // Retired when it reached the pass's last stage; flushed (type 1) when its work ended
      // before (a dropped or culled triangle, a quad with no live pixel after depth).
      const bool complete = reached.back() == S - 1;
      lines_.push_back({end, kR, f, "R\t" + fs + u64(retired++) + "\t" + (complete ? "0" : "1")});
      ++instructions_;
    }
  }
  std::stable_sort(lines_.begin(), lines_.end(), [](const Line& x, const Line& y) {
    if (x.cycle != y.cycle) return x.cycle < y.cycle;
    if (x.order != y.order) return x.order < y.order;
    return x.id < y.id;
  });
}

std::uint64_t Pipeview::lines() const {
  std::uint64_t n = 2 + lines_.size();  // the header and C=
  for (std::size_t i = 1; i < lines_.size(); ++i)
    n += lines_[i].cycle != lines_[i - 1].cycle ? 1 : 0;  // a C command
  return n;
}

void Pipeview::write(std::ostream& os) const {
  os << "Kanata\t0004\n";
  std::uint64_t now = lines_.empty() ? 0 : lines_.front().cycle;
  os << "C=\t" << now << "\n";
  for (const Line& l : lines_) {
    if (l.cycle != now) {
      os << "C\t" << (l.cycle - now) << "\n";
      now = l.cycle;
    }
    os << l.text << "\n";
  }
}

// ---- utilization -------------------------------------------------------------------------

std::uint64_t utilization_rows(const TimingReport& rep, std::uint64_t window) {
  return window ? (rep.cycles + window - 1) / window : 0;
}

void write_utilization_csv(std::ostream& os, const TimingReport& rep, const FrameRecording& rec,
                           std::uint64_t window) {
  if (window == 0) throw std::invalid_argument("timing: a utilization window of 0 cycles");
  const std::vector<StageTimeline> tl = frame_timelines(rep, rec);
  const bool mem = rep.memory.enabled;
  os << "first_cycle,cycles";
  for (const StageTimeline& t : tl) {
    os << "," << t.name << ".busy," << t.name << ".stalled," << t.name << ".starved";
    if (mem) os << "," << t.name << ".memory";
  }
  if (mem) os << ",memory.bandwidth";
  os << "\n";
  std::vector<std::uint64_t> bytes;  // per window: bytes the memory moved in it
  if (mem) {
    bytes.assign(std::size_t(utilization_rows(rep, window)), 0);
    spread_transfers(rep, rec, 0, window, bytes);
  }
  std::vector<std::size_t> pos(tl.size(), 0);
  char buf[32];
  for (std::uint64_t a = 0; a < rep.cycles; a += window) {
    const std::uint64_t b = std::min(rep.cycles, a + window);
    os << a << "," << (b - a);
    for (std::size_t i = 0; i < tl.size(); ++i) {
      std::uint64_t n[5] = {0, 0, 0, 0, 0};
      const std::vector<StateRun>& runs = tl[i].runs;
      std::size_t& r = pos[i];
      while (r < runs.size() && runs[r].start + runs[r].length <= a)
        ++r;
      for (std::size_t q = r; q < runs.size() && runs[q].start < b; ++q) {
        const std::uint64_t s = std::max(a, runs[q].start);
        const std::uint64_t e = std::min(b, runs[q].start + runs[q].length);
        n[std::size_t(runs[q].state)] += e - s;
      }
      for (const StageState st :
           {StageState::Busy, StageState::Stalled, StageState::Starved, StageState::Memory}) {
        if (st == StageState::Memory && !mem) continue;
        std::snprintf(buf, sizeof buf, ",%.6f", double(n[std::size_t(st)]) / double(b - a));
        os << buf;
      }
    }
    if (mem) {
      std::snprintf(buf, sizeof buf, ",%.6f",
                    double(bytes[std::size_t(a / window)]) /
                        (double(rep.memory.bytes_per_cycle) * double(b - a)));
      os << buf;
    }
    os << "\n";
  }
}

}  // namespace fxr::timing
