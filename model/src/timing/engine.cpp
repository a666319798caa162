// The cycle-stepped chain simulation (fxr/timing/timing.hpp has the rules; docs/timing.md,
// "Simulation").
#include <algorithm>
#include <stdexcept>

#include "fxr/timing/timing.hpp"

namespace fxr::timing {
namespace {

// The FIFO in front of a stage: the cycle from which each reserved entry can be taken.
class Fifo {
 public:
  explicit Fifo(int depth) : slots_(std::size_t(std::max(depth, 1))) {}
  bool full() const { return count_ == slots_.size(); }
  bool ready(std::uint64_t now) const { return count_ > 0 && slots_[head_] <= now; }
  void push(std::uint64_t ready_at) {
    slots_[(head_ + count_) % slots_.size()] = ready_at;
    ++count_;
    high_water_ = std::max(high_water_, count_);
  }
  void pop() {
    head_ = (head_ + 1) % slots_.size();
    --count_;
  }
  int high_water() const { return int(high_water_); }
  std::size_t count() const { return count_; }

 private:
  std::vector<std::uint64_t> slots_;
  std::size_t head_ = 0, count_ = 0, high_water_ = 0;
};

struct Runtime {
  std::size_t next = 0;  // next job
  bool active = false;
  std::uint32_t done = 0, emitted = 0;
  std::uint64_t present = 0;  // cycles with a job in the stage
};

// The per-cycle state of one stage as maximal runs (only with a recording).
void note(StageRecording& r, StageState state, std::uint64_t now) {
  if (!r.runs.empty() && r.runs.back().state == state &&
      r.runs.back().start + r.runs.back().length == now) {
    ++r.runs.back().length;
  } else {
    r.runs.push_back(StateRun{now, 1, state});
  }
}

void check(const std::vector<StageSpec>& stages) {
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const StageSpec& st = stages[s];
    if (st.latency < 1)
      throw std::invalid_argument("timing: stage " + st.name + ": latency must be >= 1");
    if (s > 0 && st.fifo_depth < 1)
      throw std::invalid_argument("timing: stage " + st.name + ": FIFO depth must be >= 1");
    if (s + 1 < stages.size()) {
      std::uint64_t out = 0, in = 0;
      for (const Job& j : st.jobs)
        out += j.children;
      for (const Job& j : stages[s + 1].jobs)
        in += j.pops ? 1 : 0;
      if (out != in) {
        throw std::invalid_argument("timing: stage " + st.name + " hands over " +
                                    std::to_string(out) + " items but " + stages[s + 1].name +
                                    " takes " + std::to_string(in));
      }
    }
  }
}

// Record: a separate instantiation, so that the loop without a recording is the one it always
// was (no per-cycle test of a recorder).
template <bool Record>
ChainResult simulate(const std::vector<StageSpec>& stages, ChainRecording* rec) {
  check(stages);
  const std::size_t S = stages.size();
  ChainResult res;
  res.stages.resize(S);
  std::vector<Fifo> fifo;
  fifo.reserve(S);
  std::vector<Runtime> rt(S);
  std::size_t finished = 0;
  int max_latency = 1;
  for (std::size_t s = 0; s < S; ++s) {
    const StageSpec& st = stages[s];
    StageResult& r = res.stages[s];
    r.name = st.name;
    r.latency = st.latency;
    r.fifo_depth = s > 0 ? st.fifo_depth : 0;
    r.jobs = st.jobs.size();
    for (const Job& j : st.jobs)
      r.work += j.work;
    fifo.emplace_back(s > 0 ? st.fifo_depth : 1);
    if (st.jobs.empty()) ++finished;
    max_latency = std::max(max_latency, st.latency);
  }
  std::vector<std::size_t> last_count;
  if constexpr (Record) {
    rec->stages.assign(S, StageRecording{});
    for (std::size_t s = 0; s < S; ++s) {
      rec->stages[s].jobs.resize(stages[s].jobs.size());
    }
    last_count.assign(S, 0);
  }

  std::uint64_t now = 0, end = 0, last_progress = 0;
  while (finished < S) {
    for (std::size_t s = S; s-- > 0;) {
      const StageSpec& st = stages[s];
      Runtime& r = rt[s];
      StageResult& out = res.stages[s];
      bool progress = false;
      std::uint64_t need_before = 0;
      if (!r.active) {
        if (r.next == st.jobs.size()) {
          ++out.idle;
          if constexpr (Record) note(rec->stages[s], StageState::Idle, now);
          continue;
        }
        if (s > 0 && st.jobs[r.next].pops) {
          if (!fifo[s].ready(now)) {
            ++out.starved;
            if constexpr (Record) note(rec->stages[s], StageState::Starved, now);
            continue;
          }
          fifo[s].pop();
        }
        r.active = true;
        r.done = r.emitted = 0;
        progress = true;
        if constexpr (Record) {
          const Job& j = st.jobs[r.next];
          need_before = std::max<std::uint64_t>({1, j.work, j.children});
          rec->stages[s].jobs[r.next].first = now;
        }
      } else if constexpr (Record) {
        const Job& j = st.jobs[r.next];
        need_before = std::max(j.work - r.done, j.children - r.emitted);
      }
      const Job& j = st.jobs[r.next];
      if (r.done < j.work) {
        ++r.done;
        progress = true;
      }
      if (r.emitted < j.children &&
          std::uint64_t(r.done) * j.children >= std::uint64_t(r.emitted + 1) * j.work) {
        if (s + 1 == S) {  // leaves the unit
          ++r.emitted;
          progress = true;
          if constexpr (Record) rec->stages[s].handovers.push_back(now);
        } else if (!fifo[s + 1].full()) {
          fifo[s + 1].push(now + std::uint64_t(st.latency));
          ++r.emitted;
          progress = true;
          if constexpr (Record) rec->stages[s].handovers.push_back(now);
        }
      }
      ++r.present;
      if constexpr (Record) {
        const std::uint64_t need_after = std::max(j.work - r.done, j.children - r.emitted);
        note(rec->stages[s], need_after < need_before ? StageState::Busy : StageState::Stalled,
             now);
      }
      if (progress) last_progress = now;
      if (r.done == j.work && r.emitted == j.children) {
        // Busy: the cycles the job needs unimpeded (one work cycle and one hand-over per cycle);
        // the rest of its cycles it was stalled by the FIFO downstream.
        out.busy += std::max<std::uint64_t>({1, j.work, j.children});
        r.active = false;
        if constexpr (Record) rec->stages[s].jobs[r.next].last = now;
        end = std::max(end, now + std::uint64_t(st.latency));
        if (++r.next == st.jobs.size()) ++finished;
      }
    }
    if constexpr (Record) {
      for (std::size_t s = 1; s < S; ++s) {
        if (fifo[s].count() != last_count[s]) {
          last_count[s] = fifo[s].count();
          rec->stages[s].fifo.push_back(FifoSample{now, std::uint32_t(last_count[s])});
        }
      }
    }
    ++now;
    if (now - last_progress > std::uint64_t(max_latency) + 2)
      throw std::logic_error("timing: the chain made no progress (a model bug)");
  }
  res.cycles = std::max(end, now == 0 ? 0 : now);
  for (std::size_t s = 0; s < S; ++s) {
    res.stages[s].stalled = rt[s].present - res.stages[s].busy;
    res.stages[s].idle += res.cycles - now;
    if constexpr (Record) {
      for (std::uint64_t c = now; c < res.cycles; ++c)
        note(rec->stages[s], StageState::Idle, c);
    }
  }
  for (std::size_t s = 0; s < S; ++s) {
    res.stages[s].fifo_high_water = s > 0 ? fifo[s].high_water() : 0;
    if (res.stages[s].busy > 0 &&
        (res.bottleneck < 0 || res.stages[s].busy > res.stages[std::size_t(res.bottleneck)].busy))
      res.bottleneck = int(s);
  }
  return res;
}

}  // namespace

const char* name(StageState s) {
  switch (s) {
    case StageState::Idle:
      return "idle";
    case StageState::Starved:
      return "starved";
    case StageState::Busy:
      return "busy";
    case StageState::Stalled:
      return "stalled";
  }
  return "?";
}

ChainResult simulate_chain(const std::vector<StageSpec>& stages, ChainRecording* rec) {
  return rec ? simulate<true>(stages, rec) : simulate<false>(stages, nullptr);
}

}  // namespace fxr::timing
