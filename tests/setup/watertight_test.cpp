// Watertightness of setup + rasterizer on meshes: jittered grids, fans of >= 64 triangles around
// one vertex, strips of slivers, and meshes whose vertices reach the guard band (|x| = 2^13 - 1
// px) while the viewport sees only a small window. Inside the mesh outline every pixel centre is
// covered exactly once, outside never (exact integer point-in-polygon oracle,
// setup_test_util.hpp); the study rules all_inclusive / all_exclusive give exactly the double
// hits / gaps that the closed / open triangles predict. Vertex orders are rotated and flipped
// at random, so both windings go through setup.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

constexpr int kGuard = (1 << 13) - 1;  // the clip guard band for guard_band_bits = 13

// Grid bits that keep |coord| <= 2^13 exact in FP32 (24-bit mantissa).
int grid_bits_for(int S) {
  return std::min(S, 10);
}

std::int64_t uniform(std::mt19937_64& rng, std::int64_t lo, std::int64_t hi) {
  return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
}

// Checks that all triangles of a mesh have the same orientation class as expected (+1 or -1 per
// triangle) and positive area after normalisation: otherwise the generator made an invalid mesh.
void expect_valid(const Mesh& m, const std::vector<int>& sign) {
  for (std::size_t t = 0; t < m.tris.size(); ++t) {
    std::array<P128, 3> p{};
    for (int i = 0; i < 3; ++i)
      p[i] = {m.v[m.tris[t][i]].nx, m.v[m.tris[t][i]].ny};
    const i128 o = orient(p[0], p[1], p[2]);
    ASSERT_TRUE(sign[t] > 0 ? o > 0 : o < 0) << "generator made a folded triangle " << t;
  }
}

// A grid of quads with columns at xs, rows at ys (in grid units), interior vertices jittered by
// up to a fifth of the neighbouring spacing (so every cell stays convex), each cell split along
// a random diagonal. The outline is the boundary, counter-clockwise.
Mesh jittered_grid(std::mt19937_64& rng, int G, const std::vector<std::int64_t>& xs,
                   const std::vector<std::int64_t>& ys, bool jitter_boundary) {
  Mesh m;
  m.grid_bits = G;
  const int nx = int(xs.size()), ny = int(ys.size());
  auto spacing = [](const std::vector<std::int64_t>& a, int i) {
    std::int64_t s = INT64_MAX;
    if (i > 0) s = std::min(s, a[i] - a[i - 1]);
    if (i + 1 < int(a.size())) s = std::min(s, a[i + 1] - a[i]);
    return s;
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const bool boundary = i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
      const std::int64_t jx = spacing(xs, i) / 5, jy = spacing(ys, j) / 5;
      GridPoint p{xs[i], ys[j]};
      if (!boundary || jitter_boundary) {
        p.nx += uniform(rng, -jx, jx);
        p.ny += uniform(rng, -jy, jy);
      }
      m.v.push_back(p);
    }
  }
  auto id = [nx](int i, int j) { return j * nx + i; };
  std::vector<int> sign;
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (rng() & 1) {
        m.tris.push_back({a, b, c});
        m.tris.push_back({a, c, d});
      } else {
        m.tris.push_back({a, b, d});
        m.tris.push_back({b, c, d});
      }
      sign.push_back(1);
      sign.push_back(1);
    }
  }
  for (int i = 0; i < nx; ++i)
    m.outline.push_back(id(i, 0));
  for (int j = 1; j < ny; ++j)
    m.outline.push_back(id(nx - 1, j));
  for (int i = nx - 2; i >= 0; --i)
    m.outline.push_back(id(i, ny - 1));
  for (int j = ny - 2; j >= 1; --j)
    m.outline.push_back(id(0, j));
  expect_valid(m, sign);
  return m;
}

std::vector<std::int64_t> evenly(std::int64_t start, std::int64_t step, int n) {
  std::vector<std::int64_t> v;
  for (int i = 0; i < n; ++i)
    v.push_back(start + i * step);
  return v;
}

