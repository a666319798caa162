// The chain simulation (fxr/timing/timing.hpp) against cycle counts derived by hand from its
// stated rules, and its monotonicity and determinism properties on random chains.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

#include "common/seed.hpp"
#include "fxr/timing/timing.hpp"

namespace {

using fxr::timing::ChainResult;
using fxr::timing::Job;
using fxr::timing::simulate_chain;
using fxr::timing::StageSpec;

std::vector<Job> jobs(std::size_t n, std::uint32_t work, std::uint32_t children) {
  return std::vector<Job>(n, Job{work, children, true});
}

// One stage, N jobs of w cycles, latency L: job i occupies cycles [i w, (i + 1) w - 1], its result
// is valid L cycles after its last one, so the frame is N w - 1 + L cycles; with w = 1 that is
// L + N - 1, the pipeline formula of unit_timing.hpp.
TEST(TimingEngine, OneStageNItemsAtRatePlusLatency) {
  for (const auto& [n, w, L] : {std::tuple{10u, 3u, 5}, {1000u, 1u, 3}, {1u, 1u, 1}, {7u, 2u, 1}}) {
    const ChainResult r = simulate_chain({StageSpec{"s", L, 0, jobs(n, w, 0)}});
    EXPECT_EQ(r.cycles, std::uint64_t(n) * w - 1 + std::uint64_t(L)) << n << " " << w << " " << L;
    ASSERT_EQ(r.stages.size(), 1u);
    EXPECT_EQ(r.stages[0].busy, std::uint64_t(n) * w);
    EXPECT_EQ(r.stages[0].starved, 0u);
    EXPECT_EQ(r.stages[0].stalled, 0u);
    EXPECT_EQ(r.stages[0].idle, std::uint64_t(L) - 1);
    EXPECT_EQ(r.bottleneck, 0);
  }
}

// A dependency on a job further down (StageSpec::wait_for), by hand: a producer A of three
// one-cycle jobs (latency 2) into B (FIFO 4, latency 1) of one-cycle jobs; A's third job waits
// for B's first. Without it A hands over in cycles 0, 1, 2, B takes the items in 2, 3, 4 and the
// frame is 5 cycles. With it: B's first job runs in cycle 2; A, visited after B in that cycle,
// sees it finished in this cycle, not an earlier one, and waits (starved) until 3; its item is
// usable from 5, B runs it in 5 (starved in 0, 1 and 4): 6 cycles. A's idle cycles: 4, 5.
TEST(TimingEngine, AJobWaitsForADownstreamJobByHand) {
  std::vector<StageSpec> st{StageSpec{"a", 2, 0, jobs(3, 1, 1)},
                            StageSpec{"b", 1, 4, jobs(3, 1, 0)}};
  ChainResult r = simulate_chain(st);
  EXPECT_EQ(r.cycles, 5u);
  st[0].wait_stage = 1;
  st[0].wait_for = {0, 0, 1};
  fxr::timing::ChainRecording rec;
  r = simulate_chain(st, &rec);
  EXPECT_EQ(r.cycles, 6u);
  EXPECT_EQ(r.stages[0].busy, 3u);
  EXPECT_EQ(r.stages[0].starved, 1u);
  EXPECT_EQ(r.stages[0].stalled, 0u);
  EXPECT_EQ(r.stages[0].idle, 2u);
  EXPECT_EQ(r.stages[1].starved, 3u);
  EXPECT_EQ(rec.stages[0].jobs[2].first, 3u);
  EXPECT_EQ(rec.stages[1].jobs[2].first, 5u);
  const ChainResult plain = simulate_chain(st);  // the recording changes nothing
  EXPECT_EQ(plain.cycles, r.cycles);
  EXPECT_EQ(plain.stages[0].starved, r.stages[0].starved);
  EXPECT_EQ(plain.stages[1].starved, r.stages[1].starved);
  // Waiting for B's last job: A's third job starts after B's second ran (cycle 3): cycle 4,
  // its item usable from 6, B runs it in 6: 7 cycles.
  st[0].wait_for = {0, 0, 2};
  EXPECT_EQ(simulate_chain(st).cycles, 7u);
  // Refused: a dependency on no stage further down, on a job that does not exist, or not one
  // entry per job.
  st[0].wait_for = {0, 0, 4};
  EXPECT_THROW(simulate_chain(st), std::invalid_argument);
  st[0].wait_for = {0, 1};
  EXPECT_THROW(simulate_chain(st), std::invalid_argument);
  st[0].wait_for = {0, 0, 1};
  st[0].wait_stage = 0;
  EXPECT_THROW(simulate_chain(st), std::invalid_argument);
}

TEST(TimingEngine, EmptyChainTakesNoCycles) {
  const ChainResult r = simulate_chain({StageSpec{"a", 3, 0, {}}, StageSpec{"b", 2, 4, {}}});
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_EQ(r.bottleneck, -1);
}

// A producer of one-cycle jobs (latency 1) into a consumer of 3-cycle jobs through a FIFO of
// depth d. Item i is handed over in cycle p_i; it is usable from p_i + 1, the consumer takes item
// j in cycle 1 + 3 j (it is never starved after the first). A slot is free for item i once item
// i - d has been taken (in the same cycle, stages being visited downstream first), so
//   p_i = i for i < d,  p_i = max(i, 1 + 3 (i - d)) for i >= d.
// The producer is present from cycle 0 to p_{N-1}, busy N of them: stalled = p_{N-1} - (N - 1)
// = max(0, 2N - 3d - 1). The consumer's last job ends in cycle 3N, valid at 3N + 1. The FIFO
// holds at most d; unthrottled, after cycle t (<= N - 1) it holds t + 1 handed over less
// floor((t - 1) / 3) + 1 taken, most at t = N - 1: 20 - 7 = 13 for N = 20.
TEST(TimingEngine, SlowConsumerBehindAFifoStallsTheProducerByHand) {
  for (const int d : {1, 2, 3, 5, 8, 40}) {
    const int N = 20;
    const ChainResult r = simulate_chain(
        {StageSpec{"fast", 1, 0, jobs(N, 1, 1)}, StageSpec{"slow", 1, d, jobs(N, 3, 0)}});
    const int stalled = std::max(0, 2 * N - 3 * d - 1);
    EXPECT_EQ(r.cycles, std::uint64_t(3 * N + 1)) << d;
    EXPECT_EQ(r.stages[0].busy, std::uint64_t(N)) << d;
    EXPECT_EQ(r.stages[0].stalled, std::uint64_t(stalled)) << d;
    EXPECT_EQ(r.stages[0].starved, 0u);
    EXPECT_EQ(r.stages[1].busy, std::uint64_t(3 * N));
    EXPECT_EQ(r.stages[1].starved, 1u);  // cycle 0: item 0 is usable from cycle 1
    EXPECT_EQ(r.stages[1].stalled, 0u);
    EXPECT_EQ(r.stages[1].fifo_high_water, std::min(d, 13)) << d;
    EXPECT_EQ(r.bottleneck, 1);
    // Every cycle of the frame is accounted for exactly once.
    for (const auto& s : r.stages)
      EXPECT_EQ(s.busy + s.starved + s.stalled + s.idle, r.cycles) << s.name;
  }
}

// Producer 2 cycles per job, consumer 1: the producer hands item i over in cycle 2i + 1, the
// consumer takes it in 2i + 2 and its result is valid in 2i + 3: 2N + 1 cycles; the consumer
// starves in cycles 0, 1 and every odd cycle after (N + 1). Swapping the costs moves the
// bottleneck downstream: the producer runs at 1 per cycle until the FIFO is full.
TEST(TimingEngine, BottleneckSwitchesWithTheSlowerStage) {
  const int N = 50;
  const ChainResult a =
      simulate_chain({StageSpec{"p", 1, 0, jobs(N, 2, 1)}, StageSpec{"c", 1, 4, jobs(N, 1, 0)}});
  EXPECT_EQ(a.cycles, std::uint64_t(2 * N + 1));
  EXPECT_EQ(a.bottleneck, 0);
  EXPECT_EQ(a.stages[1].starved, std::uint64_t(N + 1));
  EXPECT_EQ(a.stages[0].idle, 1u);
  const ChainResult b =
      simulate_chain({StageSpec{"p", 1, 0, jobs(N, 1, 1)}, StageSpec{"c", 1, 4, jobs(N, 2, 0)}});
  EXPECT_EQ(b.bottleneck, 1);
  EXPECT_EQ(b.cycles, std::uint64_t(1 + 2 * N));  // c takes item 0 in cycle 1, ends in 2N
  EXPECT_GT(b.stages[0].stalled, 0u);
}

// The credit loop: an item reserves its FIFO slot when handed over and frees it when taken, L
// cycles later at the earliest. With a FIFO shallower than the producer's latency, d slots cycle
// every L cycles: item i is handed over in cycle L floor(i / d) + (i mod d). N = 8, d = 4, L = 8:
// item 7 in cycle 11, taken in 19, valid in 20. With d = 8 nothing waits: 8 + 8 - 1 + 1 = 16.
TEST(TimingEngine, AFifoShallowerThanTheLatencyThrottles) {
  const auto run = [](int d) {
    return simulate_chain(
               {StageSpec{"p", 8, 0, jobs(8, 1, 1)}, StageSpec{"c", 1, d, jobs(8, 1, 0)}})
        .cycles;
  };
  EXPECT_EQ(run(4), 20u);
  EXPECT_EQ(run(8), 16u);
}

// A job with more children than work hands one over per cycle: 1 cycle of work, 3 items.
TEST(TimingEngine, FanOutHandsOneItemPerCycle) {
  const ChainResult r = simulate_chain(
      {StageSpec{"clip", 1, 0, jobs(4, 1, 3)}, StageSpec{"setup", 1, 16, jobs(12, 1, 0)}});
  EXPECT_EQ(r.stages[0].busy, 12u);
  EXPECT_EQ(r.cycles, 13u);  // items handed over in cycles 0..11, the last one valid at 13
}

// Continuation jobs (pops = false) belong to the item the previous job took: a triangle walked as
// three tile groups takes one FIFO item.
TEST(TimingEngine, ContinuationJobsTakeNoItem) {
  std::vector<Job> walk = {{2, 1, true}, {2, 0, false}, {3, 1, false}};
  const ChainResult r =
      simulate_chain({StageSpec{"setup", 1, 0, jobs(1, 1, 1)}, StageSpec{"walk", 1, 4, walk},
                      StageSpec{"cov", 1, 4, jobs(2, 1, 0)}});
  // setup: cycle 0, valid 1; walk: cycles 1-2, 3-4, 5-7 (hands over in 2 and 7); cov: 3 and 8.
  EXPECT_EQ(r.cycles, 9u);
  EXPECT_EQ(r.stages[1].busy, 7u);
}

TEST(TimingEngine, MismatchedStagesAreRefused) {
  EXPECT_THROW(
      simulate_chain({StageSpec{"a", 1, 0, jobs(3, 1, 1)}, StageSpec{"b", 1, 2, jobs(2, 1, 0)}}),
      std::invalid_argument);
  EXPECT_THROW(simulate_chain({StageSpec{"a", 0, 0, jobs(1, 1, 0)}}), std::invalid_argument);
  EXPECT_THROW(
      simulate_chain({StageSpec{"a", 1, 0, jobs(1, 1, 1)}, StageSpec{"b", 1, 0, jobs(1, 1, 0)}}),
      std::invalid_argument);
}

// Random chains: 2 to 5 stages, each job with random work and children, FIFOs 1..6, latencies
// 1..9. A stage made faster (one job's work lowered), a FIFO made deeper or a latency made shorter
// never makes the frame slower; the same chain gives the same numbers.
std::vector<StageSpec> random_chain(std::mt19937_64& rng) {
  auto pick = [&](int lo, int hi) { return int(std::uniform_int_distribution<int>(lo, hi)(rng)); };
  const int S = pick(2, 5);
  std::vector<StageSpec> st(static_cast<std::size_t>(S));
  std::size_t items = std::size_t(pick(1, 30));
  for (int s = 0; s < S; ++s) {
    StageSpec& sp = st[std::size_t(s)];
    sp.name = std::to_string(s);
    sp.name.insert(sp.name.begin(), 's');
    sp.latency = pick(1, 9);
    sp.fifo_depth = pick(1, 6);
    std::size_t next_items = 0;
    for (std::size_t i = 0; i < items; ++i) {
      const int parts = pick(1, 2);  // an item handled as one or two jobs
      for (int k = 0; k < parts; ++k) {
        Job j;
        j.work = std::uint32_t(pick(0, 6));
        j.children = s + 1 < S ? std::uint32_t(pick(0, 3)) : 0;
        j.pops = k == 0;
        next_items += j.children;
        sp.jobs.push_back(j);
      }
    }
    items = next_items;
  }
  return st;
}

TEST(TimingEngine, FasterStagesDeeperFifosShorterLatenciesNeverSlowTheFrame) {
  const std::uint64_t seed = fxr::test::test_seed(0x7131u);
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<StageSpec> base = random_chain(rng);
    const ChainResult r0 = simulate_chain(base);
    const ChainResult again = simulate_chain(base);
    ASSERT_EQ(r0.cycles, again.cycles);
    for (std::size_t s = 0; s < base.size(); ++s) {
      ASSERT_EQ(r0.stages[s].busy, again.stages[s].busy);
      ASSERT_EQ(r0.stages[s].stalled, again.stages[s].stalled);
      ASSERT_EQ(r0.stages[s].fifo_high_water, again.stages[s].fifo_high_water);
      EXPECT_EQ(r0.stages[s].busy + r0.stages[s].starved + r0.stages[s].stalled + r0.stages[s].idle,
                r0.cycles);
    }
    const std::size_t s = std::uniform_int_distribution<std::size_t>(0, base.size() - 1)(rng);
    std::vector<StageSpec> faster = base;
    for (Job& j : faster[s].jobs)
      if (j.work > 0 && rng() % 2) --j.work;
    EXPECT_LE(simulate_chain(faster).cycles, r0.cycles) << "trial " << trial << " stage " << s;
    std::vector<StageSpec> deeper = base;
    deeper[s].fifo_depth += 1 + int(rng() % 4);
    EXPECT_LE(simulate_chain(deeper).cycles, r0.cycles) << "trial " << trial << " stage " << s;
    std::vector<StageSpec> shorter = base;
    if (shorter[s].latency > 1) --shorter[s].latency;
    EXPECT_LE(simulate_chain(shorter).cycles, r0.cycles) << "trial " << trial << " stage " << s;
  }
}

