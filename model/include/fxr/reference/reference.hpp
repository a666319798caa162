// fxr/reference/reference.hpp — the float64 reference renderer: the scene rendered in double
// precision by code that shares nothing with the fixed-point model but the Scene record and the
// scene's matrices. It is the "exact" image the model's error is measured against
// (fxr/reference/compare.hpp; definitions in docs/reference.md).
//
// What it computes, per object and triangle in submission order:
//   clip = P * V * M * p in double (V = view_matrix, P = projection_matrix of scene.hpp);
//   lighting c = k * (ambient + (1 - ambient) * max(N.L, 0)) * light colour, alpha = k.a,
//   L = -normalize(light.direction), N = normalize(inverse-transpose(M) * normal), per vertex for
//   Gouraud objects and once per triangle (face normal) for flat ones; no light: c = k;
//   homogeneous clipping against the near and far planes and w > 0 only (Vulkan `vertexpostproc`
//   clip volume; x and y need no clipping in double);
//   the viewport transform of scene.viewport_convention, scene.clip_depth and the depth range;
//   coverage of each pixel centre by double edge functions, samples exactly on an edge owned as
//   scene.precision.tie_rule says (Vulkan `primsrast` / D3D11 3.4.2.1 for top_left);
//   cull mode, scissor, the depth test on the exact window z (affine in screen space), and
//   perspective-correct colour (attributes / w interpolated affinely, divided by 1 / w).
// Objects on the effects path (a `lights` array, a material, Phong, textures, bump / normal /
// environment maps, skybox; docs/effects.md) are shaded in double by reference_effects.cpp:
// the seed's illumination equation per vertex (Gouraud), per face at the centroid (flat) or per
// fragment (Phong), 2D texture filtering with the LOD from the exact uv derivatives, bump and
// normal maps, cube maps; shadows as exact ray casts towards each shadow-casting light.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "fxr/common/fields.hpp"
#include "fxr/common/limits.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr {

// The two matrices the reference uses (the model matrix is per object).
struct ReferenceMatrices {
  glm::dmat4 view{1.0};
  glm::dmat4 projection{1.0};
};

struct ReferenceStats {
  std::uint64_t triangles_in = 0, rejected_nonfinite = 0, clipped = 0, culled_volume = 0;
  std::uint64_t zero_area = 0, culled_face = 0, triangles_drawn = 0, fragments = 0;
  std::uint64_t depth_passed = 0;
};
inline constexpr CounterField<ReferenceStats> kReferenceStatsFields[] = {
    {"triangles_in", &ReferenceStats::triangles_in, "triangles", "mesh triangles submitted"},
    {"rejected_nonfinite", &ReferenceStats::rejected_nonfinite, "triangles",
     "a clip-space coordinate was NaN or infinite"},
    {"clipped", &ReferenceStats::clipped, "triangles", "crossed the near, far or w plane"},
    {"culled_volume", &ReferenceStats::culled_volume, "triangles", "nothing left after clipping"},
    {"zero_area", &ReferenceStats::zero_area, "triangles", "window-space area exactly zero"},
    {"culled_face", &ReferenceStats::culled_face, "triangles", "dropped by the cull mode"},
    {"triangles_drawn", &ReferenceStats::triangles_drawn, "triangles",
     "window triangles rasterized (each triangle of a clipped fan)"},
    {"fragments", &ReferenceStats::fragments, "samples",
     "covered pixel centres inside viewport and scissor"},
    {"depth_passed", &ReferenceStats::depth_passed, "samples", "passed the depth test"},
};
constexpr std::span<const CounterField<ReferenceStats>> stat_fields(const ReferenceStats*) {
  return kReferenceStatsFields;
}
static_assert(table_complete(kReferenceStatsFields),
              "ReferenceStats: a member is missing from its field table");