// K triangles around a centre vertex; rim radii vary (a star-shaped outline), angles jittered.
// `box` > 0 pushes every rim vertex out along its ray onto the square |x|, |y| = box (grid units,
// relative to the origin), reaching the guard band.
Mesh fan(std::mt19937_64& rng, int G, GridPoint centre, double radius, int K, std::int64_t box) {
  Mesh m;
  m.grid_bits = G;
  m.v.push_back(centre);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < K; ++k) {
    const double th = 2 * std::numbers::pi * (k + 0.3 * (u(rng) - 0.5)) / K;
    double r = radius * (0.6 + 0.4 * u(rng));
    double dx = std::cos(th), dy = std::sin(th);
    GridPoint p;
    if (box > 0) {  // the ray from the centre to the square's boundary
      const double tx = dx > 0 ? (box - centre.nx) / dx : dx < 0 ? (-box - centre.nx) / dx : 1e300;
      const double ty = dy > 0 ? (box - centre.ny) / dy : dy < 0 ? (-box - centre.ny) / dy : 1e300;
      r = std::min(tx, ty);
      p = {std::clamp<std::int64_t>(std::llround(centre.nx + r * dx), -box, box),
           std::clamp<std::int64_t>(std::llround(centre.ny + r * dy), -box, box)};
    } else {
      p = {centre.nx + std::llround(r * dx), centre.ny + std::llround(r * dy)};
    }
    m.v.push_back(p);
  }
  std::vector<int> sign;
  for (int k = 0; k < K; ++k) {
    m.tris.push_back({0, 1 + k, 1 + (k + 1) % K});
    sign.push_back(1);
    m.outline.push_back(1 + k);
  }
  expect_valid(m, sign);
  return m;
}

// A triangle strip between a bottom and a top chain: vertex sequence b0 t0 b1 t1 ..., triangle
// k = (s_k, s_k+1, s_k+2), alternately clockwise and counter-clockwise as strips are.
Mesh strip(std::mt19937_64& rng, int G, GridPoint origin, std::int64_t step, std::int64_t height,
           int n) {
  Mesh m;
  m.grid_bits = G;
  for (int i = 0; i < n; ++i) {
    const std::int64_t jx = step / 5, jy = height / 5;
    m.v.push_back(
        {origin.nx + i * step + uniform(rng, -jx, jx), origin.ny + uniform(rng, -jy, jy)});
    m.v.push_back({origin.nx + i * step + step / 2 + uniform(rng, -jx, jx),
                   origin.ny + height + uniform(rng, -jy, jy)});
  }
  std::vector<int> sign;
  for (int k = 0; k + 2 < 2 * n; ++k) {
    m.tris.push_back({k, k + 1, k + 2});
    sign.push_back(k % 2 ? 1 : -1);
  }
  for (int i = 0; i < n; ++i)
    m.outline.push_back(2 * i);
  for (int i = n - 1; i >= 0; --i)
    m.outline.push_back(2 * i + 1);
  expect_valid(m, sign);
  return m;
}

struct Case {
  std::string name;
  Mesh mesh;
  Rect viewport;
  std::vector<int> levels{64, 16, 4};
};

std::vector<Case> make_cases(std::mt19937_64& rng, int S) {
  const int G = grid_bits_for(S);
  const std::int64_t px = std::int64_t(1) << G;  // one pixel in grid units
  std::vector<Case> cs;
  const Rect vp{16, 8, 176, 168};
  // A jittered grid of 12 x 12 px cells over part of the viewport (cells of 2 px at S=0 could not
  // be jittered: at G=0 the jitter is in whole pixels, so cells are 12 px everywhere).
  cs.push_back({"grid",
                jittered_grid(rng, G, evenly(30 * px + 3, 12 * px, 12),
                              evenly(20 * px + 1, 12 * px, 12), true),
                vp});
  // A fine grid of 5 px cells with a single-level walk.
  cs.push_back(
      {"fine_grid",
       jittered_grid(rng, G, evenly(10 * px, 5 * px, 30), evenly(4 * px, 5 * px, 34), true),
       vp,
       {8}});
  // A fan of 96 triangles; a fan of 64 whose rim is cut by the viewport.
  cs.push_back({"fan96",
                fan(rng, G, {97 * px + px / 3, 90 * px + px / 7}, 70.0 * px, 96, 0),
                vp,
                {32, 8, 2}});
  cs.push_back({"fan64_clipped", fan(rng, G, {60 * px + 1, 150 * px + 3}, 140.0 * px, 64, 0), vp});
  // Strips: slivers 2.5 px high and 37 px long; a steep one.
  cs.push_back(
      {"strip_slivers", strip(rng, G, {17 * px, 40 * px + px / 2}, 37 * px, 5 * px / 2, 6), vp});
  cs.push_back({"strip", strip(rng, G, {20 * px, 100 * px}, 9 * px, 31 * px, 16), vp, {16, 4}});
  // Guard band: rim vertices on the square |x|, |y| = 2^13 - 1 px, centre inside the viewport;
  // a grid whose outer columns and rows lie at the guard band, seen through two viewports.
  const std::int64_t box = kGuard * px;
  cs.push_back(
      {"fan_guard_band", fan(rng, G, {90 * px + 5, 80 * px + 1}, 0, 64, box), vp, {1024, 64, 8}});
  std::vector<std::int64_t> cols{-box, -3000 * px, 40 * px + 3, 81 * px, 130 * px + 7, box};
  std::vector<std::int64_t> rows{-box, -20 * px, 50 * px + 1, 95 * px, 150 * px, box};
  cs.push_back({"grid_guard_band", jittered_grid(rng, G, cols, rows, false), vp});
  std::vector<std::int64_t> cols2{-box, 3900 * px + 1, 3990 * px, 4050 * px + 2, box};
  cs.push_back({"grid_guard_band_far", jittered_grid(rng, G, cols2, cols2, false),
                Rect{3936, 3936, 4096, 4096}});
  return cs;
}

