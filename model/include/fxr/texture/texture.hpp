// fxr/texture/texture.hpp — the texture unit: RGBA8 textures with a box-filtered mip pyramid in
// one block of memory, wrap modes, nearest / bilinear / trilinear filtering of 2x2 quads with the
// level of detail from the quad's derivatives, and cube-map face selection. The fixed-function
// parts (addressing, wrap, LOD, weights, blends) are integer only; only the cube-map front end
// (face selection and the projection sc/|ma|, as in a shader) is FP32. Every format and
// rounding is written out in docs/texture.md.
//
// Spec: Vulkan 1.3, chapter "Image Operations" (textures): §"Scale Factor Operation, Level-of-
// Detail Operation and Image Level(s) Selection" (λ from ρmax, nearest-mip level
// d = ceil(λ + 1/2) − 1, linear-mip d_lo = floor(λ), δ = frac(λ)), §"Wrapping Operation"
// (repeat, clamp-to-edge, mirrored repeat on integer texel coordinates), §"Texel Filtering"
// (i0 = floor(u − 1/2), α = frac(u − 1/2); weights quantized to subTexelPrecisionBits, LOD to
// mipmapPrecisionBits), §"Cube Map Face Selection" (the major-axis table).
//
// Coordinates. Texture coordinates (s, t) arrive from the interpolators as signed fixed point
// s15.CF (int32, CF = TexturePrecision::coord_frac_bits, normally PrecisionConfig::
// attr_frac_bits) in normalized units: 1.0 = one repeat of the texture. Texel row 0 is t = 0,
// the BOTTOM row of an image file (as the framebuffer: row 0 at the bottom; files are flipped on
// loading), so an image appears upright on a quad whose t grows upward.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fxr/common/fields.hpp"
#include "fxr/common/precision.hpp"  // TexturePrecision

namespace fxr {

enum class Wrap : std::uint8_t { Repeat, ClampToEdge, MirroredRepeat };
enum class Filter : std::uint8_t { Nearest, Linear };
enum class MipFilter : std::uint8_t { None, Nearest, Linear };

// Names as in scene JSON: "repeat", "clamp_to_edge", "mirrored_repeat"; "nearest", "linear";
// "none", "nearest", "linear". parse() returns false for an unknown name.
const char* name(Wrap);
const char* name(Filter);
const char* name(MipFilter);
bool parse(const std::string&, Wrap&);
bool parse(const std::string&, Filter&);
bool parse(const std::string&, MipFilter&);
// The accepted names joined with ", " (for error messages).
std::string wrap_names();
std::string filter_names();
std::string mip_filter_names();

using Texel = std::array<std::uint8_t, 4>;  // RGBA8, straight (not premultiplied) alpha

// One level of the pyramid: its size and where its texels start in Texture::texels().
struct MipLevel {
  int width = 0, height = 0;
  std::size_t offset = 0;  // index of texel (0, 0) of this level in the one block
};

inline constexpr int kMaxTextureSizeLog2 = 15;  // width, height <= 32768
// Texels of one image file (level 0), checked from the file's header before its pixels are
// read: 8192 x 8192, or any other shape of as many texels (docs/cli.md, "Input limits").
inline constexpr std::uint64_t kMaxTextureTexels = std::uint64_t(1) << 26;
inline constexpr int kMaxMipLevels = kMaxTextureSizeLog2 + 1;

// An RGBA8 texture with all its mip levels in one contiguous block: level 0 first, then level 1,
// ..., each row-major with row 0 = t = 0 (bottom). Level k+1 is the 2x2 box filter of level k
// (sizes halve, at least 1; where one dimension is already 1 the box is 2x1 or 1x2), each
// channel rounded half up: (a + b + c + d + 2) >> 2, resp. (a + b + 1) >> 1. A mipmapped texture
// needs power-of-two width and height (else the constructor throws naming the texture); a
// texture without mipmaps may have any size from 1 to 32768.
class Texture {
 public:
  Texture() = default;

  // From raw level-0 texels (row-major, row 0 = bottom, width*height of them). `name` is used in
  // error messages (a file name or a description). Throws std::runtime_error naming it.
  static Texture from_rgba8(int width, int height, std::vector<Texel> level0, bool mipmaps,
                            const std::string& name = "raw texture");

