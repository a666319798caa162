// fxr/study/zfight.hpp — the depth-precision study (`fxraster zfight`, docs/depth-precision.md).
//
// Builds its own scenes: two parallel planes (facing the camera, and a pair tilted by 45 degrees)
// at eye distance z, separated by d along the view axis, drawn in both orders through the model
// (clip -> setup -> raster -> depth). Sweeps near:far ratios, distances across [n, f], relative
// separations and depth set-ups (D16, D24, D32F, D32F and D24 with reversed Z), measures the
// fraction of pixels where the farther plane wins or ties, the smallest separation that resolves
// cleanly, compares it with the analytic resolution, and sweeps the depth bias that removes
// fighting between coplanar surfaces of different tessellation.
// The study is host code (doubles are fine here); the model it drives is bit-accurate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fxr/common/precision.hpp"
#include "fxr/depth/depth_bias.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/pipeline/raster_core.hpp"
#include "fxr/setup/setup.hpp"

namespace fxr::study {

struct DepthSetup {
  std::string name;  // d16, d24, d32f, d32f_rev, d24_rev, d32f_rev_zf48
  DepthFormat format = DepthFormat::D24;
  bool reversed = false;      // reversed projection (near -> 1, far -> 0), clear 0, func greater
  int vertex_frac_bits = 32;  // ZF
  int guard_band_bits = 13;
};

struct ZfightConfig {
  bool quick = false;
  int size = 64;               // framebuffer size x size
  double near = 1.0;           // n; f = n * ratio
  std::vector<double> ratios;  // f:n
  int z_count = 8;             // distances per ratio, log-spaced in (n, f)
  int d_per_decade = 8;        // separations d/z, log-spaced
  double d_rel_min = 1e-9, d_rel_max = 0.5;
  std::vector<DepthSetup> setups;
  bool bias_sweep = true;
};
ZfightConfig zfight_config(bool quick);

// Analytic eye-space resolution at distance z (the smallest separation that changes the stored
// depth by one step): UNORM z^2 (f - n) / (f n (2^b - 1)); D32F ulp(w(z)) z^2 (f - n) / (f n)
// with w the window depth at z. model_limited also floors the depth step at 2^-ZF (the model's
// vertex depth quantization, u0.ZF).
double analytic_resolution(const DepthSetup& s, double n, double f, double z,
                           bool model_limited = true);
// Window depth of eye distance z (Vulkan clip depth [0, 1], reversed when s.reversed).
double window_depth(const DepthSetup& s, double n, double f, double z);

// One (set-up, ratio, z, pair) configuration and its sweep over d.
struct ZfightRow {
  std::string setup, pair;  // pair: "facing" or "tilted"
  double ratio = 0, n = 0, f = 0, z = 0;
  std::vector<double> fight;   // fighting fraction per d (config's d list); < 0: not rendered
  double d_min = -1;           // smallest d resolving cleanly (and every larger d); -1: none
  double analytic = 0;         // analytic_resolution (model-limited)
  double analytic_format = 0;  // the format's alone
  double host_s = 0;           // host time of this row's renders
  int renders = 0;
};

// Depth bias that removes fighting between a surface and a coplanar decal of another
// tessellation (decal drawn second, biased towards the eye).
struct BiasRow {
  std::string setup, pair;
  double ratio = 0, z = 0;
  double fight_unbiased = 0;  // fighting fraction without bias
  double constant = -1;       // smallest constant factor alone (slope 0) that removes it; -1: none
  double slope = -1;          // tilted: smallest slope factor alone (constant 0); -1: none
  double eye_distance = 0;    // the constant bias as an eye-space distance at z (punch-through)
  double host_s = 0;
};

struct ZfightResult {
  ZfightConfig cfg;
  std::vector<double> d_rel;  // separations relative to z
  std::vector<ZfightRow> rows;
  std::vector<BiasRow> bias;
  double total_s = 0;
};

ZfightResult run_zfight(const ZfightConfig& cfg);

// Fighting mask of one configuration: per pixel (row 0 bottom) 1 where the near plane does not
// show in one of the drawing orders (the farther plane wins or ties, or both tie with the clear
// value). Also returns the set-up triangles (near plane's two first,
// then the far plane's), as the raster core set them up, for the test vectors.
struct PairRender {
  std::vector<std::uint8_t> fight;  // size * size
  double fraction = 0;
  std::vector<SetupTriangle> tris;
};
PairRender render_pair(const DepthSetup& s, int size, double n, double f, double z, double d,
                       bool tilted);
// The precision a set-up stands for: the defaults with its depth format, vertex depth fraction
// bits (ZF) and guard band, and max_viewport_bits = min(12, guard band). render_pair(s, ...) is
// render_pair(pair_precision(s), s.reversed, ...).
PrecisionConfig pair_precision(const DepthSetup& s);
// The same under any precision (the sweep's z-fight inputs, docs/sweep.md): `reversed` is the
// reversed projection (near -> 1, clear 0, depth func greater). `image`, when not null, receives
// the framebuffer and statistics of the first drawing order (the near plane, then the far one).
struct PairImage {
  Framebuffer fb;
  PipelineStats stats;
};
PairRender render_pair(const PrecisionConfig& p, bool reversed, int size, double n, double f,
                       double z, double d, bool tilted, PairImage* image = nullptr);

// Stages DIR/zfight.csv, zfight_sweep.csv, bias.csv, zfight_analytic.csv (the analytic
// resolution's curves), zfight.md, heat_*.png, plot_*.png and (full study) mask_*.png with
// zfight_masks.csv (their pixels; scripts/zfight-plots.py draws all figures from the CSVs), and
// the test vectors (DIR/vectors/ when vectors_dir is empty) in `out`, creating the directories
// through it: nothing is in place before out.commit(), and nothing is left if the set is not
// committed (fxr/io/output_set.hpp).
void write_zfight_outputs(OutputSet& out, const ZfightResult& r, const std::string& dir,
                          const std::string& vectors_dir);

// Agreement of measured with analytic resolution over the rows of one pair kind: the ratio
// d_min / analytic (rows resolved within the sweep).
struct Agreement {
  int rows = 0, unresolved = 0;
  double median = 0, p10 = 0, p90 = 0, min = 0, max = 0;
};
Agreement agreement(const ZfightResult& r, const std::string& pair, const std::string& setup = "");

}  // namespace fxr::study
