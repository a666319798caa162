// precision.vertex_arithmetic (docs/vertex-clip.md, "The FP64 front end"): the FP64 front end's
// snapped window coordinates against the exact rational viewport transform, computed here in
// integers; the depth-fighting case of the issue that asked for the knob: two planes exactly one
// D24 step apart, drawn from clip space, which an exact front end keeps apart everywhere; and
// that fp32 (the default) is today's front end bit for bit: the vertex stage's clip positions and
// the window coordinates of the accepted triangles against a plain-float oracle written here
// from docs/vertex-clip.md ("Vertex stage", "Viewport transform"), on random objects and on
// scenes/default.json, and the default and an explicit fp32 rendering the same bits.
// (scripts/output-hashes.sh shows the same over the gallery, the study, the vectors and the raster
// lists: fp32 leaves every image, depth, vector and list output identical.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include "common/seed.hpp"
#include "fxr/clip/clip.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/vertex/vertex.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace fxr {
namespace {

using i128 = __int128;

// RNE(num / den), den > 0, exactly.
std::int64_t rne_div(i128 num, i128 den) {
  i128 q = num / den, r = num % den;
  if (r < 0) {
    q -= 1;
    r += den;
  }
  if (2 * r > den || (2 * r == den && (q & 1))) ++q;
  return std::int64_t(q);
}

template <class Real>
SetupResult through_front_end(const ClipConfig& cc, const SetupConfig& sc,
                              const ClipTriangleT<Real>& t) {
  std::vector<WindowTriangleT<Real>> win;
  ClipStats cs;
  EXPECT_EQ(clip_triangle(cc, t, win, cs), ClipOutcome::Accepted);
  SetupStats ss;
  return win.size() == 1 ? setup_triangle(sc, win[0], ss) : SetupResult{};
}

// Clip-space vertex 0 at integer (x, y) with integer w: its exact window position in the GL
// convention is ((x/w + 1) W/2, (y/w + 1) H/2), snapped (RNE) to 2^-S: RNE((x + w) W 2^S / (2w)).
// The FP64 front end gives that for every vertex tried (its rounding error, ~1e-11 of a subpixel
// here, is far below the distance 1/(2w) subpixels of any exact value from a tie); FP32 does not
// always (its error reaches ~0.1 subpixel at these magnitudes).
TEST(FrontEnd64, SnapsTheExactViewportTransform) {
  std::mt19937_64 rng(test::test_seed(71));
  const int W = 4096, H = 3000;
  PrecisionConfig p;
  ClipConfig cc;
  cc.viewport = {0, 0, W, H};
  cc.guard_band_bits = p.guard_band_bits;
  const Budgets b = derive_budgets(p);
  const SetupConfig sc = make_setup_config(p, b, cc.viewport, std::nullopt, CullMode::None, true);
  const int S = p.subpixel_bits;
  std::uniform_int_distribution<int> wd(1, 1000);
  int fp32_off = 0, n = 0;
  for (int k = 0; k < 4000; ++k) {
    const int w = wd(rng);
    std::uniform_int_distribution<int> xd(-(w * 7) / 10, (w * 7) / 10);
    const int x = xd(rng), y = xd(rng);
    ClipTriangle64 t64;
    ClipTriangle t32;
    const double d = 0.25 * w;  // vertices 1 and 2: a counter-clockwise right triangle
    const std::array<std::array<double, 2>, 3> xy{
        {{double(x), double(y)}, {double(x) + d, double(y)}, {double(x), double(y) + d}}};
    for (int v = 0; v < 3; ++v) {
      t64.v[v].pos = {xy[v][0], xy[v][1], 0.0, double(w)};
      t32.v[v].pos = {float(xy[v][0]), float(xy[v][1]), 0.0f, float(w)};
    }
    const SetupResult r64 = through_front_end(cc, sc, t64);
    const SetupResult r32 = through_front_end(cc, sc, t32);
    ASSERT_TRUE(r64.accepted() && r32.accepted()) << "x=" << x << " y=" << y << " w=" << w;
    // Setup keeps vertex 0 first (a counter-clockwise triangle is not reordered); snapped
    // coordinates are in internal units, 2 per 2^-S.
    const std::int64_t ex = 2 * rne_div(i128(x + w) * W << S, 2 * i128(w));
    const std::int64_t ey = 2 * rne_div(i128(y + w) * H << S, 2 * i128(w));
    EXPECT_EQ(r64->x[0], ex) << "x=" << x << " w=" << w;
    EXPECT_EQ(r64->y[0], ey) << "y=" << y << " w=" << w;
    fp32_off += (r32->x[0] != ex) + (r32->y[0] != ey);
    n += 2;
  }
  std::printf("FP32 front end: %d of %d snapped coordinates differ from the exact ones\n", fp32_off,
              n);
  EXPECT_GT(fp32_off, 0) << "the FP32 front end should round differently somewhere";
}

// Two planes facing the camera, their window depths exactly k / (2^24 - 1) and (k + 1) / (2^24 -
// 1), i.e. stored D24 values k and k + 1 for an exact front end, each drawn from clip space with
// w = 3 (clip z = (2 z_w - 1) w: the divide is inexact), one pair per 8x8 tile of a 64x64
// framebuffer with its own k. Drawn near-then-far and far-then-near with depth func less: a
// pixel fights where the far plane's colour shows in either order. FP64: no pixel fights; FP32:
// the rounding of the divide and the depth-range transform, about one D24 step, makes some tiles
// fight (the count is printed). FP64 also stores exactly k for the near plane at every pixel.
TEST(FrontEnd64, PlanesOneD24StepApartDoNotFight) {
  std::mt19937_64 rng(test::test_seed(72));
  const int N = 64, T = 8;
  const double step = 1.0 / 16777215.0;
  std::uniform_int_distribution<std::int64_t> kd(1000, 16000000);
  std::vector<std::int64_t> ks;
  for (int i = 0; i < (N / T) * (N / T); ++i)
    ks.push_back(kd(rng));
  const double w = 3;
  auto quads = [&](bool near_first, auto real) {
    using Real = decltype(real);
    std::vector<ClipTriangleT<Real>> tris;
    for (int ty = 0; ty < N / T; ++ty)
      for (int tx = 0; tx < N / T; ++tx) {
        const std::int64_t k = ks[std::size_t(ty * (N / T) + tx)];
        // NDC of the tile's corners, times w.
        const double x0 = (2.0 * tx * T / N - 1) * w, x1 = (2.0 * (tx + 1) * T / N - 1) * w;
        const double y0 = (2.0 * ty * T / N - 1) * w, y1 = (2.0 * (ty + 1) * T / N - 1) * w;
        for (int pass = 0; pass < 2; ++pass) {
          const bool near = (pass == 0) == near_first;
          const double zw = double(near ? k : k + 1) * step;
          const double zc = (2 * zw - 1) * w;
          const std::array<std::array<double, 2>, 4> c{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
          for (const auto& idx : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
            ClipTriangleT<Real> t;
            for (int v = 0; v < 3; ++v)
              t.v[v].pos = {Real(c[idx[v]][0]), Real(c[idx[v]][1]), Real(zc), Real(w)};
            t.flat_rgba = near ? std::array<std::uint8_t, 4>{255, 0, 0, 255}
                               : std::array<std::uint8_t, 4>{0, 0, 255, 255};
            t.id = std::uint32_t(tris.size());
            tris.push_back(t);
          }
        }
      }
    return tris;
  };
  RasterCoreConfig cfg;
  cfg.width = cfg.height = N;
  cfg.viewport = {0, 0, N, N};
  ClipConfig cc;
  cc.viewport = cfg.viewport;
  auto fights = [&](auto real, int& tiles) {
    std::vector<std::uint8_t> fight(std::size_t(N * N), 0);
    for (const bool near_first : {true, false}) {
      cfg.precision.vertex_arithmetic =
          sizeof(real) == 8 ? VertexArithmetic::FP64 : VertexArithmetic::FP32;
      const RenderResult r = render_clip_triangles(quads(near_first, real), cfg, cc);
      for (std::size_t i = 0; i < fight.size(); ++i)
        if (r.fb.color[i][2] == 255) fight[i] = 1;
      if (sizeof(real) == 8 && near_first) {  // FP64: the stored depth is k itself
        int off = 0;
        for (int y = 0; y < N; ++y)
          for (int x = 0; x < N; ++x)
            off += r.fb.depth.at(x, y) != std::uint32_t(ks[std::size_t((y / T) * (N / T) + x / T)]);
        EXPECT_EQ(off, 0) << "pixels whose stored depth is not the near plane's k";
      }
    }
    int pixels = 0;
    tiles = 0;
    for (int ty = 0; ty < N / T; ++ty)
      for (int tx = 0; tx < N / T; ++tx) {
        int f = 0;
        for (int y = ty * T; y < (ty + 1) * T; ++y)
          for (int x = tx * T; x < (tx + 1) * T; ++x)
            f += fight[std::size_t(y * N + x)];
        pixels += f;
        tiles += f > 0;
      }
    return pixels;
  };
  int tiles64 = 0, tiles32 = 0;
  EXPECT_EQ(fights(double(0), tiles64), 0);
  EXPECT_EQ(tiles64, 0);
  const int px32 = fights(float(0), tiles32);
  std::printf("FP32 front end: %d of %d tiles (%d pixels) fight; FP64: none\n", tiles32,
              (N / T) * (N / T), px32);
  EXPECT_GT(tiles32, 0) << "the FP32 front end should merge some pairs";
}

// -- fp32: the front end of today, bit for bit, against a plain-float oracle --

// An object of n random vertices in [-1, 1]^3, consecutive triples its triangles.
Object random_soup(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1);
  Object o;
  o.name = "random";
  o.type = "grid";
  for (int v = 0; v < n; ++v)
    o.mesh.positions.push_back({u(rng), u(rng), u(rng)});
  for (std::uint32_t i = 0; i + 2 < std::uint32_t(n); i += 3)
    o.mesh.triangles.push_back({i, i + 1, i + 2});
  return o;
}

bool same_bits(float a, float b) {
  std::uint32_t x = 0, y = 0;
  std::memcpy(&x, &a, 4);
  std::memcpy(&y, &b, 4);
  return x == y;
}

// The oracle's clip-space position of object-space point p (docs/vertex-clip.md, "Vertex stage"):
// MVP = (P V) M in binary64, rounded once to binary32; p rounded to binary32; then
// clip_i = (MVP_i0 x + MVP_i1 y) + (MVP_i2 z + MVP_i3), each product and sum one binary32
// operation in this order (the two halves summed pairwise, as glm's mat4 * vec4 forms it: the
// order is the vertex stage's; a different order changes some bits, which this test would see).
std::array<float, 4> oracle_clip(const glm::dmat4& pvm, const glm::dvec3& p) {
  float m[4][4];  // m[col][row], column-major as glm
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      m[c][r] = float(pvm[c][r]);
  const float x = float(p.x), y = float(p.y), z = float(p.z);
  std::array<float, 4> out{};
  for (int r = 0; r < 4; ++r) {
    const float a = m[0][r] * x;
    const float b = m[1][r] * y;
    const float c = m[2][r] * z;
    const float d = m[3][r];  // times w = 1: exact
    const float ab = a + b;
    const float cd = c + d;
    out[std::size_t(r)] = ab + cd;
  }
  return out;
}

// The oracle's window vertex (docs/vertex-clip.md, "Viewport transform", gl convention,
// neg_one_to_one): x_n = x / w, ...; x_w = (x_n + 1) (W / 2) + x0; z_w = n + (f - n)((z_n + 1) /
// 2); inv_w = 1 / w, every operation binary32.
std::array<float, 4> oracle_window(const std::array<float, 4>& c, const Rect& vp, float n,
                                   float f) {
  const float w = c[3];
  const float xn = c[0] / w, yn = c[1] / w, zn = c[2] / w;
  const float hw = float(vp.width()) * 0.5f, hh = float(vp.height()) * 0.5f;
  const float x = (xn + 1.0f) * hw + float(vp.x0);
  const float y = (yn + 1.0f) * hh + float(vp.y0);
  const float z = n + (f - n) * ((zn + 1.0f) * 0.5f);
  return {x, y, z, 1.0f / w};
}

struct OracleCount {
  int vertices = 0, window_vertices = 0, clip_off = 0, window_off = 0;
};

// Every vertex of every triangle the vertex stage emits against the oracle, and, for each
// triangle the clipper accepts untouched, its window vertices.
OracleCount check_against_oracle(const Scene& scene) {
  OracleCount n;
  VertexStats vs;
  const std::vector<ClipTriangle> tris = run_vertex_stage(scene, vs);
  const double aspect = double(scene.viewport.width()) / double(scene.viewport.height());
  const glm::dmat4 pv =
      projection_matrix(scene.projection, aspect, scene.clip_depth) * view_matrix(scene.camera);
  const ClipConfig cc = clip_config_for(scene);
  EXPECT_EQ(scene.viewport_convention, ViewportConvention::GL);
  EXPECT_EQ(scene.clip_depth, ClipDepth::NegOneToOne);
  std::size_t t = 0;
  for (const Object& o : scene.objects) {
    const glm::dmat4 pvm = pv * o.model;
    for (const auto& tri : o.mesh.triangles) {
      if (t >= tris.size()) {
        ADD_FAILURE() << "the vertex stage emitted fewer triangles than the meshes have";
        return n;
      }
      const ClipTriangle& ct = tris[t++];
      std::array<std::array<float, 4>, 3> clip{};
      for (int v = 0; v < 3; ++v) {
        clip[std::size_t(v)] = oracle_clip(pvm, o.mesh.positions[tri[std::size_t(v)]]);
        bool same = true;
        for (int i = 0; i < 4; ++i)
          same = same && same_bits(ct.v[std::size_t(v)].pos[std::size_t(i)],
                                   clip[std::size_t(v)][std::size_t(i)]);
        n.clip_off += !same;
        ++n.vertices;
      }
      std::vector<WindowTriangle> win;
      ClipStats cs;
      if (clip_triangle(cc, ct, win, cs) != ClipOutcome::Accepted || cs.trivially_accepted == 0)
        continue;
      for (int v = 0; v < 3; ++v) {
        const auto o_w = oracle_window(clip[std::size_t(v)], scene.viewport,
                                       float(scene.depth_near), float(scene.depth_far));
        const WindowVertex& m = win[0].v[std::size_t(v)];
        n.window_off += !(same_bits(m.x, o_w[0]) && same_bits(m.y, o_w[1]) &&
                          same_bits(m.z, o_w[2]) && same_bits(m.inv_w, o_w[3]));
        ++n.window_vertices;
      }
    }
  }
  EXPECT_EQ(t, tris.size());
  return n;
}

// Random objects (positions in [-1, 1]^3, a random scale, rotation and translation) seen by a
// random camera: every clip position and every accepted window vertex bit for bit the oracle's.
TEST(FrontEnd32, VertexStageAndViewportAreThePlainFloatOracle) {
  std::mt19937_64 rng(test::test_seed(73));
  std::uniform_real_distribution<double> u(-1, 1);
  int vertices = 0, window_vertices = 0;
  for (int k = 0; k < 40; ++k) {
    Scene s;
    s.width = 640 + int(rng() % 600);
    s.height = 360 + int(rng() % 600);
    s.viewport = {0, 0, s.width, s.height};
    s.camera.eye = {4 * u(rng), 4 * u(rng), 6 + 2 * u(rng)};
    s.camera.target = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
    s.projection.fovy_deg = 40 + 30 * (u(rng) + 1);
    for (int ob = 0; ob < 3; ++ob) {
      Object o = random_soup(rng, 300);
      const glm::dvec3 axis = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + 0.01);
      o.model = glm::translate(glm::dmat4(1), {u(rng), u(rng), u(rng)}) *
                glm::rotate(glm::dmat4(1), 3.14159 * u(rng), axis) *
                glm::scale(glm::dmat4(1), glm::dvec3(0.3 + 0.5 * (u(rng) + 1)));
      s.objects.push_back(o);
    }
    const OracleCount n = check_against_oracle(s);
    EXPECT_EQ(n.clip_off, 0) << "scene " << k << ": clip positions not the oracle's";
    EXPECT_EQ(n.window_off, 0) << "scene " << k << ": window vertices not the oracle's";
    vertices += n.vertices;
    window_vertices += n.window_vertices;
  }
  EXPECT_EQ(vertices, 40 * 3 * 300);
  EXPECT_GT(window_vertices, vertices / 2) << "too few triangles accepted to test the viewport";
}

