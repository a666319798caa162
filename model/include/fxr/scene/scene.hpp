// fxr/scene/scene.hpp — the scene description (camera, projection, viewport, objects, lights,
// precision) and its strict JSON loader: unknown keys, wrong types and out-of-range values are
// errors naming the file, the JSON key path and (where known) the line.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "fxr/common/precision.hpp"
#include "fxr/common/records.hpp"

namespace fxr {

struct Camera {  // the seed's camera frame: w = (eye - target)/|..|, u = up x w, v = w x u
  glm::dvec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
};

struct Projection {
  enum class Kind { Perspective, Frustum, Ortho } kind = Kind::Perspective;
  double fovy_deg = 45, aspect = 0;                   // aspect 0: viewport width / height
  double left = -1, right = 1, bottom = -1, top = 1;  // frustum / ortho
  double near = 0.1, far = 100;
};

struct Mesh {
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec3> normals;  // per vertex, may be empty (then face normals)
  std::vector<glm::dvec4> colors;   // per vertex, may be empty (then the object colour)
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

enum class Shading : std::uint8_t { Flat, Gouraud };

struct Object {
  std::string name;
  std::string type;  // mesh type as named in the JSON (plane, quad, cube, sphere, grid, obj)
  Mesh mesh;
  glm::dmat4 model{1.0};
  glm::dvec4 color{1, 1, 1, 1};
  Shading shading = Shading::Gouraud;
};

// Directional light evaluated per vertex (Gouraud) or per face (flat) in the vertex stage:
// c = k * (ambient + (1 - ambient) * max(N.L, 0)) * light colour. The full illumination model
// of the seed belongs to the fragment effects.
struct Light {
  glm::dvec3 direction{-0.4, -0.6, -1.0};  // direction the light travels, world space
  glm::dvec3 color{1, 1, 1};
  double ambient = 0.2;
};

struct Outputs {
  bool color_png = true, depth_png = true, depth_exr = true, stats_json = true;
  bool raw = false;  // PREFIX.cov.raw / PREFIX.depth.raw
};

struct Scene {
  std::string source;       // file it came from, for messages
  std::string description;  // free text from the file (JSON has no comments)
  Camera camera;
  Projection projection;
  int width = 640, height = 480;  // framebuffer size
  Rect viewport{0, 0, 640, 480};
  std::optional<Rect> scissor;
  std::array<double, 4> clear_color{0.05, 0.05, 0.08, 1.0};
  double clear_depth = 1.0;
  double depth_near = 0.0, depth_far = 1.0;  // glDepthRange
  DepthFunc depth_func = DepthFunc::Less;
  bool depth_write = true;
  CullMode cull = CullMode::None;
  bool front_ccw = true;
  ViewportConvention viewport_convention = ViewportConvention::GL;
  ClipDepth clip_depth = ClipDepth::NegOneToOne;
  std::optional<Light> light;  // no light: vertex colours / object colour unlit
  PrecisionConfig precision;
  Outputs outputs;
  std::vector<Object> objects;
};

// Load and validate a scene. Throws ConfigError whose message names the file, key path and line.
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& json_text, const std::string& source_name);

// Apply `--set KEY=VALUE` overrides (KEY a JSON path such as precision.subpixel_bits) to the
// scene's JSON before parsing; unknown keys are errors like in the file.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides);

// Built-in meshes (object "type" in the JSON), in object space. Every triangle is
// counter-clockwise seen from the side its normal points to (outward for closed meshes).
Mesh make_plane(int subdivisions);            // the square [-1,1]^2 in z = 0, facing +z
Mesh make_cube();                             // [-1,1]^3, 24 vertices (4 per face), 12 triangles
Mesh make_uv_sphere(int slices, int stacks);  // radius 1; 2 + slices*(stacks-1) vertices
Mesh make_grid(int nx, int ny);          // the square [-1,1]^2 in y = 0, facing +y (a floor), as
                                         // nx*ny*2 triangles: nx cells along x, ny along z
Mesh load_obj(const std::string& path);  // through tinyobjloader; throws ConfigError

// The matrices of the vertex stage (double here; the vertex stage rounds them to FP32).
glm::dmat4 view_matrix(const Camera& c);
// GL conventions (camera looks down -z, NDC z in [-1, 1]); with ClipDepth::ZeroToOne the z row
// maps the near plane to 0 and the far plane to 1 instead.
glm::dmat4 projection_matrix(const Projection& p, double viewport_aspect,
                             ClipDepth clip_depth = ClipDepth::NegOneToOne);
// An object's transform: M = T(translate) * Rz * Ry * Rx * S(scale), angles in degrees, so a
// point is scaled, then rotated about x, then y, then z (all about the object's origin, in the
// fixed world axes), then translated.
glm::dmat4 model_matrix(const glm::dvec3& translate, const glm::dvec3& rotate_deg,
                        const glm::dvec3& scale);

}  // namespace fxr