  // From an image file through OpenImageIO (PNG, JPEG, EXR, ... whatever OIIO reads). 1 channel
  // = gray (g, g, g, 255), 2 = gray + alpha (g, g, g, a), 3 = RGB (r, g, b, 255), 4 = RGBA; more
  // channels are refused. 8-bit files are taken exactly; other formats (16-bit, half, float)
  // are read as float and converted by clamp(v, 0, 1) * 255 rounded half to even (NaN -> 0);
  // no colour-space conversion. Errors (missing, unreadable, channel count, size) throw
  // std::runtime_error whose message starts with "texture 'PATH': ".
  static Texture from_file(const std::string& path, bool mipmaps);

  // size x size checkerboard of cells x cells squares: texel (x, y) is `a` where
  // floor(x*cells/size) + floor(y*cells/size) is even, else `b`. Cell (0, 0) is `a`.
  static Texture checkerboard(int size, int cells, Texel a, Texel b, bool mipmaps);
  // size x size grid of cells x cells cells (cells must divide size): texel (x, y) is `line`
  // where x mod (size/cells) < line_width or y mod (size/cells) < line_width, else `bg` (a
  // line along the left and bottom edge of every cell, so the grid tiles seamlessly).
  static Texture grid(int size, int cells, int line_width, Texel bg, Texel line, bool mipmaps);

  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  int num_levels() const { return int(levels_.size()); }
  const MipLevel& level(int k) const { return levels_[std::size_t(k)]; }
  const std::vector<MipLevel>& levels() const { return levels_; }
  // The one block: every level's texels, level 0 first.
  const std::vector<Texel>& texels() const { return texels_; }
  const Texel& texel(int level, int x, int y) const {
    const MipLevel& l = levels_[std::size_t(level)];
    return texels_[l.offset + std::size_t(y) * std::size_t(l.width) + std::size_t(x)];
  }
  const std::string& name() const { return name_; }
  bool empty() const { return levels_.empty(); }
  // Whether sample_quad() takes its bilinear footprints in vector lanes (the CPU has AVX-512 F
  // and DQ, FXR_SCALAR is not set, every level's size a power of two: docs/texture.md, "The
  // filter in vector lanes"); decided when the texture is built. The same texels either way.
  bool vector_lanes() const { return lanes_; }

 private:
  std::vector<MipLevel> levels_;
  std::vector<Texel> texels_;
  std::string name_;
  bool lanes_ = false;
};

// Where the texture unit reports the texels it reads, for the timing model's memory trace (only
// when it is recording; docs/timing.md, "The work trace"): one call per texel, in the order the
// filter reads them (nearest 1; bilinear 4: (i0, j0), (i1, j0), (i0, j1), (i1, j1); trilinear the
// finer level's, then the coarser's), with the texture (a cube map's face), the level and the
// coordinates after wrapping (a seamless cube level whose footprint covers a cube corner reads
// 3: sample_cube_quad). Exactly as many calls as TextureStats::texel_fetches counts.
class TexelSink {
 public:
  virtual void texel(const Texture& tex, int level, int x, int y) = 0;
  // A 2D texture's bilinear footprint: the four texels (x0, y0), (x1, y0), (x0, y1), (x1, y1), in
  // that order; the same as four texel() calls (a sink may take them in one).
  virtual void footprint(const Texture& tex, int level, int x0, int x1, int y0, int y1) {
    texel(tex, level, x0, y0);
    texel(tex, level, x1, y0);
    texel(tex, level, x0, y1);
    texel(tex, level, x1, y1);
  }

