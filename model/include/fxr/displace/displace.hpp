// fxr/displace/displace.hpp — displacement mapping in the FP32/double vertex stage
// (docs/displacement.md): the mesh is subdivided `level` times (each triangle into four by its
// edge midpoints; a midpoint is made once per shared edge, so a watertight mesh stays
// watertight), normals, uvs and colours are interpolated at the new vertices, every vertex is
// moved along its unit normal by scale * height(uv), and the normals are recomputed from the
// displaced faces (area-weighted).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "fxr/common/fields.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {

// A height image as a float grid (row 0 at v = 0), sampled bilinearly in double: texel (i, j)
// has its centre at uv ((i + 0.5) / width, (j + 0.5) / height); out-of-range coordinates wrap
// (repeat) or clamp to the edge; the blend is two lerps x + w (y - x) along u, one along v
// (exact for a constant map).
struct HeightMap {
  enum class Wrap : std::uint8_t { Repeat, Clamp };
  int width = 0, height = 0;
  std::vector<float> texels;  // width * height, row-major
  Wrap wrap = Wrap::Repeat;

  float at(int i, int j) const { return texels[std::size_t(j) * width + i]; }
  double sample(const glm::dvec2& uv) const;  // bilinear; throws ConfigError when empty
  static HeightMap constant(float h);         // 1 x 1
};

struct DisplaceStats {
  std::uint64_t vertices_in = 0, vertices_out = 0;
  std::uint64_t triangles_in = 0, triangles_out = 0;
  std::uint64_t height_samples = 0;
  DisplaceStats& operator+=(const DisplaceStats& o) { return add_counters(*this, o); }
};
inline constexpr CounterField<DisplaceStats> kDisplaceStatsFields[] = {
    {"vertices_in", &DisplaceStats::vertices_in, "vertices", "mesh vertices before subdivision"},
    {"vertices_out", &DisplaceStats::vertices_out, "vertices",
     "vertices after subdivision, displaced"},
    {"triangles_in", &DisplaceStats::triangles_in, "triangles",
     "mesh triangles before subdivision"},
    {"triangles_out", &DisplaceStats::triangles_out, "triangles", "triangles after subdivision"},
    {"height_samples", &DisplaceStats::height_samples, "samples",
     "height-map samples (one per displaced vertex)"},
};
constexpr std::span<const CounterField<DisplaceStats>> stat_fields(const DisplaceStats*) {
  return kDisplaceStatsFields;
}
static_assert(table_complete(kDisplaceStatsFields),
              "DisplaceStats: a member is missing from its field table");

inline constexpr int kMaxDisplaceLevel = 8;

// Midpoint subdivision, `level` times (0..kMaxDisplaceLevel): per level V' = V + E, F' = 4F.
// Normals, uvs and colours present in the mesh are interpolated (normals renormalized).
Mesh subdivide(const Mesh& mesh, int level);

// Area-weighted vertex normals of the mesh's triangles (unit length; a vertex with no
// non-degenerate face gets (0, 0, 1)).
std::vector<glm::dvec3> vertex_normals(const Mesh& mesh);

// Subdivide, displace along the normal by scale * height.sample(uv), recompute normals.
// The mesh needs per-vertex uvs (Mesh::uvs); without normals, vertex_normals() are used for the
// direction. Throws ConfigError for a mesh without uvs, a bad level or an empty height map.
Mesh displace(const Mesh& mesh, const HeightMap& height, int level, double scale,
              DisplaceStats* stats = nullptr);

// The same with the height read through the texture unit (bit-accurate fixed-function
// addressing and filtering, as a vertex-stage texture fetch): uv is quantized to s15.CF
// (CF = sampler.precision.coord_frac_bits, round to nearest even; |uv| < 2^15 or ConfigError),
// sampled by sample_lod at λ = kLodMinusInfinity (level 0, the magnification filter and the
// sampler's wrap modes), and height = texel[channel] / 255 in double.
Mesh displace(const Mesh& mesh, const Texture& height, const SamplerConfig& sampler, int channel,
              int level, double scale, DisplaceStats* stats = nullptr,
              TextureStats* tex_stats = nullptr);

}  // namespace fxr
