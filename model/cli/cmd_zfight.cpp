// fxraster zfight [--quick] [-o DIR] [--vectors DIR] — the depth-precision study
// (fxr/study/zfight.hpp, docs/depth-precision.md).
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "fxr/study/zfight.hpp"

namespace fxr::cli {
namespace {

struct ZfightOptions {
  bool quick = false;
  std::string out = "out/zfight";
  std::string vectors;
};

int cmd_zfight(const ZfightOptions& o) {
  const fxr::study::ZfightConfig cfg = fxr::study::zfight_config(o.quick);
  const fxr::study::ZfightResult r = fxr::study::run_zfight(cfg);
  // Every file of the study is one transaction (fxr/io/output_set.hpp): all of them or none.
  fxr::OutputSet out;
  fxr::study::write_zfight_outputs(out, r, o.out, o.vectors);
  out.commit();
  for (const char* pair : {"tilted", "facing"}) {
    const fxr::study::Agreement a = fxr::study::agreement(r, pair);
    std::printf(
        "%s pair: measured/analytic resolution median %.3f (p10 %.3f, p90 %.3f, range "
        "%.3f..%.3f) over %d of %d configurations\n",
        pair, a.median, a.p10, a.p90, a.min, a.max, a.rows - a.unresolved, a.rows);
  }
  std::printf(
      "%zu configurations, %.1f s host time; wrote %s/: zfight.csv, zfight_sweep.csv, "
      "bias.csv, zfight_analytic.csv, zfight.md, heat_*.png, plot_*.png, mask_*.png (full: and "
      "zfight_masks.csv)\n",
      r.rows.size(), r.total_s, o.out.c_str());
  return 0;
}

}  // namespace

Command add_zfight(CLI::App& app) {
  auto opt = std::make_shared<ZfightOptions>();
  CLI::App* sub = app.add_subcommand(
      "zfight",
      "depth-precision study: plane pairs across f:n, distances, separations and depth "
      "formats; CSV, Markdown, heatmaps, plots and depth test vectors");
  sub->add_flag("--quick", opt->quick, "small sweep (seconds), as the tests use");
  sub->add_option("-o,--out", opt->out, "output directory (default out/zfight)");
  sub->add_option("--vectors", opt->vectors,
                  "directory for the depth-unit test vectors (default OUT/vectors)");
  return Command{sub, [opt] { return cmd_zfight(*opt); }, opt};
}

}  // namespace fxr::cli