 protected:
  ~TexelSink() = default;
};

struct SamplerConfig {
  Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
  Filter mag = Filter::Linear;        // used when λ <= 0
  Filter min = Filter::Linear;        // used when λ > 0 (within the selected level(s))
  MipFilter mip = MipFilter::Linear;  // None: level 0 only; Nearest; Linear (trilinear)
  TexturePrecision precision;
  // Cube maps only (2D textures ignore it): Vulkan's cube map edge handling for bilinear
  // footprints (sample_cube_quad). False: each face is clamped to its edge, as OpenGL without
  // GL_TEXTURE_CUBE_MAP_SEAMLESS and Vulkan with VK_SAMPLER_CREATE_NON_SEAMLESS_CUBE_MAP_BIT_EXT.
  bool seamless = false;
};

// Counters of the texture unit (operator+= adds them up the hierarchy).
struct TextureStats {
  std::uint64_t quads = 0;          // sample_quad calls with a non-empty live mask
  std::uint64_t samples = 0;        // filtered results produced (live pixels + single samples)
  std::uint64_t texel_fetches = 0;  // texels read (1 per nearest, 4 per bilinear, per level)
  std::uint64_t magnified = 0;      // samples with λ <= 0
  std::uint64_t minified = 0;       // samples with λ > 0
  std::uint64_t trilinear = 0;      // samples that blended two levels
  std::array<std::uint64_t, kMaxMipLevels> level_samples{};  // per level: samples reading it
  std::array<std::uint64_t, 6> cube_faces{};                 // cube samples per face
  TextureStats& operator+=(const TextureStats& o);
};
inline constexpr CounterField<TextureStats> kTextureStatsFields[] = {
    {"quads", &TextureStats::quads, "quads", "sample_quad calls with a non-empty live mask"},
    {"samples", &TextureStats::samples, "samples",
     "filtered results produced (live pixels and single samples)"},
    {"texel_fetches", &TextureStats::texel_fetches, "texels",
     "texels read (1 per nearest, 4 per bilinear, per level)"},
    {"magnified", &TextureStats::magnified, "samples", "samples with lambda <= 0"},
    {"minified", &TextureStats::minified, "samples", "samples with lambda > 0"},
    {"trilinear", &TextureStats::trilinear, "samples", "samples that blended two levels"},
};
constexpr std::span<const CounterField<TextureStats>> stat_fields(const TextureStats*) {
  return kTextureStatsFields;
}
// Besides the counters: the histograms level_samples (samples per level, written up to the last
// level read) and cube_faces (written when a cube map was sampled).
static_assert(table_complete(kTextureStatsFields, sizeof(TextureStats::level_samples) +
                                                      sizeof(TextureStats::cube_faces)),
              "TextureStats: a member is missing from its field table");

// λ for "no derivative" (all four coordinates equal): below any real LOD; selects
// magnification.
inline constexpr std::int32_t kLodMinusInfinity = -(std::int32_t(1) << 30);

// floor(log2(q) * 2^frac_bits) for q >= 1, by the leading-one position and `frac_bits`
// squaring steps of the 63-bit normalized mantissa (truncating each square). Exact (equal to
// the mathematical floor) unless log2(q) * 2^frac_bits lies within 2^(frac_bits - 58) above an
// integer, where it may be one less; exact for every power of two. frac_bits 0..24 (else
// std::invalid_argument). q = 0 returns kLodMinusInfinity.
std::int32_t log2_fixed(unsigned __int128 q, int frac_bits);

// λ with lod_frac_bits fraction bits from the derivatives of the level-0 texel coordinates
// (u = s * width, v = t * height), each given in units of 2^-coord_frac_bits texels:
// λ = log2(ρmax), ρmax = max(|(du/dx, dv/dx)|, |(du/dy, dv/dy)|) (Euclidean lengths, as the
// Vulkan spec's ρx, ρy), computed as log2_fixed(max squared length, LF + 1) / 2 − CF·2^LF,
// rounded down. Error: result = floor(λ·2^LF) exactly, or one less where λ·2^LF lies within
// 2^-40 above an integer. kLodMinusInfinity when both derivatives are zero.
std::int32_t lod_from_derivatives(std::int64_t dudx, std::int64_t dvdx, std::int64_t dudy,
                                  std::int64_t dvdy, const TexturePrecision& p);

// The quad's λ from its four coordinates (raster Quad mask order: pixel 0 = (x, y), 1 = (x+1,
// y), 2 = (x, y+1), 3 = (x+1, y+1)): coarse derivatives d/dx = p1 − p0, d/dy = p2 − p0, scaled
// by the level-0 width and height. All four coordinates must be the attribute evaluated at the
// pixel centre whether or not the pixel is covered (helper pixels).
std::int32_t quad_lod(const Texture& tex, const TexturePrecision& p,
                      const std::array<std::int32_t, 4>& s, const std::array<std::int32_t, 4>& t);
// λ as the samplers' level plan reads it, which is only whether λ <= 0 where λ is not
// positive: quad_lod() where it is positive; where it is not, quad_lod() or 0 — 0 without the
// logarithm where the quad is certainly magnified (ρmax < 1, ρmax² below 2^(2 CF)).
std::int32_t quad_plan_lod(const Texture& tex, const TexturePrecision& p,
                           const std::array<std::int32_t, 4>& s,
                           const std::array<std::int32_t, 4>& t);

// Filter the four pixels of a quad: λ from quad_lod, then per live pixel (bit i of live_mask)
// mag/min choice, level selection, nearest or bilinear per level, trilinear blend. Dead pixels'
// outputs are set to {0, 0, 0, 0} and fetch nothing. `sink` (optional) is told every texel read.
void sample_quad(const Texture& tex, const SamplerConfig& cfg, const std::array<std::int32_t, 4>& s,
                 const std::array<std::int32_t, 4>& t, std::uint8_t live_mask,
                 std::array<Texel, 4>& rgba_out, TextureStats& stats, TexelSink* sink = nullptr);

// One sample with an explicit λ (lod_frac_bits fraction bits; kLodMinusInfinity or any value
// <= 0 magnifies): for the vertex stage (displacement), shadow maps and tests.
Texel sample_lod(const Texture& tex, const SamplerConfig& cfg, std::int32_t s, std::int32_t t,
                 std::int32_t lod, TextureStats& stats, TexelSink* sink = nullptr);

// sample_lod() of k coordinate sets of one quad at one λ: for each live pixel p in order (bit p
// of live_mask) and each set j in order, out[j][p] = sample_lod(tex, cfg, s[j][p], t[j][p], lod,
// stats, sink) — the same texels, counts and sink calls in that order, the level plan formed
// once. Without a sink, set by set in vector lanes where sample_quad() takes them (the same
// texels and counts; only the sink's order would differ). Dead pixels' outputs are {0, 0, 0, 0}.
void sample_lod_sets(const Texture& tex, const SamplerConfig& cfg,
                     const std::array<std::int32_t, 4>* s, const std::array<std::int32_t, 4>* t,
                     int k, std::int32_t lod, std::uint8_t live_mask, std::array<Texel, 4>* out,
                     TextureStats& stats, TexelSink* sink = nullptr);

// ---- cube maps ----

// Face order = Vulkan layer order: +X, −X, +Y, −Y, +Z, −Z.
enum class CubeFace : std::uint8_t { PosX, NegX, PosY, NegY, PosZ, NegZ };
const char* name(CubeFace);  // "+x", "-x", "+y", "-y", "+z", "-z"

// Six faces, each a square texture of the same size (with or without mipmaps, all alike). Face
// images are in the orientation of the Vulkan (= OpenGL / RenderMan) table: the image's top row
// is tc = −1 and its left column sc = −1; e.g. on +Z image-right = +x, image-up = +y (see
// docs/texture.md, "Cube maps").
struct CubeMap {
  std::array<Texture, 6> faces;
  std::string name;  // the source (a file, or a description) for messages and the work trace

