// Outputs of the depth-precision study: CSV, Markdown, heatmaps and plots (PNG through
// OpenImageIO), and depth-unit test vectors (fxr/study/zfight.hpp).
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "fxr/io/image_io.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/study/zfight.hpp"
#include "fxr/study/zfight_vectors.hpp"

namespace fxr::study {
namespace {

std::string num(double v, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void write_text(OutputSet& out, const std::string& path, const std::string& text) {
  out.stage(path, [&](std::ostream& os) { os << text; });
}

using RGB = std::array<float, 3>;

RGB heat(double v) {  // 0 black -> red -> yellow -> white at 1
  const float x = float(std::clamp(v, 0.0, 1.0));
  if (x == 0) return {0, 0, 0};
  return {std::min(1.0f, 0.35f + 1.3f * x), std::clamp(2.0f * x - 0.5f, 0.0f, 1.0f),
          std::clamp(3.0f * x - 2.0f, 0.0f, 1.0f)};
}

void fill(OIIO::ImageBuf& img, int x0, int y0, int x1, int y1, const RGB& c) {
  const float v[3] = {c[0], c[1], c[2]};
  OIIO::ImageBufAlgo::fill(img, v, OIIO::ROI(x0, x1, y0, y1, 0, 1, 0, 3));
}

void text(OIIO::ImageBuf& img, int x, int y, const std::string& s, int size = 12,
          RGB c = {1, 1, 1}) {
  const float v[3] = {c[0], c[1], c[2]};
  // Needs a font (DejaVu via fontconfig paths); without one the plot is drawn unlabelled.
  OIIO::ImageBufAlgo::render_text(img, x, y, s, size, "DejaVuSans", v);
}

void save_png(OutputSet& out, const std::string& path, const OIIO::ImageBuf& img) {
  out.stage_by_name(path, [&](const std::string& tmp) {
    OIIO::ImageBuf buf;
    buf.copy(img, OIIO::TypeDesc::UINT8);
    if (!buf.write(tmp, OIIO::TypeDesc::UINT8, "png")) throw OutputError(path, buf.geterror());
  });
}

// Heatmap of the fighting fraction: one block per pair kind (facing left, tilted right), rows
// (ratio, z) from the top, columns d/z increasing to the right; grey: not rendered (the far
// plane would cross f); a white tick marks the analytic resolution.
void heatmap(OutputSet& out, const ZfightResult& r, const std::string& setup,
             const std::string& path) {
  const int cw = 5, ch = 6, nd = int(r.d_rel.size()), gap = 16, left = 70, top = 24;
  std::vector<const ZfightRow*> rows[2];
  for (const ZfightRow& row : r.rows)
    if (row.setup == setup) rows[row.pair == "tilted"].push_back(&row);
  const int nr = int(rows[0].size());
  const int W = left + 2 * nd * cw + gap + 8, H = top + nr * ch + 30;
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  fill(img, 0, 0, W, H, {0.12f, 0.12f, 0.14f});
  for (int p = 0; p < 2; ++p) {
    const int x0 = left + p * (nd * cw + gap);
    text(img, x0, 16,
         std::string(p ? "tilted pair" : "facing pair") + ", d/z " + num(r.d_rel.front(), "%.0e") +
             " .. " + num(r.d_rel.back(), "%.1g"),
         12);
    for (int i = 0; i < int(rows[p].size()); ++i) {
      const ZfightRow& row = *rows[p][i];
      for (int k = 0; k < nd; ++k) {
        const double v = row.fight[k];
        const RGB c = v < 0 ? RGB{0.35f, 0.35f, 0.38f} : heat(v);
        fill(img, x0 + k * cw, top + i * ch, x0 + (k + 1) * cw, top + (i + 1) * ch - 1, c);
      }
      const double ka = std::log10(row.analytic / row.z / r.d_rel.front()) * r.cfg.d_per_decade;
      const int xa = x0 + int(std::lround(ka * cw)) + cw / 2;
      if (xa >= x0 && xa < x0 + nd * cw)
        fill(img, xa, top + i * ch, xa + 1, top + (i + 1) * ch - 1, {0.2f, 0.9f, 1.0f});
      if (p == 0 && (i % r.cfg.z_count) == 0)
        text(img, 4, top + i * ch + 10, "f:n " + num(row.ratio, "%.0e"), 11);
    }
  }
  text(img, 4, H - 8,
       setup + ": fighting fraction (black 0, yellow/white 1); cyan tick: analytic resolution", 11);
  save_png(out, path, img);
}

// Fighting-pixel masks of the tilted pair at the middle distance, for d = analytic x 1/8 .. 2:
// one per (ratio, multiple), ratios 10^2, 10^4, 10^6 (rows) and multiples (columns).
struct MaskCell {
  double ratio = 0, n = 0, f = 0, z = 0, mult = 0, d = 0;
  bool rendered = false;  // false: the far plane would cross f
  PairRender pr;
};

std::vector<MaskCell> mask_cells(const ZfightResult& r, const DepthSetup& s) {
  const double ratios[] = {1e2, 1e4, 1e6};
  const double mult[] = {0.125, 0.25, 0.5, 1, 2};
  std::vector<MaskCell> cells;
  for (double ratio : ratios)
    for (double m : mult) {
      MaskCell c;
      c.ratio = ratio;
      c.n = r.cfg.near;
      c.f = c.n * ratio;
      c.z = c.n * std::sqrt(ratio);
      c.mult = m;
      c.d = m * analytic_resolution(s, c.n, c.f, c.z);
      c.rendered = !((c.z + c.d) * 1.06 > c.f);
      if (c.rendered) c.pr = render_pair(s, r.cfg.size, c.n, c.f, c.z, c.d, true);
      cells.push_back(std::move(c));
    }
  return cells;
}

void masks(OutputSet& out, const ZfightResult& r, const DepthSetup& s,
           const std::vector<MaskCell>& cells, const std::string& path) {
  const double mult[] = {0.125, 0.25, 0.5, 1, 2};
  const int sz = r.cfg.size, sc = 2, pad = 6, left = 64;
  const int W = left + 5 * (sz * sc + pad), H = 20 + 3 * (sz * sc + pad) + 16;
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  fill(img, 0, 0, W, H, {0.12f, 0.12f, 0.14f});
  for (int j = 0; j < 5; ++j)
    text(img, left + j * (sz * sc + pad), 14, "d = " + num(mult[j]) + " dz", 11);
  for (int i = 0; i < 3; ++i) {
    text(img, 4, 20 + i * (sz * sc + pad) + sz, "f:n " + num(cells[i * 5].ratio, "%.0e"), 11);
    for (int j = 0; j < 5; ++j) {
      const MaskCell& c = cells[i * 5 + j];
      const int x0 = left + j * (sz * sc + pad), y0 = 20 + i * (sz * sc + pad);
      if (!c.rendered) {
        fill(img, x0, y0, x0 + sz * sc, y0 + sz * sc, {0.35f, 0.35f, 0.38f});
        continue;
      }
      for (int y = 0; y < sz; ++y)
        for (int x = 0; x < sz; ++x) {
          const bool fight = c.pr.fight[std::size_t(y) * sz + x];
          const RGB col = fight ? RGB{1.0f, 0.85f, 0.2f} : RGB{0.1f, 0.25f, 0.6f};
          const int yy = y0 + (sz - 1 - y) * sc;  // row 0 = bottom
          fill(img, x0 + x * sc, yy, x0 + (x + 1) * sc, yy + sc, col);
        }
    }
  }
  text(img, 4, H - 4,
       s.name + ", tilted pair at z = sqrt(f n): yellow = far plane wins or ties; dz = analytic",
       11);
  save_png(out, path, img);
}

// The masks as CSV rows (zfight_masks.csv, for scripts/zfight-plots.py): mask_hex is the
// size x size fighting mask, pixel index y * size + x (row 0 = bottom), four pixels per hex digit,
// the first in the digit's highest bit; empty when not rendered.
void mask_rows(std::ostream& os, const std::string& setup, int size,
               const std::vector<MaskCell>& cells) {
  static const char hex[] = "0123456789abcdef";
  for (const MaskCell& c : cells) {
    os << setup << ",tilted," << num(c.ratio) << ',' << num(c.n) << ',' << num(c.f) << ','
       << num(c.z) << ',' << num(c.mult) << ',' << num(c.d) << ',' << num(c.d / c.z) << ','
       << (c.rendered ? 1 : 0) << ',' << (c.rendered ? num(c.pr.fraction) : "") << ',' << size
       << ',';
    if (c.rendered)
      for (std::size_t i = 0; i < c.pr.fight.size(); i += 4) {
        int v = 0;
        for (std::size_t b = 0; b < 4; ++b)
          v = v << 1 | (i + b < c.pr.fight.size() && c.pr.fight[i + b] ? 1 : 0);
        os << hex[v];
      }
    os << '\n';
  }
}

// Log-log plot of the resolution relative to z against z/n: analytic lines per ratio, measured
// points (filled: tilted pair, hollow: facing pair).
void plot(OutputSet& out, const ZfightResult& r, const std::string& setup,
          const std::string& path) {
  const int W = 560, H = 420, L = 70, R = 20, T = 30, B = 50;
  const double x_lo = 0, x_hi = 6, y_lo = -9, y_hi = 0;  // log10 ranges
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  fill(img, 0, 0, W, H, {1, 1, 1});
  auto px = [&](double lx) {
    return L + int(std::lround((lx - x_lo) / (x_hi - x_lo) * (W - L - R)));
  };
  auto py = [&](double ly) {
    return H - B - int(std::lround((ly - y_lo) / (y_hi - y_lo) * (H - T - B)));
  };
  for (int e = int(x_lo); e <= int(x_hi); ++e) {
    fill(img, px(e), T, px(e) + 1, H - B, {0.85f, 0.85f, 0.85f});
    text(img, px(e) - 10, H - B + 16, "1e" + std::to_string(e), 11, {0, 0, 0});
  }
  for (int e = int(y_lo); e <= int(y_hi); ++e) {
    fill(img, L, py(e), W - R, py(e) + 1, {0.85f, 0.85f, 0.85f});
    text(img, 20, py(e) + 4, "1e" + std::to_string(e), 11, {0, 0, 0});
  }
  text(img, L + 120, H - 12, "z / n   (log)", 12, {0, 0, 0});
  text(img, 4, 16,
       setup + ": resolution d/z vs z/n; lines analytic, squares measured (tilted), rings (facing)",
       11, {0, 0, 0});
  const RGB pal[] = {{0.8f, 0.1f, 0.1f}, {0.9f, 0.5f, 0.0f}, {0.1f, 0.6f, 0.1f},
                     {0.0f, 0.6f, 0.7f}, {0.1f, 0.2f, 0.9f}, {0.6f, 0.1f, 0.7f}};
  int ci = 0;
  for (double ratio : r.cfg.ratios) {
    const RGB c = pal[ci++ % 6];
    const double n = r.cfg.near, f = n * ratio;
    DepthSetup s;
    for (const DepthSetup& q : r.cfg.setups)
      if (q.name == setup) s = q;
    for (int i = 0; i <= 400; ++i) {
      const double z = n * std::pow(ratio, i / 400.0);
      const double ly = std::log10(analytic_resolution(s, n, f, z) / z), lx = std::log10(z / n);
      if (ly < y_lo || ly > y_hi) continue;
      fill(img, px(lx), py(ly), px(lx) + 2, py(ly) + 2, c);
    }
    for (const ZfightRow& row : r.rows) {
      if (row.setup != setup || row.ratio != ratio || row.d_min < 0) continue;
      const double lx = std::log10(row.z / n), ly = std::log10(row.d_min / row.z);
      const int x = px(lx), y = py(std::clamp(ly, y_lo, y_hi));
      if (row.pair == "tilted") {
        fill(img, x - 3, y - 3, x + 4, y + 4, c);
      } else {
        fill(img, x - 4, y - 4, x + 5, y + 5, c);
        fill(img, x - 2, y - 2, x + 3, y + 3, {1, 1, 1});
      }
    }
    text(img, W - R - 80, T + 14 * ci, "f:n " + num(ratio, "%.0e"), 11, c);
  }
  save_png(out, path, img);
}

}  // namespace

void write_zfight_outputs(OutputSet& out, const ZfightResult& r, const std::string& dir,
                          const std::string& vectors_dir) {
  out.make_directories(dir);
  // CSV: one row per configuration.
  std::ostringstream csv;
  csv << "setup,pair,ratio,n,f,z,z_over_n,d_min,d_min_over_z,analytic,analytic_format,"
         "measured_over_analytic,renders,host_ms,host_us_per_render\n";
  for (const ZfightRow& row : r.rows) {
    csv << row.setup << ',' << row.pair << ',' << num(row.ratio) << ',' << num(row.n) << ','
        << num(row.f) << ',' << num(row.z) << ',' << num(row.z / row.n) << ','
        << (row.d_min < 0 ? "" : num(row.d_min)) << ','
        << (row.d_min < 0 ? "" : num(row.d_min / row.z)) << ',' << num(row.analytic) << ','
        << num(row.analytic_format) << ',' << (row.d_min < 0 ? "" : num(row.d_min / row.analytic))
        << ',' << row.renders << ',' << num(row.host_s * 1e3, "%.3f") << ','
        << num(row.renders ? row.host_s * 1e6 / row.renders : 0, "%.1f") << '\n';
  }
  write_text(out, dir + "/zfight.csv", csv.str());
  // The full sweep: fighting fraction per d.
  std::ostringstream sw;
  // The sweep up to the first separation of the clean run (every larger d is clean too).
  sw << "setup,pair,ratio,z,d_over_z,fight_fraction\n";
  for (const ZfightRow& row : r.rows)
    for (std::size_t k = 0; k < r.d_rel.size(); ++k)
      if (row.fight[k] >= 0 && (row.d_min < 0 || r.d_rel[k] * row.z <= row.d_min * (1 + 1e-9)))
        sw << row.setup << ',' << row.pair << ',' << num(row.ratio) << ',' << num(row.z) << ','
           << num(r.d_rel[k]) << ',' << num(row.fight[k]) << '\n';
  write_text(out, dir + "/zfight_sweep.csv", sw.str());
  std::ostringstream bc;
  bc << "setup,pair,ratio,z,fight_unbiased,constant,slope,eye_distance,eye_distance_over_z,host_"
        "ms\n";
  for (const BiasRow& b : r.bias)
    bc << b.setup << ',' << b.pair << ',' << num(b.ratio) << ',' << num(b.z) << ','
       << num(b.fight_unbiased) << ',' << (b.constant < 0 ? "" : num(b.constant)) << ','
       << (b.slope < 0 ? "" : num(b.slope)) << ',' << num(b.eye_distance) << ','
       << num(b.eye_distance / b.z) << ',' << num(b.host_s * 1e3, "%.3f") << '\n';
  write_text(out, dir + "/bias.csv", bc.str());

  // Markdown tables.
  std::ostringstream md;
  md << "<!-- written by fxraster zfight" << (r.cfg.quick ? " --quick" : "") << " -->\n\n";
  md << "### Agreement: measured / analytic resolution\n\n"
        "| setup | pair | rows | resolved | median | p10 | p90 | min | max |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const DepthSetup& s : r.cfg.setups)
    for (const char* pair : {"tilted", "facing"}) {
      const Agreement a = agreement(r, pair, s.name);
      md << "| " << s.name << " | " << pair << " | " << a.rows << " | " << a.rows - a.unresolved
         << " | " << num(a.median, "%.3f") << " | " << num(a.p10, "%.3f") << " | "
         << num(a.p90, "%.3f") << " | " << num(a.min, "%.3f") << " | " << num(a.max, "%.3f")
         << " |\n";
    }
  for (const char* pair : {"tilted", "facing"}) {
    const Agreement a = agreement(r, pair);
    md << "| **all** | " << pair << " | " << a.rows << " | " << a.rows - a.unresolved << " | **"
       << num(a.median, "%.3f") << "** | " << num(a.p10, "%.3f") << " | " << num(a.p90, "%.3f")
       << " | " << num(a.min, "%.3f") << " | " << num(a.max, "%.3f") << " |\n";
  }
  md << "\n### Smallest clean separation d/z (tilted pair), measured (analytic)\n\n| setup | f:n |";
  for (int iz = 0; iz < r.cfg.z_count; ++iz)
    md << " z" << iz << " |";
  md << "\n|---|---|";
  for (int iz = 0; iz < r.cfg.z_count; ++iz)
    md << "---|";
  md << "\n";
  {
    std::string cur;
    int col = 0;
    for (const ZfightRow& row : r.rows) {
      if (row.pair != "tilted") continue;
      if (col == 0) md << "| " << row.setup << " | " << num(row.ratio, "%.0e") << " |";
      md << " " << (row.d_min < 0 ? std::string("—") : num(row.d_min / row.z, "%.1e")) << " ("
         << num(row.analytic / row.z, "%.1e") << ") |";
      if (++col == r.cfg.z_count) {
        md << "\n";
        col = 0;
      }
    }
  }
  md << "\nz_i = n (f/n)^((i + 1/2)/" << r.cfg.z_count
     << "); — : not resolved below d/z = " << num(r.cfg.d_rel_max)
     << " (or the far plane would cross f).\n";
  md << "\n### Host time\n\n| setup | renders | host s | µs per render (2 orders) "
        "|\n|---|---|---|---|\n";
  for (const DepthSetup& s : r.cfg.setups) {
    int n = 0;
    double t = 0;
    for (const ZfightRow& row : r.rows)
      if (row.setup == s.name) {
        n += row.renders;
        t += row.host_s;
      }
    md << "| " << s.name << " | " << n << " | " << num(t, "%.2f") << " | "
       << num(n ? t * 1e6 / n : 0, "%.1f") << " |\n";
  }
  md << "\nTotal " << num(r.total_s, "%.1f") << " s (study including the bias sweep).\n";
  if (!r.bias.empty()) {
    md << "\n### Depth bias that removes fighting of a coplanar decal (z = sqrt(f n))\n\n"
          "| setup | pair | f:n | fighting unbiased | constant alone (r = exact) | slope alone | "
          "constant as eye distance / z |\n|---|---|---|---|---|---|---|\n";
    for (const BiasRow& b : r.bias)
      md << "| " << b.setup << " | " << b.pair << " | " << num(b.ratio, "%.0e") << " | "
         << num(b.fight_unbiased, "%.3f") << " | " << (b.constant < 0 ? "—" : num(b.constant))
         << " | " << (b.pair == "facing" ? "" : (b.slope < 0 ? "—" : num(b.slope))) << " | "
         << num(b.eye_distance / b.z, "%.2e") << " |\n";
  }
  write_text(out, dir + "/zfight.md", md.str());

  // The analytic resolution as curves (zfight_analytic.csv, the lines of plot_*.png for
  // scripts/zfight-plots.py): per set-up and ratio, z = n (f/n)^(i/N), 24 points per decade;
  // not where the window depth is 0 (reversed Z at z = f: no float step there).
  std::ostringstream an;
  an << "setup,ratio,z_over_n,analytic_over_z\n";
  for (const DepthSetup& s : r.cfg.setups)
    for (double ratio : r.cfg.ratios) {
      const double n = r.cfg.near, f = n * ratio;
      const int steps = std::max(1, int(std::lround(24 * std::log10(ratio))));
      for (int i = 0; i <= steps; ++i) {
        const double z = n * std::pow(ratio, double(i) / steps);
        if (window_depth(s, n, f, z) <= 0) continue;
        an << s.name << ',' << num(ratio) << ',' << num(z / n) << ','
           << num(analytic_resolution(s, n, f, z) / z) << '\n';
      }
    }
  write_text(out, dir + "/zfight_analytic.csv", an.str());

  // Images.
  const std::string& img = dir;  // images beside the tables
  std::ostringstream mk;
  mk << "setup,pair,ratio,n,f,z,d_over_analytic,d,d_over_z,rendered,fight_fraction,size,"
        "mask_hex\n";
  for (const DepthSetup& s : r.cfg.setups) {
    heatmap(out, r, s.name, img + "/heat_" + s.name + ".png");
    plot(out, r, s.name, img + "/plot_" + s.name + ".png");
    if (!r.cfg.quick) {
      const std::vector<MaskCell> cells = mask_cells(r, s);
      masks(out, r, s, cells, img + "/mask_" + s.name + ".png");
      mask_rows(mk, s.name, r.cfg.size, cells);
    }
  }
  if (!r.cfg.quick) write_text(out, dir + "/zfight_masks.csv", mk.str());
  write_zfight_vectors(out, r, vectors_dir.empty() ? dir + "/vectors" : vectors_dir);
}

}  // namespace fxr::study
