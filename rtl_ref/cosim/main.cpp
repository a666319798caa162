// fxraster-cosim — checks a golden vector file (vectors/README.md) against the Verilated RTL
// reference unit, in lockstep with the C++ block (docs/rtl.md).
//
//   fxraster-cosim --unit depth|coverage|tile|reciprocal FILE.hex [--trace out.fst] [--seed S]
//                  [--gap PCT] [--stall PCT] [--bench SECONDS]
//
// Exit status: 0 every vector agrees (file, C++ block and RTL); 1 a mismatch, or a waveform that
// cannot be written; 2 bad input (the message names the file, the key and the line, or the
// option), e.g. --trace naming an input, or a numeric option outside its range (docs/rtl.md).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <system_error>

#include "Vfxr_coverage.h"
#include "Vfxr_coverage_s4.h"
#include "Vfxr_depth_d16.h"
#include "Vfxr_depth_d16_trn.h"
#include "Vfxr_depth_d24.h"
#include "Vfxr_depth_d32f.h"
#include "Vfxr_recip.h"
#include "Vfxr_recip_small.h"
#include "Vfxr_tile.h"
#include "file_units.hpp"
#include "frame.hpp"
#include "fxr/io/output_set.hpp"
#include "lockstep.hpp"
#include "units.hpp"

namespace {

using namespace fxr::rtl;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string unit, file, trace;
  std::uint64_t seed = 1;
  int gap = 20, stall = 20;
  double bench = 0;  // 0: no --bench
};

[[noreturn]] void bad(const std::string& msg) {
  throw VectorError(msg);
}

// The numeric options, parsed strictly (docs/rtl.md, "fxraster-cosim"): the whole text is one
// decimal number (std::from_chars: no sign for the integers, no spaces, no hex, no "inf" or
// "nan" as integers), within the option's range; anything else is bad input naming the option.
constexpr double kMaxBenchSeconds = 600;

std::uint64_t parse_integer(const std::string& opt, const std::string& text, std::uint64_t lo,
                            std::uint64_t hi) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec == std::errc::invalid_argument || p != end)
    bad(opt + ": '" + text + "' is not a non-negative decimal integer (range " +
        std::to_string(lo) + " to " + std::to_string(hi) + ")");
  if (ec == std::errc::result_out_of_range || v < lo || v > hi)
    bad(opt + ": " + text + " is outside its range " + std::to_string(lo) + " to " +
        std::to_string(hi));
  return v;
}

double parse_seconds(const std::string& opt, const std::string& text) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  const std::string range =
      " (a finite number of seconds, 0 < SECONDS <= " + std::to_string(int(kMaxBenchSeconds)) + ")";
  if (text.empty() || ec == std::errc::invalid_argument || p != end)
    bad(opt + ": '" + text + "' is not a number" + range);
  if (ec == std::errc::result_out_of_range || !std::isfinite(v) || v <= 0 || v > kMaxBenchSeconds)
    bad(opt + ": " + text + " is outside its range" + range);
  return v;
}

// The numeric options as given (parse_numbers converts those that were given).
struct OptionText {
  std::string seed, gap, stall, bench;
  CLI::Option *seed_opt = nullptr, *gap_opt = nullptr, *stall_opt = nullptr, *bench_opt = nullptr;
};

void parse_numbers(const OptionText& t, Options& o) {
  if (t.seed_opt->count()) o.seed = parse_integer("--seed", t.seed, 0, UINT64_MAX);
  if (t.gap_opt->count()) o.gap = int(parse_integer("--gap", t.gap, 0, 99));
  if (t.stall_opt->count()) o.stall = int(parse_integer("--stall", t.stall, 0, 99));
  if (t.bench_opt->count()) o.bench = parse_seconds("--bench", t.bench);
}

