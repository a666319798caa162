// fxr/vertex/vertex.hpp — the vertex stage in FP32 (as a shader core computes it, with GLM):
// model, view (the seed's lookAt frame) and projection matrices, per-vertex lighting for Gouraud
// shading and per-face lighting for flat shading. Produces clip-space triangles.
#pragma once

#include <cstdint>
#include <vector>

#include "fxr/common/fields.hpp"
#include "fxr/common/records.hpp"
#include "fxr/lighting/lighting.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr {

struct VertexStats {
  std::uint64_t vertices = 0, triangles = 0;
  LightingStats lighting;  // the vertex-lighting unit: per vertex (Gouraud) or face (flat)
  VertexStats& operator+=(const VertexStats& o) {
    lighting += o.lighting;
    return add_counters(*this, o);
  }
};
inline constexpr CounterField<VertexStats> kVertexStatsFields[] = {
    {"vertices", &VertexStats::vertices, "vertices",
     "vertices transformed (each mesh vertex once)"},
    {"triangles", &VertexStats::triangles, "triangles", "clip-space triangles assembled"},
};
constexpr std::span<const CounterField<VertexStats>> stat_fields(const VertexStats*) {
  return kVertexStatsFields;
}
// Besides the counters: `lighting`, which has its own table.
static_assert(table_complete(kVertexStatsFields, sizeof(LightingStats)),
              "VertexStats: a member is missing from its field table");

// Transform every object of the scene; triangles are numbered in submission order.
// Gouraud objects carry colour RGBA in attributes 0..3; flat objects carry none (flat_rgba,
// lit once per triangle with the face normal and the first vertex's colour). With a light,
// c = k * (ambient + (1 - ambient) * max(N.L, 0)) * light colour, alpha = k.a
// (docs/vertex-clip.md, "Vertex stage"). Objects that call for the seed's illumination
// equation or a fragment program carry the attributes of attribute_layout()
// (fxr/scene/effects.hpp, docs/effects.md). Throws ConfigError for a malformed mesh.
std::vector<ClipTriangle> run_vertex_stage(const Scene& scene, VertexStats& stats);
// The same with the positions in double (precision.vertex_arithmetic = fp64): P * V * M and the
// object positions are not rounded to float, the clip-space position is a double product; the
// lighting and the attributes are the FP32 stage's.
std::vector<ClipTriangle64> run_vertex_stage64(const Scene& scene, VertexStats& stats);

}  // namespace fxr