class Watertight : public ::testing::TestWithParam<int> {};

TEST_P(Watertight, MeshesCoverEveryInteriorSampleOnce) {
  const int S = GetParam();
  std::mt19937_64 rng(test_seed(0x5eed0000 + S));
  long inside = 0, shared = 0, boundary = 0;
  for (const Case& c : make_cases(rng, S)) {
    for (TieRule rule : kAllRules) {
      SCOPED_TRACE(c.name + ", rule " + name(rule) + ", S=" + std::to_string(S));
      const Ctx ctx = make_ctx(S, rule, c.viewport, c.levels);
      const Coverage cov = rasterize_mesh(ctx, c.mesh, &rng);
      const WatertightCounts n = check_mesh_coverage(ctx, c.mesh, cov);
      EXPECT_EQ(n.errors, 0);
      EXPECT_GT(n.inside, 200) << "the mesh should cover a good part of the viewport";
      if (rule == TieRule::TopLeft) {
        inside += n.inside;
        shared += n.shared;
        boundary += n.boundary;
      }
    }
  }
  std::printf(
      "S=%d: %ld interior samples checked per rule, %ld on shared edges or vertices, "
      "%ld on outlines\n",
      S, inside, shared, boundary);
}

INSTANTIATE_TEST_SUITE_P(SubpixelBits, Watertight, ::testing::Values(0, 4, 8, 16));

// At S = 0 every vertex is on whole pixels, so many edges of a fine grid pass exactly through
// pixel centres: the study rules must show double hits and gaps there, and the fill rules none.
TEST(Watertight, StudyRulesShowDoubleHitsAndGaps) {
  std::mt19937_64 rng(test_seed(77));
  const Mesh m = jittered_grid(rng, 0, evenly(20, 6, 20), evenly(20, 6, 20), true);
  const Rect vp{0, 0, 160, 160};
  long doubles = 0, gaps = 0, interior = 0;
  for (TieRule rule : {TieRule::AllInclusive, TieRule::AllExclusive}) {
    const Ctx ctx = make_ctx(0, rule, vp);
    const Coverage cov = rasterize_mesh(ctx, m);
    const std::vector<P128> poly = outline_internal(m, 0);
    for (int y = vp.y0; y < vp.y1; ++y) {
      for (int x = vp.x0; x < vp.x1; ++x) {
        const P128 s = pixel_centre(x, y, 0);
        if (point_in_polygon(poly, s.x, s.y) != Where::Inside) continue;
        interior += rule == TieRule::AllInclusive;
        if (rule == TieRule::AllInclusive) doubles += cov.at(x, y) >= 2;
        if (rule == TieRule::AllExclusive) gaps += cov.at(x, y) == 0;
      }
    }
    const WatertightCounts n = check_mesh_coverage(ctx, m, cov);
    EXPECT_EQ(n.errors, 0);
  }
  std::printf("all_inclusive: %ld double hits, all_exclusive: %ld gaps, of %ld interior samples\n",
              doubles, gaps, interior);
  EXPECT_GT(doubles, 20);
  EXPECT_GT(gaps, 20);
}

}  // namespace
}  // namespace fxr::test
