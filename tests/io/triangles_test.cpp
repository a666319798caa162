// The raw triangle list parser: both layouts, comments, blank lines, CRLF, number forms, the
// colour conversion (round(c * 255) half to even, values worked out by hand), ids in file order,
// and errors that name FILE:LINE and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "fxr/io/triangles.hpp"

namespace fxr {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string clip_error(const std::string& text) {
  return error_of([&] {
    std::istringstream in(text);
    parse_clip_triangles(in, "tris.txt");
  });
}

std::string window_error(const std::string& text) {
  return error_of([&] {
    std::istringstream in(text);
    parse_window_triangles(in, "win.txt");
  });
}

TEST(Triangles, ClipSpaceWithCommentsBlankLinesAndCrlf) {
  std::istringstream in(
      "# a comment line\n"
      "\n"
      "  -1 -1 0 1   1 -1 0 1   0 1 0.5 2   1 0.5 0   # trailing comment\r\n"
      "\t\r\n"
      "+0.25 -2.5e-1 1e0 1\t0 0 0 1\t0.1 0.2 0.3 4\t0.2 1 0.0019\n");
  const std::vector<ClipTriangle> t = parse_clip_triangles(in, "tris.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].id, 0u);
  EXPECT_EQ(t[1].id, 1u);
  EXPECT_EQ(t[0].num_attributes, 0);
  EXPECT_EQ(t[0].v[2].pos, (std::array<float, 4>{0, 1, 0.5f, 2}));
  EXPECT_EQ(t[1].v[0].pos, (std::array<float, 4>{0.25f, -0.25f, 1, 1}));
  EXPECT_EQ(t[1].v[2].pos, (std::array<float, 4>{0.1f, 0.2f, 0.3f, 4}));
  // Colours: 1 -> 255; 0.5 -> 127.5, a tie, -> 128 (even); 0 -> 0; 0.2 -> 51 (0.2 is just above
  // 1/5 in binary, 51.00000000000000x -> 51); 0.0019 -> 0.4845 -> 0.
  EXPECT_EQ(t[0].flat_rgba, (std::array<std::uint8_t, 4>{255, 128, 0, 255}));
  EXPECT_EQ(t[1].flat_rgba, (std::array<std::uint8_t, 4>{51, 255, 0, 255}));
}

TEST(Triangles, ColourRoundingNearHalfways) {
  // Values 1e-6 on either side of a half in 8-bit units (c * 255 = k + 1/2 exactly only for
  // c = 1/2 in [0, 1], since 255 is odd).
  std::istringstream in(
      "0 0 0 1 1 0 0 1 0 1 0 1  0.0019608 0.0019607 0.998041\n"
      "0 0 0 1 1 0 0 1 0 1 0 1  0.998038 0.6 0.4\n");
  const auto t = parse_clip_triangles(in, "c.txt");
  // 0.0019608 * 255 = 0.500004 -> 1; 0.0019607 * 255 = 0.4999785 -> 0;
  // 0.998041 * 255 = 254.500455 -> 255; 0.998038 * 255 = 254.49969 -> 254;
  // 0.6 * 255 = 153 (0.6 is just below 3/5: 152.99999999999999 -> 153); 0.4 * 255 = 102.
  EXPECT_EQ(t[0].flat_rgba, (std::array<std::uint8_t, 4>{1, 0, 255, 255}));
  EXPECT_EQ(t[1].flat_rgba, (std::array<std::uint8_t, 4>{254, 153, 102, 255}));
}

TEST(Triangles, ClipSpaceAcceptsNonFinitePositions) {
  std::istringstream in("nan 0 0 1  1 inf 0 1  0 1 -inf 1  0 0 0\n");
  const auto t = parse_clip_triangles(in, "n.txt");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(std::isnan(t[0].v[0].pos[0]));
  EXPECT_TRUE(std::isinf(t[0].v[1].pos[1]));
  EXPECT_TRUE(std::isinf(t[0].v[2].pos[2]) && t[0].v[2].pos[2] < 0);
}

TEST(Triangles, WindowSpace) {
  std::istringstream in("0.5 0.5 0   7.25 0.5 1   0.5 6 0.5   0 0 1\n# end\n");
  const auto t = parse_window_triangles(in, "w.txt");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].v[1].x, 7.25f);
  EXPECT_EQ(t[0].v[1].y, 0.5f);
  EXPECT_EQ(t[0].v[1].z, 1.0f);
  EXPECT_EQ(t[0].v[2].z, 0.5f);
  for (const auto& v : t[0].v)
    EXPECT_EQ(v.inv_w, 1.0f);
  EXPECT_EQ(t[0].flat_rgba, (std::array<std::uint8_t, 4>{0, 0, 255, 255}));
}