// The loop without a recording does not visit a stage that cannot change (a job done behind a
// full FIFO, a FIFO whose head is not ready) and counts the cycles it slept when it wakes; the
// loop with a recording visits every stage in every cycle. On random chains, continuation jobs
// and (in half of them) dependencies on the next stage's jobs included, the two give the same
// numbers. A dependency of job j is on a job of the next stage that needs only the items of the
// jobs before j (so the chain cannot deadlock).
TEST(TimingEngine, SleepingStagesCountTheSameAsVisitedOnes) {
  std::mt19937_64 rng(fxr::test::test_seed(0x51eeu));
  int with_deps = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<StageSpec> st = random_chain(rng);
    if (rng() % 2 && st.size() >= 2) {
      const std::size_t s = std::size_t(rng() % (st.size() - 1));
      const std::vector<Job>& down = st[s + 1].jobs;
      // before[k]: the next stage's jobs that run on its first k items.
      std::vector<std::uint32_t> before;
      std::uint32_t n = 0;
      for (const Job& j : down) {
        if (j.pops) before.push_back(n);
        ++n;
      }
      before.push_back(n);
      st[s].wait_stage = int(s + 1);
      st[s].wait_for.assign(st[s].jobs.size(), 0);
      std::uint64_t items = 0;
      for (std::size_t j = 0; j < st[s].jobs.size(); ++j) {
        const std::uint32_t ready = before[std::min<std::size_t>(items, before.size() - 1)];
        if (ready > 0 && rng() % 3 == 0) st[s].wait_for[j] = 1 + std::uint32_t(rng() % ready);
        items += st[s].jobs[j].children;
      }
      ++with_deps;
    }
    const ChainResult plain = simulate_chain(st);
    fxr::timing::ChainRecording rec;
    const ChainResult full = simulate_chain(st, &rec);
    ASSERT_EQ(plain.cycles, full.cycles) << trial;
    for (std::size_t s = 0; s < st.size(); ++s) {
      EXPECT_EQ(plain.stages[s].busy, full.stages[s].busy) << trial << " " << s;
      EXPECT_EQ(plain.stages[s].stalled, full.stages[s].stalled) << trial << " " << s;
      EXPECT_EQ(plain.stages[s].starved, full.stages[s].starved) << trial << " " << s;
      EXPECT_EQ(plain.stages[s].idle, full.stages[s].idle) << trial << " " << s;
      EXPECT_EQ(plain.stages[s].fifo_high_water, full.stages[s].fifo_high_water) << trial;
    }
    EXPECT_EQ(plain.bottleneck, full.bottleneck) << trial;
  }
  EXPECT_GT(with_deps, 100);
}
}  // namespace