TEST(FrontEnd32, DefaultSceneIsThePlainFloatOracle) {
  const Scene s = load_scene(std::string(FXR_SOURCE_DIR) + "/scenes/default.json");
  const OracleCount n = check_against_oracle(s);
  EXPECT_EQ(n.clip_off, 0);
  EXPECT_EQ(n.window_off, 0);
  EXPECT_GT(n.vertices, 3000);
  EXPECT_GT(n.window_vertices, n.vertices / 2);
}

// The oracle can fail: the same positions summed left to right, ((a + b) + c) + d, differ in
// some bits from the vertex stage's (so the bit-for-bit checks above are not vacuous).
TEST(FrontEnd32, TheOracleSeesAnotherSummationOrder) {
  std::mt19937_64 rng(test::test_seed(74));
  std::uniform_real_distribution<double> u(-1, 1);
  const Scene s = load_scene(std::string(FXR_SOURCE_DIR) + "/scenes/default.json");
  const glm::dmat4 pvm =
      projection_matrix(s.projection, double(s.width) / double(s.height), s.clip_depth) *
      view_matrix(s.camera) * s.objects[0].model;
  int differ = 0;
  for (int k = 0; k < 10000; ++k) {
    const glm::dvec3 p{u(rng), u(rng), u(rng)};
    const std::array<float, 4> o = oracle_clip(pvm, p);
    for (int r = 0; r < 4; ++r) {
      const float m0 = float(pvm[0][r]), m1 = float(pvm[1][r]), m2 = float(pvm[2][r]),
                  m3 = float(pvm[3][r]);
      const float lr = ((m0 * float(p.x) + m1 * float(p.y)) + m2 * float(p.z)) + m3;
      differ += !same_bits(lr, o[std::size_t(r)]);
    }
  }
  EXPECT_GT(differ, 0);
}