// Per-vertex colours: r g b after each vertex become colour attributes 0..3 (alpha 1), each the
// nearest FP32 of the decimal; the flat and per-vertex layouts mix freely, line by line.
TEST(Triangles, PerVertexColours) {
  std::istringstream in(
      "0 0 0 1  0.1 0.2 0.3   4 0 0 2  1 0 0.5   0 4 0 4  0 1 0.25\n"
      "0 0 0 1  1 0 0 1  0 1 0 1  1 1 1\n");
  const auto t = parse_clip_triangles(in, "c.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].num_attributes, 4);
  EXPECT_EQ(t[0].v[1].pos[3], 2.0f);
  EXPECT_EQ(t[0].v[2].pos[0], 0.0f);
  EXPECT_EQ(t[0].v[2].pos[1], 4.0f);
  EXPECT_EQ(t[0].v[0].attr[0], 0.1f);
  EXPECT_EQ(t[0].v[0].attr[1], 0.2f);
  EXPECT_EQ(t[0].v[0].attr[2], 0.3f);
  EXPECT_EQ(t[0].v[1].attr[2], 0.5f);
  EXPECT_EQ(t[0].v[2].attr[2], 0.25f);
  for (const auto& v : t[0].v)
    EXPECT_EQ(v.attr[3], 1.0f);
  EXPECT_EQ(t[1].num_attributes, 0);
  EXPECT_EQ(t[1].flat_rgba, (std::array<std::uint8_t, 4>{255, 255, 255, 255}));

  std::istringstream win("0.5 0.5 0 1 0 0   7.25 0.5 1 0 1 0   0.5 6 0.5 0 0 1\n");
  const auto w = parse_window_triangles(win, "w.txt");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].num_attributes, 4);
  EXPECT_EQ(w[0].v[1].x, 7.25f);
  EXPECT_EQ(w[0].v[1].z, 1.0f);
  EXPECT_EQ(w[0].v[2].z, 0.5f);
  EXPECT_EQ(w[0].v[0].attr[0], 1.0f);
  EXPECT_EQ(w[0].v[1].attr[1], 1.0f);
  EXPECT_EQ(w[0].v[2].attr[2], 1.0f);
  EXPECT_EQ(w[0].v[2].attr[0], 0.0f);
  for (const auto& v : w[0].v)
    EXPECT_EQ(v.inv_w, 1.0f);
}