// The sidecar's layout must be the RTL's, field by field.
void check_layout(const Vectors& v, const std::vector<VField>& want, const std::string& variant) {
  bool same = v.fields.size() == want.size();
  for (std::size_t i = 0; same && i < want.size(); ++i)
    same = v.fields[i].name == want[i].name && v.fields[i].width == want[i].width &&
           v.fields[i].is_signed == want[i].is_signed && v.fields[i].out == want[i].out;
  if (same) return;
  std::string w;
  for (const VField& f : want)
    w += " " + f.name + ":" + std::to_string(f.width);
  bad(v.path + ".json: fields: the layout differs from the verilated unit " + variant +
      " (expected" + w + ")");
}

template <class U>
double model_rate(const U& unit, const std::vector<typename U::In>& in, double seconds) {
  std::uint64_t n = 0, sink = 0;
  const auto t0 = Clock::now();
  double el = 0;
  do {
    for (const auto& t : in) {
      const auto o = unit.model(t);
      sink += reinterpret_cast<const unsigned char&>(o);
    }
    n += in.size();
    el = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (el < seconds);
  if (sink == 42) std::printf(" ");  // keep the loop
  return double(n) / el;
}

// Vectors/s through the Verilated unit at full rate (no gaps, no stalls): with check false the
// RTL alone (ports, eval, handshakes), with check true in lockstep with the C++ block.
template <class U>
double rtl_rate(const U& unit, const std::vector<typename U::In>& in, double seconds,
                bool check = false) {
  LockstepOptions opt;
  opt.check = check;
  std::uint64_t n = 0;
  const auto t0 = Clock::now();
  double el = 0;
  do {
    const LockstepResult r = run_lockstep(unit, in, opt);
    n += r.received;
    el = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (el < seconds);
  return double(n) / el;
}

template <class U>
int check(const U& unit, const Options& o, const std::string& variant,
          const std::vector<typename U::In>& in, const std::vector<typename U::Out>& expected) {
  std::printf("fxraster-cosim: %s: unit %s (verilated %s), %zu vectors\n", o.file.c_str(),
              o.unit.c_str(), variant.c_str(), in.size());
  // The C++ block against the file's expected outputs.
  std::size_t model_bad = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto m = unit.model(in[i]);
    if (!(m == expected[i])) {
      if (model_bad++ == 0)
        std::printf(
            "C++ block vs file: first mismatch at vector %zu (line %zu)\n  inputs:   %s\n"
            "  file:     %s\n  C++:      %s\n",
            i, i + 1, U::str(in[i]).c_str(), U::str(expected[i]).c_str(), U::str(m).c_str());
    }
  }
  std::printf("C++ block vs file: %zu of %zu vectors mismatch\n", model_bad, in.size());
  // The RTL in lockstep with the C++ block.
  LockstepOptions opt;
  opt.seed = o.seed;
  opt.gap_percent = o.gap;
  opt.stall_percent = o.stall;
  opt.fst_path = o.trace;
  opt.fst_always = !o.trace.empty();
  // The waveform is the run's one output: staged beside its destination, renamed when complete,
  // never over an input (fxr/io/output_set.hpp); one that cannot be written is exit status 1.
  fxr::OutputSet outputs({o.file, o.file + ".json"});
  if (!o.trace.empty()) opt.outputs = &outputs;
  const LockstepResult r = run_lockstep(unit, in, opt);
  if (!o.trace.empty()) outputs.commit();
  std::printf("RTL vs C++ block (lockstep, seed %llu, gap %d%%, stall %d%%): %s\n",
              static_cast<unsigned long long>(o.seed), o.gap, o.stall, describe(r).c_str());
  std::printf("timing: measured latency %d..%d cycles, model's %d (fxr/timing/unit_timing.hpp)\n",
              r.latency_min, r.latency_max, U::timing().latency);
  if (o.bench > 0) {
    // Ten interleaved rounds of each measurement, the best of each kept, so that a busy host
    // slows all three alike rather than one of them.
    double m = 0, t = 0, l = 0;
    for (int round = 0; round < 10; ++round) {
      m = std::max(m, model_rate(unit, in, o.bench / 30));
      t = std::max(t, rtl_rate(unit, in, o.bench / 30));
      l = std::max(l, rtl_rate(unit, in, o.bench / 30, true));
    }
    std::printf("speed: C++ block %.4g vectors/s, Verilated RTL %.4g vectors/s, ratio %.0fx\n", m,
                t, m / t);
    // The block's share of a lockstep run, from the block's own rate: (1/m) / (1/l).
    std::printf(
        "speed: lockstep (RTL + C++ block + compare) %.4g vectors/s; the C++ block is "
        "%.1f %% of its time\n",
        l, 100.0 * l / m);
  }
  const bool ok = model_bad == 0 && r.ok();
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

int run(const Options& o) {
  if (!o.trace.empty()) {
    // Refused before anything runs: an input (exit 2), a path no file can be renamed to (exit 1).
    try {
      fxr::OutputSet({o.file, o.file + ".json"}).check(o.trace);
    } catch (const fxr::ConfigError& e) {
      bad(std::string("--trace ") + e.what());
    }
  }
  const Vectors v = read_vectors(o.file);
  if (v.unit != o.unit)
    bad(o.file + ".json: unit: '" + v.unit + "', but --unit is '" + o.unit + "'");
  const auto S = v.precision("subpixel_bits").get<int>();
  if (o.unit == "coverage") {
    auto go = [&](auto unit, const char* variant) {
      using U = decltype(unit);
      check_layout(v, coverage_layout(coverage_precision(S)), variant);
      std::vector<CoverageIn> in;
      std::vector<CoverageOut> exp;
      coverage_from(v, in, exp);
      return check(U{}, o, variant, in, exp);
    };
    const int V = v.precision("max_viewport_bits").get<int>();
    if (S == params::coverage::S && V == params::coverage::PW)
      return go(CoverageUnit<Vfxr_coverage, params::coverage>{}, "coverage");
    if (S == params::coverage_s4::S && V == params::coverage_s4::PW)
      return go(CoverageUnit<Vfxr_coverage_s4, params::coverage_s4>{}, "coverage_s4");
    bad(o.file + ".json: precision.subpixel_bits/max_viewport_bits: " + std::to_string(S) + "/" +
        std::to_string(V) + " has no verilated coverage unit (built: 8/12, 4/12)");
  }
  if (o.unit == "tile") {
    const int V = v.precision("max_viewport_bits").get<int>();
    if (S == params::tile::S && V == params::tile::PW) {
      check_layout(v, tile_layout(coverage_precision(S)), "tile");
      std::vector<TileIn> in;
      std::vector<TileOut> exp;
      tile_from(v, in, exp);
      return check(TileUnit<Vfxr_tile, params::tile>{}, o, "tile", in, exp);
    }
    bad(o.file + ".json: precision.subpixel_bits/max_viewport_bits: " + std::to_string(S) + "/" +
        std::to_string(V) + " has no verilated tile unit (built: 8/12)");
  }
  if (o.unit == "depth") {
    const auto fmt = v.precision("depth_format").get<std::string>();
    const auto rnd = v.precision("depth_rounding").get<std::string>();
    auto go = [&](auto unit, int N, bool rne, const char* variant) {
      using U = decltype(unit);
      const fxr::PrecisionConfig p = depth_precision(S, N, rne);
      check_layout(v, depth_layout(p), variant);
      std::vector<DepthIn> in;
      std::vector<DepthOut> exp;
      depth_from(v, fxr::derive_budgets(p).depth_plane_frac, in, exp);
      return check(U{}, o, variant, in, exp);
    };
    if (S == 8 && fmt == "d24" && rnd == "rnd_conv")
      return go(DepthUnit<Vfxr_depth_d24, params::depth_d24>{}, 24, true, "depth_d24");
    if (S == 8 && fmt == "d16" && rnd == "rnd_conv")
      return go(DepthUnit<Vfxr_depth_d16, params::depth_d16>{}, 16, true, "depth_d16");
    if (S == 8 && fmt == "d16" && rnd == "trn")
      return go(DepthUnit<Vfxr_depth_d16_trn, params::depth_d16_trn>{}, 16, false, "depth_d16_trn");
    if (S == 8 && fmt == "d32f" && rnd == "rnd_conv")
      return go(DepthUnit<Vfxr_depth_d32f, params::depth_d32f>{}, 32, true, "depth_d32f");
    bad(o.file + ".json: precision.depth_format/depth_rounding/subpixel_bits: " + fmt + "/" + rnd +
        "/" + std::to_string(S) +
        " has no verilated depth unit (built: d24/rnd_conv/8, d16/rnd_conv/8, d16/trn/8, "
        "d32f/rnd_conv/8)");
  }
  if (o.unit == "reciprocal") {
    const fxr::RecipConfig c{
        v.precision("recip_input_bits").get<int>(), v.precision("recip_table_bits").get<int>(),
        v.precision("recip_iterations").get<int>(), v.precision("recip_output_bits").get<int>()};
    std::vector<RecipIn> in;
    std::vector<RecipOut> exp;
    auto same = [&](const fxr::RecipConfig& r) {
      return r.input_bits == c.input_bits && r.table_bits == c.table_bits &&
             r.iterations == c.iterations && r.output_bits == c.output_bits;
    };
    using Big = RecipUnit<Vfxr_recip, params::recip>;
    using Small = RecipUnit<Vfxr_recip_small, params::recip_small>;
    if (same(Big::config()) || same(Small::config())) {
      check_layout(v, recip_layout(c), "reciprocal");
      recip_from(v, in, exp);
      if (same(Big::config())) return check(Big{}, o, "recip", in, exp);
      return check(Small{}, o, "recip_small", in, exp);
    }
    bad(o.file + ".json: precision.recip_*: M/T/k/R = " + std::to_string(c.input_bits) + "/" +
        std::to_string(c.table_bits) + "/" + std::to_string(c.iterations) + "/" +
        std::to_string(c.output_bits) + " has no verilated reciprocal unit (built: 24/8/1/24, " +
        "12/4/2/12)");
  }
  bad("--unit: unknown unit '" + o.unit + "' (expected coverage, tile, depth or reciprocal)");
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)  // the frame cosim has its own options (frame.hpp)
    if (std::string(argv[i]) == "--frame" || std::string(argv[i]).rfind("--frame=", 0) == 0)
      return fxr::rtl::frame_main(argc, argv);
  CLI::App app{
      "Check a golden vector file against the Verilated RTL reference unit, in lockstep "
      "with the C++ block (docs/rtl.md)"};
  Options o;
  OptionText t;
  app.add_option("--unit", o.unit, "coverage, tile, depth or reciprocal")->required();
  app.add_option("file", o.file, "vector file FILE.hex (with FILE.hex.json beside it)")->required();
  app.add_option("--trace", o.trace,
                 "write an FST waveform of the run (GTKWave); not an input, not a directory");
  t.seed_opt = app.add_option(
      "--seed", t.seed, "seed of the random input gaps and output stalls, 0 to 2^64-1 (default 1)");
  t.gap_opt = app.add_option("--gap", t.gap,
                             "percent of cycles with in_valid held low, 0 to 99 (default 20)");
  t.stall_opt = app.add_option("--stall", t.stall,
                               "percent of cycles with out_ready low, 0 to 99 (default 20)");
  t.bench_opt =
      app.add_option("--bench", t.bench,
                     "also measure vectors/s through the C++ block, the RTL and the lockstep pair, "
                     "SECONDS in all, 0 < SECONDS <= 600 (best of ten interleaved rounds)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 2;
  }
  try {
    parse_numbers(t, o);
    return run(o);
  } catch (const fxr::OutputError& e) {  // the waveform could not be written
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 1;
  } catch (const VectorError& e) {
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 2;
  } catch (const fxr::ConfigError& e) {
    std::fprintf(stderr, "fxraster-cosim: error: %s: %s\n", o.file.c_str(), e.what());
    return 2;
  } catch (const fxr::InternalError& e) {  // a broken invariant of the model: not the input
    std::fprintf(stderr, "fxraster-cosim: internal error: %s (a bug in the model)\n", e.what());
    return fxr::kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 2;
  }
}
