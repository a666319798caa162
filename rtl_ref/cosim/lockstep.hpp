// lockstep.hpp — the lockstep cosimulation driver: every transaction goes through the Verilated
// RTL unit and through the C++ block at the same time, and each output transaction of the RTL is
// compared with the block's (docs/rtl.md, "Lockstep cosimulation").
//
// A unit adaptor U provides
//   using Dut, In, Out;                 the Verilated class and the transaction types
//   static void drive(Dut&, const In&)  put a transaction on the input ports
//   static Out read(const Dut&)         read the output ports
//   Out model(const In&) const          the C++ block
//   static std::string str(const In&), str(const Out&)
// and the Dut has the ports clk, rst_n, in_valid, in_ready, out_valid, out_ready.
//
// One loop iteration is one clock cycle: inputs change while clk is low, the handshakes are
// sampled after the combinational settle, then the rising edge. The input follows the valid/ready
// rule (once in_valid is high the transaction is held until accepted); gaps and stalls come from
// a seeded generator, so a run is reproducible from its seed.
#pragma once

#include <verilated.h>
#include <verilated_fst_c.h>

#include <climits>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "fxr/io/output_set.hpp"

namespace fxr::rtl {

struct LockstepOptions {
  std::uint64_t seed = 1;
  int gap_percent = 0;      // chance (%) that in_valid stays low in a cycle with input waiting
  int stall_percent = 0;    // chance (%) that out_ready is low in a cycle
  bool check = true;        // false: RTL only, no C++ block (for speed measurements)
  std::string fst_path;     // non-empty: on a mismatch, write an FST of the cycles around it
  int fst_window = 16;      // cycles before and after the first mismatch in the waveform
  bool fst_always = false;  // with fst_path: trace the whole run, mismatch or not
  // With fst_path: the waveform is staged in this transaction, renamed into place by its
  // commit() with the run's other outputs; null: written atomically on its own. Either way a
  // waveform that cannot be written throws fxr::OutputError (fxr/io/output_set.hpp).
  fxr::OutputSet* outputs = nullptr;
  std::uint64_t max_idle_cycles = 10000;  // no handshake for this long: reported as a hang
};

struct Mismatch {
  std::size_t index = 0;    // transaction number (input order)
  std::uint64_t cycle = 0;  // cycle of the output handshake
  std::string input, expected, actual;
};

struct LockstepResult {
  std::size_t sent = 0, received = 0, mismatches = 0;
  std::uint64_t cycles = 0;
  int latency_min = INT_MAX, latency_max = 0;  // output handshake cycle - input handshake cycle
  std::uint64_t max_accept_gap = 0;            // most cycles between two input handshakes
  bool hang = false;
  std::optional<Mismatch> first;
  std::string trace_written;  // the FST file, when one was written (or staged)
  bool ok() const { return !hang && mismatches == 0 && received == sent; }
};

namespace detail {

template <class U>
LockstepResult run_once(const U& unit, const std::vector<typename U::In>& txns,
                        const LockstepOptions& opt, std::int64_t trace_from, std::int64_t trace_to,
                        const std::string& trace_path) {
  using Dut = typename U::Dut;
  using Out = typename U::Out;
  const bool tracing = !trace_path.empty();
  auto ctx = std::make_unique<VerilatedContext>();
  ctx->traceEverOn(tracing);
  auto dut = std::make_unique<Dut>(ctx.get(), "dut");
  std::unique_ptr<VerilatedFstC> fst;
  if (tracing) {
    fst = std::make_unique<VerilatedFstC>();
    dut->trace(fst.get(), 99);
    fst->open(trace_path.c_str());
  }
  auto dump = [&](std::int64_t cycle, int phase) {
    if (fst && cycle >= trace_from && cycle <= trace_to)
      fst->dump(std::uint64_t(2 * cycle + phase));
  };

  std::mt19937_64 rng(opt.seed);
  std::uniform_int_distribution<int> pct(0, 99);
  LockstepResult res;
  std::deque<Out> expected;  // the C++ block's outputs of the accepted transactions, in order
  std::vector<std::uint64_t> accept_cycle;
  accept_cycle.reserve(txns.size());

  dut->clk = 0;
  dut->rst_n = 0;
  dut->in_valid = 0;
  dut->out_ready = 0;
  dut->eval();
  dut->clk = 1;
  dut->eval();
  dut->clk = 0;
  dut->rst_n = 1;
  dut->eval();

  std::size_t next = 0;
  bool presenting = false;
  std::uint64_t last_event = 0, last_accept = 0;
  std::uint64_t cycle = 0;
  for (; res.received < txns.size(); ++cycle) {
    if (!presenting && next < txns.size() && !(opt.gap_percent > 0 && pct(rng) < opt.gap_percent)) {
      U::drive(*dut, txns[next]);
      dut->in_valid = 1;
      presenting = true;
    }
    dut->out_ready = !(opt.stall_percent > 0 && pct(rng) < opt.stall_percent);
    dut->clk = 0;
    dut->eval();
    dump(std::int64_t(cycle), 0);
    const bool accept = dut->in_valid && dut->in_ready;
    const bool deliver = dut->out_valid && dut->out_ready;
    if (deliver) {
      const std::size_t idx = res.received++;
      if (idx >= accept_cycle.size()) {  // an output that was never sent
        ++res.mismatches;
        if (!res.first)
          res.first =
              Mismatch{idx, cycle, "(none: output without input)", "(none)", U::str(U::read(*dut))};
      } else {
        const int lat = int(cycle - accept_cycle[idx]);
        res.latency_min = std::min(res.latency_min, lat);
        res.latency_max = std::max(res.latency_max, lat);
        if (opt.check) {
          const Out actual = U::read(*dut);
          if (!(actual == expected.front())) {
            ++res.mismatches;
            if (!res.first)
              res.first =
                  Mismatch{idx, cycle, U::str(txns[idx]), U::str(expected.front()), U::str(actual)};
          }
          expected.pop_front();
        }
      }
      last_event = cycle;
    }
    if (accept) {
      if (opt.check) expected.push_back(unit.model(txns[next]));
      if (!accept_cycle.empty())
        res.max_accept_gap = std::max(res.max_accept_gap, cycle - last_accept);
      accept_cycle.push_back(cycle);
      last_accept = cycle;
      ++next;
      ++res.sent;
      presenting = false;
      last_event = cycle;
    }
    dut->clk = 1;
    dut->eval();
    dump(std::int64_t(cycle), 1);
    if (!presenting) dut->in_valid = 0;
    if (fst && std::int64_t(cycle) > trace_to) break;
    if (cycle - last_event > opt.max_idle_cycles) {
      res.hang = true;
      break;
    }
  }
  res.cycles = cycle;
  dut->final();
  if (fst) fst->close();
  return res;
}

// Writes opt.fst_path through a transaction (opt.outputs, or one of its own): run(tmp) writes
// the waveform at the temporary name; an empty file afterwards means the FST writer failed.
template <class F>
void write_trace(const LockstepOptions& opt, const F& run) {
  auto stage = [&](fxr::OutputSet& out) {
    out.stage_by_name(opt.fst_path, [&](const std::string& tmp) {
      run(tmp);
      std::error_code ec;
      const auto size = std::filesystem::file_size(tmp, ec);
      if (ec || size == 0) throw fxr::OutputError(opt.fst_path, "the FST writer wrote nothing");
    });
  };
  if (opt.outputs) {
    stage(*opt.outputs);
    return;
  }
  fxr::OutputSet out;
  stage(out);
  out.commit();
}

}  // namespace detail

// Runs every transaction through the RTL and the block. With opt.fst_path and opt.fst_always the
// whole run is traced; otherwise, on a mismatch with opt.fst_path set, the same run (same seed)
// is repeated with the waveform on, keeping the cycles within opt.fst_window of the first
// mismatch (or of the hang). The waveform is written to a temporary name beside opt.fst_path and
// renamed (detail::write_trace); a waveform that cannot be written throws fxr::OutputError.
template <class U>
LockstepResult run_lockstep(const U& unit, const std::vector<typename U::In>& txns,
                            const LockstepOptions& opt = {}) {
  if (opt.fst_always && !opt.fst_path.empty()) {
    LockstepResult res;
    detail::write_trace(opt, [&](const std::string& tmp) {
      res = detail::run_once(unit, txns, opt, 0, INT64_MAX, tmp);
    });
    res.trace_written = opt.fst_path;
    return res;
  }
  LockstepResult res = detail::run_once(unit, txns, opt, 0, -1, "");
  if ((res.first || res.hang) && !opt.fst_path.empty()) {
    const std::int64_t at = res.first ? std::int64_t(res.first->cycle) : std::int64_t(res.cycles);
    detail::write_trace(opt, [&](const std::string& tmp) {
      detail::run_once(unit, txns, opt, at - opt.fst_window, at + opt.fst_window, tmp);
    });
    res.trace_written = opt.fst_path;
  }
  return res;
}

// One line: counts, cycles, latency range, and the first mismatch with its cycle.
std::string describe(const LockstepResult& r);

}  // namespace fxr::rtl
