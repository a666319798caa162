// The cycle-stepped chain simulation (fxr/timing/timing.hpp has the rules; docs/timing.md,
// "Simulation").
#include <algorithm>
#include <bit>
#include <optional>
#include <stdexcept>

#include "fxr/timing/timing.hpp"

namespace fxr::timing {
namespace {

// The FIFO in front of a stage: the cycle from which each reserved entry can be taken.
// The ring is a power of two of slots, the depth at most that (indices by a mask, no division).
class Fifo {
 public:
  explicit Fifo(int depth)
      : depth_(std::size_t(std::max(depth, 1))),
        slots_(std::bit_ceil(depth_)),
        mask_(slots_.size() - 1) {}
  bool full() const { return count_ == depth_; }
  bool ready(std::uint64_t now) const { return count_ > 0 && slots_[head_] <= now; }
  void push(std::uint64_t ready_at) {
    slots_[(head_ + count_) & mask_] = ready_at;
    ++count_;
    high_water_ = std::max(high_water_, count_);
  }
  void pop() {
    head_ = (head_ + 1) & mask_;
    --count_;
  }
  int high_water() const { return int(high_water_); }
  std::size_t count() const { return count_; }
  std::uint64_t head_ready() const { return slots_[head_]; }  // count() > 0

 private:
  std::size_t depth_;
  std::vector<std::uint64_t> slots_;
  std::size_t mask_;
  std::size_t head_ = 0, count_ = 0, high_water_ = 0;
};

struct Runtime {
  std::size_t next = 0;  // next job
  bool active = false;
  std::uint32_t done = 0, emitted = 0;
  std::uint32_t issued = 0;   // memory requests of the current job issued
  std::uint64_t present = 0;  // cycles with a job in the stage
};

// The memory side of a chain (Mem): the channel and, per port, its fills in flight.
struct PortState {
  const MemPort* port = nullptr;
  std::vector<std::uint64_t> fill_ready;  // per fill issued: the cycle its data is in the cache
  // The fills from `head` on are those that may still hold an MSHR (fills return in issue
  // order, so the ones before head have).
  std::size_t head = 0;
  int high_water = 0;
  std::size_t in_flight(std::uint64_t now) {
    while (head < fill_ready.size() && fill_ready[head] <= now)
      ++head;
    return fill_ready.size() - head;
  }
};

class Channel {
 public:
  explicit Channel(const MemoryChannel& m)
      : bw_(std::uint64_t(m.bytes_per_cycle)), lat_(std::uint64_t(m.latency)) {
    if (bw_ > 0 && (bw_ & (bw_ - 1)) == 0) shift_ = __builtin_ctzll(bw_);
  }
  // The cycle a transfer of `bytes` issued in cycle `now` ends (served in issue order).
  std::uint64_t transfer(std::uint64_t now, std::uint64_t bytes) {
    begin_ = std::max(free_, now * bw_);
    free_ = begin_ + bytes;
    return cycles(free_);
  }
  // The last transfer in byte-time.
  Transfer last(bool write) const { return Transfer{begin_, free_, write}; }
  std::uint64_t latency() const { return lat_; }
  std::uint64_t idle_from() const { return cycles(free_); }