// All per-pixel arrays have width*height entries, row-major, row 0 = the bottom row (GL window
// coordinates), index y*width + x.
struct ReferenceImage {
  int width = 0, height = 0;
  std::vector<std::array<double, 4>> rgba;  // colour in [0, 1]; the clear colour if unwritten
  std::vector<double> depth;      // the depth buffer: window depth, clear depth if never written
  std::vector<double> eye_depth;  // -z_eye of the fragment that last wrote the colour; NaN if none
  std::vector<std::uint32_t> fragments;  // fragments generated per pixel (before the depth test)
  std::vector<std::uint8_t> written;     // 1 where some fragment passed the depth test
  ReferenceMatrices matrices;            // what the image was rendered with
  ReferenceStats stats;
  std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
};

// The figure the configuration checks count a pixel with (fxr/common/limits.hpp).
static_assert(sizeof(decltype(ReferenceImage::rgba)::value_type) +
                  sizeof(decltype(ReferenceImage::depth)::value_type) +
                  sizeof(decltype(ReferenceImage::eye_depth)::value_type) +
                  sizeof(decltype(ReferenceImage::fragments)::value_type) +
                  sizeof(decltype(ReferenceImage::written)::value_type) ==
              kReferenceBytesPerPixel);

// view_matrix(scene.camera) and projection_matrix(scene.projection, viewport aspect,
// scene.clip_depth), as the vertex stage uses them.
ReferenceMatrices reference_matrices(const Scene& scene);

// render_reference(scene, reference_matrices(scene)).
ReferenceImage render_reference(const Scene& scene);

// Render with explicit view and projection matrices (studies of matrix precision, and tests
// that need hand-made matrices). Throws std::invalid_argument for a malformed mesh (index out of
// range, normals or colours not one per position).
ReferenceImage render_reference(const Scene& scene, const ReferenceMatrices& matrices);

// One triangle of a raw triangle list (fxr/io/triangles.hpp, `fxraster raster`) for the
// reference: the numbers of its line as the doubles they read as. pos: clip x y z w, or window
// x y z (pixels, window depth; w unused, 1 / w = 1). rgba: each vertex's colour (r g b, alpha
// 1); a flat line (15 or 12 numbers) has the line's colour at all three and flat = true.
struct ReferenceTriangle {
  std::array<glm::dvec4, 3> pos{};
  std::array<glm::dvec4, 3> rgba{};
  bool flat = true;
};

// A raw triangle list rendered as the reference renders a scene's triangles, in list order
// (docs/reference.md, "Triangle lists"). settings gives the framebuffer (width, height), the
// viewport and its convention, the clip-depth convention, the depth range, clear colour and
// depth, scissor, cull mode and front face, depth function and write, and the tie rule
// (precision.tie_rule); its camera, projection, lights and objects are not used. Clip-space
// triangles (window = false) are clipped and mapped as a scene's; window-space ones go straight
// to coverage with 1 / w = 1. Colour: a flat triangle's is its line's, constant; per-vertex
// colours are interpolated perspective-correctly. There is no projection: the image's
// matrices.projection is the zero matrix, so that EyeDepthMap (and with it compare()'s eye-space
// depth) does not exist; eye_depth holds the interpolated w (1 in window space).
ReferenceImage render_reference_triangles(const Scene& settings,
                                          std::span<const ReferenceTriangle> tris, bool window);

// Eye-space depth (-z_eye, the distance along the view axis) from window depth, by inverting the
// viewport depth mapping and the projection's z and w rows: with z_c = A z_e + B and
// w_c = C z_e + D, z_e = (B - z_n D) / (z_n C - A). Exists only when the projection's z and w rows
// do not depend on x_e, y_e (every frustum, perspective and ortho matrix) and the depth range is
// not empty.
class EyeDepthMap {
 public:
  static std::optional<EyeDepthMap> make(const glm::dmat4& projection, double depth_near,
                                         double depth_far, ClipDepth clip_depth);
  double operator()(double window_z) const;

 private:
  double a_ = 0, b_ = 0, c_ = 0, d_ = 0, n_ = 0, f_ = 1;
  ClipDepth clip_depth_ = ClipDepth::NegOneToOne;
};

}  // namespace fxr