TEST(Triangles, ErrorsNameFileLineAndField) {
  const std::string ok = "0 0 0 1  1 0 0 1  0 1 0 1  1 1 1\n";
  EXPECT_EQ(
      clip_error(ok + "\n0 0 0 1  1 0 0 1  0 1 0 1  1 1\n"),
      "tris.txt:3: expected 15 fields (x0 y0 z0 w0 x1 y1 z1 w1 x2 y2 z2 w2 r g b) or 21 (x0 y0 z0 "
      "w0 r0 g0 b0 x1 y1 z1 w1 r1 g1 b1 x2 y2 z2 w2 r2 g2 b2), found 14");
  EXPECT_EQ(clip_error(ok + "0 0 0 1  1 abc 0 1  0 1 0 1  1 1 1\n"),
            "tris.txt:2: field y1: 'abc' is not a number");
  EXPECT_EQ(clip_error("0 0 0 1  1 0 0 1  0 1 0 1  1 1.5 1\n"),
            "tris.txt:1: field g: colour 1.5 is outside [0, 1]");
  EXPECT_EQ(clip_error("0 0 0 1  1 0 0 1  0 1 0 1  1 1 nan\n"),
            "tris.txt:1: field b: colour nan is outside [0, 1]");
  EXPECT_EQ(clip_error("0 0 0 1  1 0 0 1  0 1 0 1e39  1 1 1\n"),
            "tris.txt:1: field w2: '1e39' is outside the float range");
  EXPECT_EQ(clip_error("0 0 0 1  1 0 0 1  0 1e999 0 1  1 1 1\n"),
            "tris.txt:1: field y2: '1e999' is out of the double range");
  EXPECT_EQ(clip_error("0 0 0 1  1 0 0 1  0 1 0 1,  1 1 1\n"),
            "tris.txt:1: field w2: '1,' is not a number");
  EXPECT_EQ(clip_error("0 0 0 1  1 0 0 1  0 1 0 1  1 1 --1\n"),
            "tris.txt:1: field b: '--1' is not a number");
  EXPECT_EQ(
      window_error("0 0 0  1 0 0  0 1 0  1 1 1 1\n"),
      "win.txt:1: expected 12 fields (x0 y0 z0 x1 y1 z1 x2 y2 z2 r g b) or 18 (x0 y0 z0 r0 g0 b0 "
      "x1 y1 z1 r1 g1 b1 x2 y2 z2 r2 g2 b2), found 13");
  // Per-vertex colours: the field named by vertex.
  EXPECT_EQ(clip_error("0 0 0 1 0 0 0  1 0 0 1 0 2 0  0 1 0 1 0 0 0\n"),
            "tris.txt:1: field g1: colour 2 is outside [0, 1]");
  EXPECT_EQ(window_error("0 0 0 0 0 0  1 0 0 0 0 0  0 1 0 0 0 -0.5\n"),
            "win.txt:1: field b2: colour -0.5 is outside [0, 1]");
  EXPECT_EQ(window_error("0 0 0 0 0 0  1 0 2 0 0 0  0 1 0 0 0 0\n"),
            "win.txt:1: field z1: window depth 2 is outside [0, 1]");
  EXPECT_EQ(window_error("0 0 0  1 0 1.25  0 1 0  1 1 1\n"),
            "win.txt:1: field z1: window depth 1.25 is outside [0, 1]");
  EXPECT_EQ(window_error("0 0 0  1 0 0  nan 1 0  1 1 1\n"),
            "win.txt:1: field x2: 'nan' is not finite (window space)");
  EXPECT_EQ(window_error("0 0 0  1 0 0  0 inf 0  1 1 1\n"),
            "win.txt:1: field y2: 'inf' is not finite (window space)");
  // ConfigError::path() is FILE:LINE.
  try {
    std::istringstream in("\n\n\n1 2\n");
    parse_window_triangles(in, "p.txt");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "p.txt:4");
  }
}

TEST(Triangles, LoadFromFile) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("fxr-tris-" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream(p) << "# two triangles\n0 0 0  4 0 0  0 4 0  1 0 0\n0 0 1  4 4 1  0 4 1  0 1 0\n";
  }
  const auto t = load_window_triangles(p.string());
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].id, 1u);
  EXPECT_EQ(t[1].v[1].x, 4.0f);
  EXPECT_EQ(t[1].flat_rgba, (std::array<std::uint8_t, 4>{0, 255, 0, 255}));
  // The same file read as clip space has the wrong field count, named with its path and line.
  const std::string msg = error_of([&] { load_clip_triangles(p.string()); });
  EXPECT_EQ(msg.rfind(p.string() + ":2: expected 15 fields", 0), 0u) << msg;
  std::filesystem::remove(p);
  const std::string missing = error_of([&] { load_clip_triangles(p.string()); });
  EXPECT_EQ(missing.rfind(p.string() + ": cannot open", 0), 0u) << missing;
}

}  // namespace
}  // namespace fxr