// The default is fp32: a scene rendered without the key, with "fp32" given explicitly, gives
// the same bits; fp64 moves depth (the FP32 divide and viewport are most of the floors' depth
// error, accuracy-vs-cost.md) and, on random vertices, its clip positions are the double
// products the float ones round: never further than the float error bound, and equal only where
// the float arithmetic happened to be exact.
TEST(FrontEnd32, DefaultAndExplicitFp32AreTheSameBitsFp64IsNot) {
  const std::string path = std::string(FXR_SOURCE_DIR) + "/scenes/fx-checker-floor.json";
  const Scene def = load_scene(path);
  ASSERT_EQ(def.precision.vertex_arithmetic, VertexArithmetic::FP32);
  const Scene f32 = load_scene(path, {"precision.vertex_arithmetic=\"fp32\""});
  const Scene f64 = load_scene(path, {"precision.vertex_arithmetic=\"fp64\""});
  ASSERT_EQ(f64.precision.vertex_arithmetic, VertexArithmetic::FP64);
  const RenderResult a = render_scene(def), b = render_scene(f32), c = render_scene(f64);
  ASSERT_EQ(a.fb.color.size(), b.fb.color.size());
  EXPECT_TRUE(a.fb.color == b.fb.color);
  EXPECT_TRUE(a.fb.depth.data() == b.fb.depth.data());
  EXPECT_EQ(a.stats.raster.fragments, b.stats.raster.fragments);
  std::size_t depth_changed = 0;
  for (std::size_t i = 0; i < a.fb.depth.data().size(); ++i)
    depth_changed += a.fb.depth.data()[i] != c.fb.depth.data()[i];
  std::printf("fp64 changes %zu of %zu stored depths of fx-checker-floor\n", depth_changed,
              a.fb.depth.data().size());
  EXPECT_GT(depth_changed, 1000u);

  // Vertex by vertex: fp64 against fp32 on the random objects of the oracle test.
  std::mt19937_64 rng(test::test_seed(75));
  std::uniform_real_distribution<double> u(-1, 1);
  Scene s;
  s.width = s.height = 512;
  s.viewport = {0, 0, 512, 512};
  Object o = random_soup(rng, 3000);
  o.model = glm::rotate(glm::dmat4(1), 0.7, glm::dvec3(0.3, 0.8, 0.5));
  s.objects.push_back(o);
  VertexStats vs32, vs64;
  const std::vector<ClipTriangle> t32 = run_vertex_stage(s, vs32);
  const std::vector<ClipTriangle64> t64 = run_vertex_stage64(s, vs64);
  ASSERT_EQ(t32.size(), t64.size());
  int equal = 0, total = 0;
  for (std::size_t t = 0; t < t32.size(); ++t)
    for (int v = 0; v < 3; ++v)
      for (int i = 0; i < 4; ++i) {
        const double f = t32[t].v[std::size_t(v)].pos[std::size_t(i)];
        const double d = t64[t].v[std::size_t(v)].pos[std::size_t(i)];
        // Each of the 3 products and 3 sums rounds by at most 2^-24 of its value; the values
        // are at most |M| 3 (positions in [-1, 1]): a bound of 8 ulps of 8 |M|_max is generous.
        EXPECT_LE(std::fabs(f - d), 64 * 8.0 * std::ldexp(1.0, -24)) << t << " " << v << " " << i;
        equal += f == d;
        ++total;
      }
  std::printf("fp64 clip coordinates equal to fp32's: %d of %d\n", equal, total);
  EXPECT_LT(equal, total / 2) << "fp64 should differ from fp32 where the float arithmetic rounds";
}

}  // namespace
}  // namespace fxr
