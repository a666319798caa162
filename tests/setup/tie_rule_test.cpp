// Tie rules on vertices and edges exactly on pixel centres: horizontal, vertical and diagonal
// shared edges, and a vertex shared by eight triangles. The oracle is hand-labelled: each test
// triangle lists its edges as left / right / top / bottom (y-up, read off the drawing in the
// comments), and each rule's inclusive edges come from the table in docs/conventions.md. A
// pixel centre on an edge is covered iff every edge it lies on is inclusive. The owners of the
// shared vertex and of the spokes are also pinned by name.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "setup/setup_test_util.hpp"

namespace fxr::test {
namespace {

enum class Side { Left, Right, Top, Bottom };

bool inclusive(TieRule r, Side s) {  // docs/conventions.md, "Fill rule"
  switch (r) {
    case TieRule::TopLeft:
      return s == Side::Left || s == Side::Bottom;
    case TieRule::TopLeftYUp:
      return s == Side::Left || s == Side::Top;
    case TieRule::BottomRight:
      return s == Side::Right || s == Side::Top;
    case TieRule::AllInclusive:
      return true;
    case TieRule::AllExclusive:
      return false;
  }
  return false;
}

// A counter-clockwise triangle in half-pixel units (pixel centre p is at 2p + 1) with the side
// of edge v0->v1, v1->v2, v2->v0.
struct Labelled {
  std::array<std::array<int, 2>, 3> h;
  std::array<Side, 3> side;
};

bool oracle_covers(const Labelled& t, TieRule rule, int px, int py) {
  const P128 s{2 * px + 1, 2 * py + 1};
  for (int i = 0; i < 3; ++i) {
    const P128 a{t.h[i][0], t.h[i][1]}, b{t.h[(i + 1) % 3][0], t.h[(i + 1) % 3][1]};
    const i128 o = orient(a, b, s);
    if (o < 0 || (o == 0 && !inclusive(rule, t.side[i]))) return false;
  }
  return true;
}

std::set<std::pair<int, int>> model_coverage(const Ctx& ctx, const Labelled& t,
                                             const std::array<int, 3>& order) {
  WindowTriangle w;
  for (int i = 0; i < 3; ++i) {
    w.v[i].x = float(t.h[order[i]][0]) / 2;  // exact: small integers halved
    w.v[i].y = float(t.h[order[i]][1]) / 2;
  }
  SetupStats ss;
  RasterStats rs;
  std::vector<Quad> quads, brute;
  std::set<std::pair<int, int>> cov;
  auto st = setup_triangle(ctx.setup, w, ss);
  if (!st) return cov;
  rasterize(ctx.raster, *st, quads, rs);
  rasterize_brute_force(ctx.raster, *st, brute);
  for (const Quad& q : quads) {
    for (int bit = 0; bit < 4; ++bit) {
      if (q.mask & (1 << bit)) cov.insert({q.x + (bit & 1), q.y + (bit >> 1)});
    }
  }
  std::set<std::pair<int, int>> bcov;
  for (const Quad& q : brute) {
    for (int bit = 0; bit < 4; ++bit) {
      if (q.mask & (1 << bit)) bcov.insert({q.x + (bit & 1), q.y + (bit >> 1)});
    }
  }
  EXPECT_EQ(cov, bcov);
  return cov;
}

constexpr int kArea = 48;  // pixels [0, 48)^2 hold every test triangle

// Eight triangles around the pixel centre (20.5, 20.5), rim 6 px away at 45 degree steps:
// spokes are horizontal, vertical and diagonal lines through pixel centres.
//        r3   r2   r1
//          \  |  /
//     r4 --- c --- r0        T_k = (c, r_k, r_k+1)
//          /  |  \.
//        r5   r6   r7
std::vector<Labelled> star() {
  const int c = 41, d = 12;  // half-pixel units
  const std::array<std::array<int, 2>, 8> r{{{c + d, c},
                                             {c + d, c + d},
                                             {c, c + d},
                                             {c - d, c + d},
                                             {c - d, c},
                                             {c - d, c - d},
                                             {c, c - d},
                                             {c + d, c - d}}};
  using S = Side;
  // Sides of c->r_k, r_k->r_k+1, r_k+1->c, read off the drawing (a ccw edge going down is a
  // left edge, going up a right edge; going right a bottom edge, going left a top edge).
  const std::array<std::array<Side, 3>, 8> sides{{{S::Bottom, S::Right, S::Left},
                                                  {S::Right, S::Top, S::Left},
                                                  {S::Right, S::Top, S::Left},
                                                  {S::Right, S::Left, S::Bottom},
                                                  {S::Top, S::Left, S::Right},
                                                  {S::Left, S::Bottom, S::Right},
                                                  {S::Left, S::Bottom, S::Right},
                                                  {S::Left, S::Right, S::Top}}};
  std::vector<Labelled> t;
  for (int k = 0; k < 8; ++k)
    t.push_back({{{{c, c}, r[k], r[(k + 1) % 8]}}, sides[k]});
  return t;
}

// The square [2.5, 10.5]^2 split along its diagonal through pixel centres, and the square
// [12, 22]^2 with whole-pixel corners (representable at S = 0) whose diagonal also passes
// through pixel centres (12.5, 12.5), (13.5, 13.5), ...
std::vector<Labelled> split_squares() {
  using S = Side;
  return {{{{{5, 5}, {21, 5}, {21, 21}}}, {S::Bottom, S::Right, S::Left}},     // lower right
          {{{{5, 5}, {21, 21}, {5, 21}}}, {S::Right, S::Top, S::Left}},        // upper left
          {{{{24, 24}, {44, 24}, {44, 44}}}, {S::Bottom, S::Right, S::Left}},  // lower right
          {{{{24, 24}, {44, 44}, {24, 44}}}, {S::Right, S::Top, S::Left}}};    // upper left
}

// Half-pixel vertices snap away at S = 0 (the vertex grid is whole pixels there).
bool representable(const Labelled& t, int S) {
  for (const auto& v : t.h) {
    if (S == 0 && ((v[0] | v[1]) & 1)) return false;
  }
  return true;
}

// Two triangles sharing the horizontal edge y = 6.5 from x = 2.5 to 12.5 (and pixel centres
// at its ends), one above, one below; shifted right of the square.
std::vector<Labelled> horizontal_pair() {
  using S = Side;
  return {{{{{29, 13}, {49, 13}, {39, 25}}}, {S::Bottom, S::Right, S::Left}},  // above
          {{{{29, 13}, {39, 1}, {49, 13}}}, {S::Left, S::Right, S::Top}}};     // below
}

constexpr std::array<std::array<int, 3>, 6> kOrders{
    {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};

// Every test triangle, every rule, every vertex order (clockwise ones reordered by setup),
// several subpixel precisions: the model's coverage equals the labelled oracle's.
TEST(TieRule, MatchesHandLabelledEdges) {
  std::vector<Labelled> all = star();
  for (const auto& t : split_squares())
    all.push_back(t);
  for (const auto& t : horizontal_pair())
    all.push_back(t);
  long on_edges = 0;
  for (int S : {0, 1, 4, 8, 16}) {
    for (TieRule rule : kAllRules) {
      const Ctx ctx = make_ctx(S, rule, Rect{0, 0, kArea, kArea}, {16, 4});
      for (std::size_t n = 0; n < all.size(); ++n) {
        if (!representable(all[n], S)) continue;
        std::set<std::pair<int, int>> want;
        for (int y = 0; y < kArea; ++y) {
          for (int x = 0; x < kArea; ++x) {
            if (oracle_covers(all[n], rule, x, y)) want.insert({x, y});
            if (S == 1 && rule == TieRule::AllInclusive &&
                oracle_covers(all[n], rule, x, y) !=
                    oracle_covers(all[n], TieRule::AllExclusive, x, y))
              ++on_edges;
          }
        }
        for (const auto& order : kOrders) {
          EXPECT_EQ(model_coverage(ctx, all[n], order), want)
              << "triangle " << n << ", rule " << name(rule) << ", S=" << S;
        }
      }
    }
  }
  EXPECT_GT(on_edges, 100) << "the test triangles must put many pixel centres on edges";
}

// Coverage counts of the star, and the owners of its centre and spokes, pinned by name.
TEST(TieRule, SharedVertexAndSpokeOwners) {
  const std::vector<Labelled> tris = star();
  struct Pin {
    int x, y;
    const char* what;
  };
  const std::array<Pin, 4> pins{{{20, 20, "shared vertex"},
                                 {23, 20, "horizontal spoke c-r0"},
                                 {20, 23, "vertical spoke c-r2"},
                                 {23, 23, "diagonal spoke c-r1"}}};
  // Owner of each pin per fill rule (hand-derived; docs/setup.md, "Tie rules").
  const std::array<std::array<int, 4>, 3> owner{{{0, 0, 1, 0},    // top_left: left + bottom
                                                 {7, 7, 1, 0},    // top_left_yup: left + top
                                                 {4, 7, 2, 1}}};  // bottom_right: right + top
  for (int S : {1, 8, 16}) {
    for (std::size_t r = 0; r < kAllRules.size(); ++r) {
      const TieRule rule = kAllRules[r];
      const Ctx ctx = make_ctx(S, rule, Rect{0, 0, kArea, kArea});
      std::array<std::set<std::pair<int, int>>, 8> cov;
      for (int k = 0; k < 8; ++k)
        cov[k] = model_coverage(ctx, tris[k], kOrders[0]);
      for (std::size_t p = 0; p < pins.size(); ++p) {
        std::vector<int> who;
        for (int k = 0; k < 8; ++k) {
          if (cov[k].count({pins[p].x, pins[p].y})) who.push_back(k);
        }
        SCOPED_TRACE(std::string(pins[p].what) + ", rule " + name(rule) +
                     ", S=" + std::to_string(S));
        if (rule == TieRule::AllInclusive) {
          EXPECT_EQ(who.size(), p == 0 ? 8u : 2u);
        } else if (rule == TieRule::AllExclusive) {
          EXPECT_TRUE(who.empty());
        } else {
          EXPECT_EQ(who, std::vector<int>{owner[r][p]});
        }
      }
      // Fill rules: the star's interior (the square [14.5, 26.5]^2 with half-open sides chosen
      // by the rule) is covered exactly once.
      if (r < 3) {
        std::map<std::pair<int, int>, int> count;
        for (const auto& c : cov) {
          for (const auto& px : c)
            ++count[px];
        }
        for (const auto& [px, n] : count)
          EXPECT_EQ(n, 1) << px.first << "," << px.second;
        EXPECT_EQ(count.size(), 12u * 12u);
      }
    }
  }
}

// A fan whose centre and rim vertices are all pixel centres, with rim offsets of even pixel
// counts, so every spoke passes through further pixel centres; checked with the mesh oracle.
// (S >= 1: pixel-centre vertices are not on the S = 0 vertex grid.)
TEST(TieRule, FanOfEdgesThroughPixelCentres) {
  std::mt19937_64 rng(test_seed(4242));
  for (int S : {1, 4, 8, 16}) {
    Mesh m;
    m.grid_bits = 1;  // half pixels
    const int c = 2 * 64 + 1;
    m.v.push_back({c, c});
    const int K = 72;
    for (int k = 0; k < K; ++k) {
      // A rim point on the square of half-size 40 px, stepping around it counter-clockwise.
      const int s = 2 * 40, per = K / 4, q = k / per, i = k % per;
      const int t = -s + (2 * s * i) / per;
      int dx = 0, dy = 0;
      switch (q) {
        case 0:
          dx = s, dy = t;
          break;
        case 1:
          dx = -t, dy = s;
          break;
        case 2:
          dx = -s, dy = -t;
          break;
        default:
          dx = t, dy = -s;
          break;
      }
      m.v.push_back({c + (dx & ~3), c + (dy & ~3)});  // offsets of whole even pixel counts
    }
    for (int k = 0; k < K; ++k) {
      m.tris.push_back({0, 1 + k, 1 + (k + 1) % K});
      m.outline.push_back(1 + k);
    }
    for (TieRule rule : kAllRules) {
      SCOPED_TRACE(std::string("rule ") + name(rule) + ", S=" + std::to_string(S));
      const Ctx ctx = make_ctx(S, rule, Rect{0, 0, 128, 128}, {32, 8});
      const Coverage cov = rasterize_mesh(ctx, m, &rng);
      const WatertightCounts n = check_mesh_coverage(ctx, m, cov);
      EXPECT_EQ(n.errors, 0);
      EXPECT_GT(n.shared, 200) << "many samples should lie on spokes";
    }
  }
}

}  // namespace
}  // namespace fxr::test