  // Six image files in face order +X, −X, +Y, −Y, +Z, −Z.
  static CubeMap from_files(const std::array<std::string, 6>& paths, bool mipmaps);
  // One horizontal-cross image, 4 faces wide and 3 high (width = 4 * height / 3, faces square):
  //            [+Y]
  //      [−X]  [+Z]  [+X]  [−Z]
  //            [−Y]
  // Row 1 (the middle band) holds −X, +Z, +X, −Z from left to right; +Y is above +Z, −Y below.
  static CubeMap from_cross_file(const std::string& path, bool mipmaps);
  // The same from raw level-0 texels of a cross image (row 0 = bottom, as Texture).
  static CubeMap from_cross_rgba8(int width, int height, const std::vector<Texel>& texels,
                                  bool mipmaps, const std::string& name = "raw cross image");
  // Six raw faces (each size x size, row 0 = bottom).
  static CubeMap from_faces(std::array<Texture, 6> faces, const std::string& name = "cube map");
};

// Face and face coordinates of a direction: the major axis is the component of largest
// magnitude, ties resolved z first, then y, then x (|rz| >= |rx|, |ry| -> z; else |ry| >= |rx|
// -> y; else x; as AMD's cube-id instruction); its sign picks the face (+0.0 counts as
// positive). Then sc, tc from the Vulkan table, s = sc/|ma|·½ + ½, t_table = tc/|ma|·½ + ½ in
// FP32, and the texel row measured from the bottom t = 1 − t_table (see Texture: row 0 =
// bottom), each converted to s15.CF by round half to even of v·2^CF. A zero or non-finite
// direction gives +Z and s = t = ½.
struct CubeCoord {
  CubeFace face = CubeFace::PosZ;
  std::int32_t s = 0, t = 0;  // s15.CF, in [0, 2^CF] from cube_face_coords
  bool valid = true;          // cube_project: false when the face's axis component is zero or
                              // of the wrong sign (the direction points away from that face)
};
CubeCoord cube_face_coords(float rx, float ry, float rz, const TexturePrecision& p);
// The (s, t) of a direction projected on a given face's plane (for derivatives across a face
// edge): the same formula with the face forced, sc/|ma| and tc/|ma| clamped to
// ±2^min(14, 31 - CF) so that (s, t) fit s15.CF's int32 at every CF. A zero or wrong-sign axis
// component gives valid = false, s = t = ½.
CubeCoord cube_project(CubeFace face, float rx, float ry, float rz, const TexturePrecision& p);

// A quad of cube-map samples from four FP32 directions (mask order as sample_quad). Each live
// pixel samples its own face: λ comes from the four directions projected on the face of the
// lowest live pixel (quad_lod on those coordinates); where one of pixels 0, 1, 2 points away
// from that face, λ is the coarsest level (num_levels − 1). cfg.wrap_* are ignored (Vulkan:
// cube maps ignore the sampler's address modes). Within a level, nearest filtering clamps to
// the face's edge; bilinear clamps too unless cfg.seamless, when a footprint that crosses an
// edge takes its texels from the neighbouring face (cube_edge_texel) and, beyond a corner, the
// average of the three texels that meet there (cube_corner_texels) — Vulkan 1.3 §"Cube Map Edge
// Handling". `sink` (optional) is told every texel read, with its face's Texture (one of
// cube.faces): 4 per bilinear level, 3 where the footprint covers a cube corner (the fourth tap
// is the average of the other three, not read).
void sample_cube_quad(const CubeMap& cube, const SamplerConfig& cfg,
                      const std::array<std::array<float, 3>, 4>& dir, std::uint8_t live_mask,
                      std::array<Texel, 4>& rgba_out, TextureStats& stats,
                      TexelSink* sink = nullptr);

// One cube sample on the face and at the (s, t) of `c` with an explicit λ (as sample_lod; for
// shadow and environment look-ups with their own λ, and tests), filtered as sample_cube_quad.
Texel sample_cube_lod(const CubeMap& cube, const SamplerConfig& cfg, const CubeCoord& c,
                      std::int32_t lod, TextureStats& stats, TexelSink* sink = nullptr);

// A texel of a cube face at some level: the face and (x, y), row 0 = bottom.
struct CubeTexel {
  CubeFace face = CubeFace::PosZ;
  int x = 0, y = 0;
};
// Seamless filtering's edge rule on an n x n level: the texel (i, j) of face f that lies one
// texel beyond exactly one of its edges (i = −1 or n with 0 <= j < n, or j = −1 or n with
// 0 <= i < n) is the neighbouring face's texel that touches the same stretch of that edge.
// Integer only (docs/texture.md, "Seamless filtering"); std::invalid_argument otherwise.
CubeTexel cube_edge_texel(CubeFace f, int n, int i, int j);
// Beyond a corner (i = −1 or n and j = −1 or n): the three texels meeting at that cube corner,
// face f's own corner texel first, then the neighbours across its column and its row edge.
std::array<CubeTexel, 3> cube_corner_texels(CubeFace f, int n, int i, int j);

}  // namespace fxr
