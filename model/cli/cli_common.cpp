#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "cli.hpp"
#include "fxr/common/input_file.hpp"
#include "fxr/common/version.hpp"
#include "fxr/pipeline/pipeline.hpp"

namespace fxr::cli {

std::uint64_t parse_uint(const std::string& option, const std::string& text, std::uint64_t lo,
                         std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  auto bad = [&](const std::string& why) {
    throw InputError(option + ": expected an integer in " + range + ", got '" +
                     fxr::printable(text) + "'" + why);
  };
  if (text.empty()) bad("");
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') bad(text[0] == '-' ? " (negative values are refused)" : "");
    const auto d = std::uint64_t(c - '0');
    if (v > (UINT64_MAX - d) / 10) bad(" (out of range)");
    v = v * 10 + d;
  }
  if (v < lo || v > hi) bad(" (out of range)");
  return v;
}

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void steady_allocator() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

nlohmann::ordered_json repeat_json(const std::vector<fxr::PassTime>& passes,
                                   std::uint64_t fragments) {
  std::vector<double> back, total;
  for (const fxr::PassTime& p : passes) {
    back.push_back(p.back_end_s);
    total.push_back(p.total_s);
  }
  auto rate = [&](double s) { return s > 0 ? double(fragments) / s : 0.0; };
  const double bmin = *std::min_element(back.begin(), back.end()), bmed = median(back);
  return nlohmann::ordered_json{
      {"passes", passes.size()},
      {"back_end_s", {{"min", bmin}, {"median", bmed}}},
      {"pass_s",
       {{"min", *std::min_element(total.begin(), total.end())}, {"median", median(total)}}},
      {"covered_pixels_per_s", {{"best", rate(bmin)}, {"median", rate(bmed)}}}};
}

void print_repeat(const nlohmann::ordered_json& rep) {
  std::printf("  %d passes: back end min %.4f s, median %.4f s (%.3g / %.3g covered px/s)\n",
              rep["passes"].get<int>(), rep["back_end_s"]["min"].get<double>(),
              rep["back_end_s"]["median"].get<double>(),
              rep["covered_pixels_per_s"]["best"].get<double>(),
              rep["covered_pixels_per_s"]["median"].get<double>());
}

nlohmann::ordered_json run_header(const std::string& command, const std::string& input) {
  return {{"fxraster", fxr::version()}, {"command", command}, {"input", input}};
}

void print_summary(const fxr::PipelineStats& s) {
  std::printf(
      "  triangles: %llu submitted, %llu set up (%llu zero-area, %llu culled, %llu outside)\n",
      (unsigned long long)s.setup.triangles_in, (unsigned long long)s.setup.triangles_out,
      (unsigned long long)s.setup.zero_area, (unsigned long long)s.setup.culled,
      (unsigned long long)s.setup.outside);
  std::printf("  fragments: %llu in %llu quads, %llu passed depth, %llu pixels written\n",
              (unsigned long long)s.raster.fragments, (unsigned long long)s.raster.quads,
              (unsigned long long)s.depth.passed, (unsigned long long)s.rop.pixels_written);
  const double back = s.host.setup + s.host.raster;
  std::printf("  host time: %.3f s total, back end %.3f s (%.3g covered px/s)\n", s.host.total,
              back, back > 0 ? double(s.raster.fragments) / back : 0.0);
}

std::uint64_t peak_rss_bytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0 || u.ru_maxrss < 0) return 0;
  return std::uint64_t(u.ru_maxrss) * 1024;  // Linux reports KiB
}

}  // namespace fxr::cli
