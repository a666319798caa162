// The mip pyramid: layout of the one block, the box filter against a direct average, the
// procedural textures, and bad sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "common/seed.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {
namespace {

TEST(TexturePyramid, OneBlockLayout) {
  const Texture tex = Texture::from_rgba8(16, 4, std::vector<Texel>(64), true);
  ASSERT_EQ(tex.num_levels(), 5);
  const std::array<std::array<int, 2>, 5> sizes{{{16, 4}, {8, 2}, {4, 1}, {2, 1}, {1, 1}}};
  std::size_t off = 0;
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(tex.level(k).width, sizes[std::size_t(k)][0]);
    EXPECT_EQ(tex.level(k).height, sizes[std::size_t(k)][1]);
    EXPECT_EQ(tex.level(k).offset, off);
    off += std::size_t(sizes[std::size_t(k)][0] * sizes[std::size_t(k)][1]);
  }
  EXPECT_EQ(tex.texels().size(), off);  // 64 + 16 + 4 + 2 + 1
  const Texture flat = Texture::from_rgba8(5, 3, std::vector<Texel>(15), false);
  EXPECT_EQ(flat.num_levels(), 1);
  EXPECT_EQ(flat.texels().size(), 15u);
}

// Each level against the direct average of its 2x2 (or 2x1, 1x2) parent texels rounded half up,
// computed here as floor(mean + 1/2) in exact integers; and each level against the exact mean
// of the level-0 block it covers: |error| <= k/2 after k levels (each level's rounding adds at
// most 1/2, and averaging does not grow an error).
TEST(TexturePyramid, BoxFilterAgainstDirectAverage) {
  std::mt19937_64 rng(test::test_seed(0xB0Cull));
  for (auto [w, h] : std::array<std::array<int, 2>, 4>{{{64, 64}, {32, 4}, {1, 16}, {128, 1}}}) {
    std::vector<Texel> px(std::size_t(w) * std::size_t(h));
    for (auto& c : px)
      for (auto& v : c)
        v = std::uint8_t(rng());
    const Texture tex = Texture::from_rgba8(w, h, px, true);
    double max_dev = 0;
    for (int k = 1; k < tex.num_levels(); ++k) {
      const MipLevel& l = tex.level(k);
      const int bx = w / l.width, by = h / l.height;  // level-0 block size
      const int px_w = tex.level(k - 1).width, px_h = tex.level(k - 1).height;
      for (int y = 0; y < l.height; ++y)
        for (int x = 0; x < l.width; ++x)
          for (std::size_t c = 0; c < 4; ++c) {
            int sum = 0, n = 0;
            for (int j = 0; j < 2; ++j)
              for (int i = 0; i < 2; ++i) {
                const int xx = 2 * x + i, yy = 2 * y + j;
                if ((px_w == 1 && i) || (px_h == 1 && j)) continue;
                sum += tex.texel(k - 1, xx, yy)[c];
                ++n;
              }
            // floor(sum/n + 1/2) = floor((2 sum + n) / 2n)
            ASSERT_EQ(tex.texel(k, x, y)[c], (2 * sum + n) / (2 * n)) << k << " " << x << " " << y;
            long sum0 = 0;
            for (int j = 0; j < by; ++j)
              for (int i = 0; i < bx; ++i)
                sum0 += px[std::size_t(y * by + j) * std::size_t(w) + std::size_t(x * bx + i)][c];
            const double dev = double(tex.texel(k, x, y)[c]) - double(sum0) / (bx * by);
            ASSERT_LE(std::fabs(dev), 0.5 * k + 1e-9);
            max_dev = std::max(max_dev, std::fabs(dev));
          }
    }
    std::printf(
        "[figure] pyramid %dx%d (%d levels): max |level - exact mean of its level-0 "
        "block| = %.3f LSB\n",
        w, h, tex.num_levels(), max_dev);
  }
}

TEST(TexturePyramid, Procedural) {
  const Texel a{255, 0, 0, 255}, b{0, 0, 255, 255};
  const Texture cb = Texture::checkerboard(8, 4, a, b, true);
  EXPECT_EQ(cb.texel(0, 0, 0), a);
  EXPECT_EQ(cb.texel(0, 1, 1), a);
  EXPECT_EQ(cb.texel(0, 2, 0), b);
  EXPECT_EQ(cb.texel(0, 2, 2), a);
  EXPECT_EQ(cb.texel(0, 7, 0), b);
  EXPECT_EQ(cb.num_levels(), 4);
  EXPECT_EQ(cb.texel(1, 0, 0), a);  // one cell = 2x2 texels -> level 1 texel
  EXPECT_EQ(cb.texel(2, 0, 0), (Texel{128, 0, 128, 255}));  // (2·255 + 2)/4 = 128
  // Cells that do not divide the size: texel (x, y) is in cell (x·cells/size, y·cells/size), a
  // where the cell's coordinates sum to an even number.
  for (const auto [size, cells] : {std::array<int, 2>{10, 3}, {37, 5}, {64, 64}, {5, 1}}) {
    const Texture t = Texture::checkerboard(size, cells, a, b, false);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        ASSERT_EQ(t.texel(0, x, y), (x * cells / size + y * cells / size) % 2 == 0 ? a : b)
            << size << "/" << cells << " texel " << x << ", " << y;
  }
  const Texel bg{10, 10, 10, 255}, ln{200, 200, 200, 255};
  const Texture g = Texture::grid(16, 4, 1, bg, ln, false);
  EXPECT_EQ(g.texel(0, 0, 3), ln);
  EXPECT_EQ(g.texel(0, 4, 1), ln);
  EXPECT_EQ(g.texel(0, 1, 1), bg);
  EXPECT_EQ(g.texel(0, 5, 7), bg);
  EXPECT_EQ(g.texel(0, 15, 8), ln);
  EXPECT_THROW(Texture::grid(16, 5, 1, bg, ln, false), std::runtime_error);
  EXPECT_THROW(Texture::checkerboard(0, 1, a, b, false), std::runtime_error);
}

TEST(TexturePyramid, BadSizesNameTheTexture) {
  try {
    Texture::from_rgba8(6, 4, std::vector<Texel>(24), true, "wall.png");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("wall.png"), std::string::npos) << m;
    EXPECT_NE(m.find("power-of-two"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(Texture::from_rgba8(6, 4, std::vector<Texel>(24), false, "wall.png"));
  EXPECT_THROW(Texture::from_rgba8(4, 4, std::vector<Texel>(15), false), std::runtime_error);
  EXPECT_THROW(Texture::from_rgba8(65536, 1, std::vector<Texel>(65536), false), std::runtime_error);
}

}  // namespace
}  // namespace fxr