 private:
  // ceil(b / bw): by a shift where bw is a power of two (the default 32).
  std::uint64_t cycles(std::uint64_t b) const {
    return shift_ >= 0 ? (b + bw_ - 1) >> shift_ : (b + bw_ - 1) / bw_;
  }
  int shift_ = -1;
  std::uint64_t bw_, lat_, free_ = 0;  // free_: when the channel is free, in bytes (cycle * bw)
  std::uint64_t begin_ = 0;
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

// Checks the chain and returns each stage's total work.
std::vector<std::uint64_t> check(const std::vector<StageSpec>& stages) {
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const StageSpec& st = stages[s];
    if (st.latency < 1)
      throw std::invalid_argument("timing: stage " + st.name + ": latency must be >= 1");
    if (s > 0 && st.fifo_depth < 1)
      throw std::invalid_argument("timing: stage " + st.name + ": FIFO depth must be >= 1");
    if (!st.wait_for.empty()) {
      if (st.wait_stage <= int(s) || std::size_t(st.wait_stage) >= stages.size() ||
          st.wait_for.size() != st.jobs.size())
        throw std::invalid_argument("timing: stage " + st.name +
                                    ": dependencies on no stage further down, or not one per job");
      const std::size_t n = stages[std::size_t(st.wait_stage)].jobs.size();
      for (const std::uint32_t w : st.wait_for)
        if (w > n)
          throw std::invalid_argument("timing: stage " + st.name + ": a dependency on job " +
                                      std::to_string(w - 1) + " of " +
                                      stages[std::size_t(st.wait_stage)].name + " (" +
                                      std::to_string(n) + " jobs)");
    }
  }
  // One pass over each stage's jobs: its work, what it hands over and what it takes.
  std::vector<std::uint64_t> work(stages.size()), out(stages.size()), in(stages.size());
  for (std::size_t s = 0; s < stages.size(); ++s) {
    std::uint64_t w = 0, o = 0, i = 0;
    for (const Job& j : stages[s].jobs) {
      w += j.work;
      o += j.children;
      i += j.pops ? 1 : 0;
    }
    work[s] = w;
    out[s] = o;
    in[s] = i;
  }
  for (std::size_t s = 0; s + 1 < stages.size(); ++s) {
    if (out[s] != in[s + 1]) {
      throw std::invalid_argument("timing: stage " + stages[s].name + " hands over " +
                                  std::to_string(out[s]) + " items but " + stages[s + 1].name +
                                  " takes " + std::to_string(in[s + 1]));
    }
  }
  return work;
}

// Record, Mem, Deps: separate instantiations, so that the loop without a recording, a memory or
// dependencies is the one it always was (no per-cycle test of a recorder, a port or a wait).
template <bool Record, bool Mem, bool Deps>
ChainResult simulate(const std::vector<StageSpec>& stages, ChainRecording* rec,
                     const MemoryChannel* memory) {
  const std::vector<std::uint64_t> work = check(stages);
  const std::size_t S = stages.size();
  ChainResult res;
  res.stages.resize(S);
  std::vector<Fifo> fifo;
  fifo.reserve(S);
  std::vector<Runtime> rt(S);
  std::vector<std::uint64_t> last_finish;  // per stage: the cycle its latest job finished
  if constexpr (Deps) last_finish.assign(S, 0);
  std::size_t finished = 0;
  int max_latency = 1;
  for (std::size_t s = 0; s < S; ++s) {
    const StageSpec& st = stages[s];
    StageResult& r = res.stages[s];
    r.name = st.name;
    r.latency = st.latency;
    r.fifo_depth = s > 0 ? st.fifo_depth : 0;
    r.jobs = st.jobs.size();
    r.work = work[s];
    fifo.emplace_back(s > 0 ? st.fifo_depth : 1);
    if (st.jobs.empty()) ++finished;
    max_latency = std::max(max_latency, st.latency);
  }
  std::vector<PortState> ports;
  std::optional<Channel> channel;
  if constexpr (Mem) {
    ports.resize(S);
    channel.emplace(*memory);
    res.memory.enabled = true;
    res.memory.bytes_per_cycle = memory->bytes_per_cycle;
    for (std::size_t s = 0; s < S; ++s) {
      const MemPort* p = stages[s].memory.get();
      if (!p || p->empty()) continue;
      ports[s].port = p;
      ports[s].fill_ready.reserve(std::size_t(p->stats.fills));
    }
  }
  std::vector<std::size_t> last_count;
  if constexpr (Record) {
    rec->stages.assign(S, StageRecording{});
    for (std::size_t s = 0; s < S; ++s) {
      rec->stages[s].jobs.resize(stages[s].jobs.size());
    }
    last_count.assign(S, 0);
  }

  // What the loop reads of each stage, side by side.
  struct Hot {
    const Job* jobs;
    std::size_t n;
    std::uint64_t latency;
    const std::uint32_t* wait_for;  // null: no dependencies
    std::size_t wait_stage;
  };
  std::vector<Hot> hot(S);
  for (std::size_t s = 0; s < S; ++s) {
    const StageSpec& st = stages[s];
    hot[s] = Hot{st.jobs.data(), st.jobs.size(), std::uint64_t(st.latency),
                 st.wait_for.empty() ? nullptr : st.wait_for.data(),
                 st.wait_for.empty() ? 0 : std::size_t(st.wait_stage)};
  }
  // Without a recording, a stage that cannot change is not visited until it can (the cycles it
  // sleeps are counted when it wakes): kBlocked, its hand-over refused by a full FIFO, until the
  // next stage pops that FIFO (the next stage is visited first in a cycle, so the pop wakes it
  // in the same cycle; a job with work left does one work cycle in each cycle it slept, and
  // counts as progress in them: `working_until`); kStarved, its FIFO empty or its head not ready,
  // until the head's ready cycle (a push into the empty FIFO sets it). A visit in those cycles
  // would change only the job's present cycles or the starved count, so every counter is the same.
  // kMemory (with a memory): the job's work done and its next request a fill with every MSHR
  // taken, until the fill that frees one returns (no other stage pushes the port's fills, and
  // those return in issue order); its present and memory cycles are counted when it wakes.
  // kDone: every job finished; its idle cycles are counted when the loop ends.
  constexpr bool kSleep = !Record;
  enum : std::uint8_t { kAwake, kBlocked, kDone, kStarved, kMemory };
  std::vector<std::uint8_t> sleep;
  std::vector<std::uint64_t> sleep_from, wake_at;  // first cycle not visited; the wake-up
  if constexpr (kSleep) {
    sleep.assign(S, kAwake);
    sleep_from.assign(S, 0);
    wake_at.assign(S, 0);
    for (std::size_t s = 0; s < S; ++s)
      if (stages[s].jobs.empty()) sleep[s] = kDone;
  }
  constexpr std::uint64_t kNever = ~std::uint64_t(0);
  std::uint64_t now = 0, end = 0, last_progress = 0;
  std::uint64_t working_until = 0;  // the last cycle a kBlocked stage with work left works
  std::uint64_t last_fill = 0;      // the latest return of a fill issued so far
  // Stage b, starved in cycle `now`, sleeps until its FIFO's head is ready (a head ready in the
  // next cycle: not worth the sleep).
  auto sleep_starved = [&](std::size_t b) {
    const std::uint64_t w = fifo[b].count() > 0 ? fifo[b].head_ready() : kNever;
    if (w <= now + 1) return;
    sleep[b] = kStarved;
    sleep_from[b] = now + 1;
    wake_at[b] = w;
  };
  // Stage b's next FIFO was popped in cycle `now`: b is visited again from this cycle on.
  auto wake_blocked = [&](std::size_t b) {
    if (sleep[b] != kBlocked) return;
    const std::uint64_t slept = now - sleep_from[b];
    Runtime& r = rt[b];
    r.present += slept;
    const std::uint32_t work = hot[b].jobs[r.next].work;
    r.done = std::uint32_t(std::min<std::uint64_t>(work, r.done + slept));
    sleep[b] = kAwake;
  };
  while (finished < S) {
    for (std::size_t s = S; s-- > 0;) {
      const Hot& st = hot[s];
      Runtime& r = rt[s];
      StageResult& out = res.stages[s];
      if constexpr (kSleep) {
        if (sleep[s] != kAwake) {
          if (sleep[s] <= kDone || now < wake_at[s]) continue;
          const std::uint64_t slept = now - sleep_from[s];
          if (sleep[s] == kStarved) {
            out.starved += slept;
          } else {  // kMemory
            r.present += slept;
            out.memory += slept;
          }
          sleep[s] = kAwake;
        }
      }
      bool progress = false;
      std::uint64_t need_before = 0;
      const MemPort* port = nullptr;
      if constexpr (Mem) port = ports[s].port;
      if (!r.active) {
        if (r.next == st.n) {
          ++out.idle;
          if constexpr (Record) note(rec->stages[s], StageState::Idle, now);
          continue;
        }
        if constexpr (!Deps) {
          if (s > 0 && st.jobs[r.next].pops) {
            if (!fifo[s].ready(now)) {
              ++out.starved;
              if constexpr (Record) note(rec->stages[s], StageState::Starved, now);
              if constexpr (kSleep) sleep_starved(s);
              continue;
            }
            fifo[s].pop();
            if constexpr (kSleep) wake_blocked(s - 1);
          }
        } else {
          const bool pops = s > 0 && st.jobs[r.next].pops;
          if (pops && !fifo[s].ready(now)) {
            ++out.starved;
            if constexpr (Record) note(rec->stages[s], StageState::Starved, now);
            if constexpr (kSleep) sleep_starved(s);
            continue;
          }
          if (st.wait_for && st.wait_for[r.next] != 0) {
            // The job it waits for (jobs finish in order, at most one per cycle) must have
            // finished before this cycle.
            const std::size_t ws = st.wait_stage;
            const std::size_t w = st.wait_for[r.next] - 1, next = rt[ws].next;
            if (!(next > w && (next - 1 > w || last_finish[ws] < now))) {
              ++out.starved;
              if constexpr (Record) note(rec->stages[s], StageState::Starved, now);
              continue;
            }
          }
          if (pops) {
            fifo[s].pop();
            if constexpr (kSleep) wake_blocked(s - 1);
          }
        }
        r.active = true;
        r.done = r.emitted = r.issued = 0;
        progress = true;
        const Job& j = st.jobs[r.next];
        if (Record || port) {
          need_before = std::max<std::uint64_t>({1, j.work, j.children});
          if (port) need_before = std::max<std::uint64_t>(need_before, port->jobs[r.next].count);
        }
        if constexpr (Record) rec->stages[s].jobs[r.next].first = now;
      } else if (Record || port) {
        const Job& j = st.jobs[r.next];
        need_before = std::max(j.work - r.done, j.children - r.emitted);
        if (port)
          need_before = std::max(need_before, std::uint64_t(port->jobs[r.next].count - r.issued));
      }
      const Job& j = st.jobs[r.next];
      if (r.done < j.work) {
        ++r.done;
        progress = true;
      }
      // Memory: the job's next request, a fill only with an MSHR free.
      bool mem_blocked = false;
      std::uint64_t ready_from = 0;  // the fill this job's results wait for has returned
      if constexpr (Mem) {
        if (port) {
          PortState& ps = ports[s];
          const MemJob& mj = port->jobs[r.next];
          if (r.issued < mj.count) {
            const MemRequest& q = port->requests[mj.first + r.issued];
            if (!q.write && ps.in_flight(now) >= std::size_t(port->mshrs)) {
              mem_blocked = true;
              if constexpr (kSleep) {
                // The first cycle with an MSHR free: the one the mshrs-th newest fill returns.
                const std::uint64_t w =
                    ps.fill_ready[ps.fill_ready.size() - std::size_t(port->mshrs)];
                if (r.done == j.work && w > now + 1) {
                  sleep[s] = kMemory;
                  sleep_from[s] = now + 1;
                  wake_at[s] = w;
                }
              }
            } else {
              const std::uint64_t t = channel->transfer(now, q.bytes);
              if (q.write) {
                res.memory.bytes_written += q.bytes;
              } else {
                res.memory.bytes_read += q.bytes;
                ps.fill_ready.push_back(t + channel->latency());
                last_fill = std::max(last_fill, t + channel->latency());
                ps.high_water = std::max(ps.high_water, int(ps.in_flight(now)));
              }
              if constexpr (Record) rec->transfers.push_back(channel->last(q.write));
              ++r.issued;
              progress = true;
            }
          }
          if (mj.needs >= 0 && std::size_t(mj.needs) < ps.fill_ready.size())
            ready_from = ps.fill_ready[std::size_t(mj.needs)];
        }
      }
      const bool requests_done = !Mem || !port || r.issued == port->jobs[r.next].count;
      bool refused = false;  // kSleep: the hand-over refused by a full FIFO
      if (r.emitted < j.children && requests_done &&
          std::uint64_t(r.done) * j.children >= std::uint64_t(r.emitted + 1) * j.work) {
        const std::uint64_t ready = std::max(now + st.latency, ready_from);
        if (s + 1 == S) {  // leaves the unit
          ++r.emitted;
          progress = true;
          if constexpr (Record) rec->stages[s].handovers.push_back(now);
        } else if (!fifo[s + 1].full()) {
          if constexpr (kSleep) {
            if (sleep[s + 1] == kStarved && fifo[s + 1].count() == 0) wake_at[s + 1] = ready;
          }
          fifo[s + 1].push(ready);
          ++r.emitted;
          progress = true;
          if constexpr (Record) rec->stages[s].handovers.push_back(now);
        } else if (kSleep) {
          refused = true;  // nothing but work cycles until the next stage pops
        }
      }
      ++r.present;
      if (Record || port) {
        std::uint64_t need_after = std::max(j.work - r.done, j.children - r.emitted);
        if (port)
          need_after = std::max(need_after, std::uint64_t(port->jobs[r.next].count - r.issued));
        const bool busy = need_after < need_before;
        if (!busy && mem_blocked) ++out.memory;
        if constexpr (Record)
          note(rec->stages[s],
               busy ? StageState::Busy : (mem_blocked ? StageState::Memory : StageState::Stalled),
               now);
      }
      if (progress) last_progress = now;
      if constexpr (kSleep) {
        if (refused) {
          sleep[s] = kBlocked;
          sleep_from[s] = now + 1;
          working_until = std::max(working_until, now + (j.work - r.done));
        }
      }
      if (r.done == j.work && r.emitted == j.children && requests_done) {
        // Busy: the cycles the job needs unimpeded (one work cycle, one hand-over and one
        // memory request per cycle); the rest of its cycles it was stalled by the FIFO
        // downstream or waiting for an MSHR.
        std::uint64_t need = std::max<std::uint64_t>({1, j.work, j.children});
        if (port) need = std::max<std::uint64_t>(need, port->jobs[r.next].count);
        out.busy += need;
        r.active = false;
        if constexpr (Deps) last_finish[s] = now;
        if constexpr (Record) rec->stages[s].jobs[r.next].last = now;
        end = std::max({end, now + st.latency, ready_from});
        if (++r.next == st.n) {
          ++finished;
          if constexpr (kSleep) {
            sleep[s] = kDone;
            sleep_from[s] = now + 1;
          }
        }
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
    // No progress for longer than any latency since the last progress and since the last fill
    // in flight returned (an item, an MSHR or a result waits for it; a fill queued behind
    // others' transfers returns long after it was issued).
    const std::uint64_t since = std::max({last_progress, last_fill, working_until});
    if (now > since && now - since > std::uint64_t(max_latency) + 2)
      throw std::logic_error("timing: the chain made no progress (a model bug)");
  }
  if constexpr (kSleep) {
    for (std::size_t s = 0; s < S; ++s)
      if (sleep[s] == kDone) res.stages[s].idle += now - sleep_from[s];
  }
  res.cycles = std::max(end, now == 0 ? 0 : now);
  if constexpr (Mem) {
    // The pass ends when the dirty lines are written back (the next pass may read them).
    for (std::size_t s = 0; s < S; ++s) {
      const MemPort* p = ports[s].port;
      if (!p) continue;
      if (p->flush_bytes > 0) {
        channel->transfer(now, p->flush_bytes);
        res.memory.bytes_written += p->flush_bytes;
        if constexpr (Record) rec->transfers.push_back(channel->last(true));
      }
      CacheResult c;
      c.name = p->cache;
      c.stats = p->stats;
      c.mshrs = p->mshrs;
      c.mshr_high_water = ports[s].high_water;
      res.caches.push_back(c);
    }
    res.cycles = std::max(res.cycles, channel->idle_from());
  }
  for (std::size_t s = 0; s < S; ++s) {
    res.stages[s].stalled = rt[s].present - res.stages[s].busy - res.stages[s].memory;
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
  if constexpr (Mem) res.memory_bound = memory_limits(res.stages, res.memory);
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
    case StageState::Memory:
      return "memory";
  }
  return "?";
}

ChainResult simulate_chain(const std::vector<StageSpec>& stages, ChainRecording* rec,
                           const MemoryChannel* memory) {
  bool ports = false;
  for (const StageSpec& st : stages) {
    if (!st.memory || st.memory->empty()) continue;
    ports = true;
    if (st.memory->jobs.size() != st.jobs.size())
      throw std::invalid_argument("timing: stage " + st.name + ": " +
                                  std::to_string(st.memory->jobs.size()) + " memory jobs for " +
                                  std::to_string(st.jobs.size()) + " jobs");
    if (st.memory->mshrs < 1)
      throw std::invalid_argument("timing: stage " + st.name + ": a port needs an MSHR");
  }
  if (ports && !memory)
    throw std::invalid_argument("timing: stages with memory ports but no memory");
  if (memory && (memory->bytes_per_cycle < 1 || memory->latency < 0))
    throw std::invalid_argument("timing: memory bandwidth below 1 or latency below 0");
  bool deps = false;
  for (const StageSpec& st : stages)
    deps |= !st.wait_for.empty();
  if (deps) {
    if (ports) {
      return rec ? simulate<true, true, true>(stages, rec, memory)
                 : simulate<false, true, true>(stages, nullptr, memory);
    }
    return rec ? simulate<true, false, true>(stages, rec, nullptr)
               : simulate<false, false, true>(stages, nullptr, nullptr);
  }
  if (ports) {
    return rec ? simulate<true, true, false>(stages, rec, memory)
               : simulate<false, true, false>(stages, nullptr, memory);
  }
  return rec ? simulate<true, false, false>(stages, rec, nullptr)
             : simulate<false, false, false>(stages, nullptr, nullptr);
}

}  // namespace fxr::timing
