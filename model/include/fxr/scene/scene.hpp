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
  std::vector<glm::dvec2> uvs;      // per vertex texture coordinates, may be empty
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// flat: one evaluation per polygon (face normal); gouraud: per vertex in the vertex stage,
// colours interpolated; phong: normals interpolated, lighting per fragment (docs/effects.md).
enum class Shading : std::uint8_t { Flat, Gouraud, Phong };

// -- Effects (docs/effects.md, docs/scene-format.md "lights", "materials") --

enum class LightType : std::uint8_t { Directional, Point, Spot };
// seed: 1/d^2 with d = |P - light| + |P - eye| (the seed's heuristic atmospheric attenuation);
// none: 1; polynomial: 1/(constant + linear d + quadratic d^2) with d = |P - light|.
enum class Attenuation : std::uint8_t { Seed, None, Polynomial };
enum class SpecularModel : std::uint8_t { Phong, Blinn };  // (R.V)^n or (N.H)^n

struct SceneLight {
  LightType type = LightType::Point;
  glm::dvec3 position{0, 5, 5};            // point, spot (world space)
  glm::dvec3 direction{-0.4, -0.6, -1.0};  // directional, spot: the direction light travels
  glm::dvec3 color{1, 1, 1};               // I_p = color * intensity, per channel
  double intensity = 1;
  Attenuation attenuation = Attenuation::Seed;  // directional lights: always none
  double constant = 1, linear = 0, quadratic = 0;
  double spot_cutoff_deg = 30;  // half angle of the spot cone
  double spot_exponent = 0;     // (cos angle)^e fall-off inside the cone
  bool casts_shadows = false;
  // The light's shadow map (key "shadow"; fxr/shadow/shadow.hpp ShadowConfig).
  struct Shadow {
    int size = 1024;
    std::optional<DepthFormat> format;  // default: the scene's precision.depth_format
    double bias_constant = 2.0, bias_slope = 1.5, bias_clamp = 0.0;
    bool pcf = false;
    CullMode cull = CullMode::None;
    // Point lights only: near/far of the six cube faces (fxr/shadow/cube_pass.hpp); 0: fitted.
    double near = 0, far = 0;
  } shadow;
};

enum class TexWrap : std::uint8_t { Repeat, ClampToEdge, MirroredRepeat };
enum class TexFilter : std::uint8_t { Nearest, Linear };
enum class MipMode : std::uint8_t { None, Nearest, Linear };  // none: level 0 only

// A 2D texture: an image file (read when the pipeline builds the texture unit) or a procedural
// pattern, with its sampler state.
struct TextureDesc {
  std::string key_path;  // e.g. "materials.brick.texture", for messages
  enum class Source : std::uint8_t { File, Checker, Grid } source = Source::Checker;
  std::string file;  // resolved path (Source::File)
  int size = 256;    // procedural: size x size texels (a power of two)
  int cells = 8;     // procedural: checks / grid cells per side
  glm::dvec4 color0{1, 1, 1, 1}, color1{0.1, 0.1, 0.1, 1};
  TexWrap wrap_s = TexWrap::Repeat, wrap_t = TexWrap::Repeat;
  TexFilter mag = TexFilter::Linear, min = TexFilter::Linear;
  MipMode mip = MipMode::Linear;
};

// A cube map: six face images (+x, -x, +y, -y, +z, -z), one cross-layout image, or the
// procedural sky (a gradient with a coloured mark per face, for demos and tests).
// Dynamic: rendered from the scene around the object that samples it, six 90° passes from its
// centre or a given point (fxr/shade/render.hpp, docs/effects.md "Dynamic environment maps").
struct CubeDesc {
  std::string key_path;
  enum class Source : std::uint8_t { Faces, Cross, Sky, Dynamic } source = Source::Sky;
  std::array<std::string, 6> faces;  // resolved paths
  std::string cross;                 // resolved path
  int size = 128;                    // Sky, Dynamic: face size
  TexFilter filter = TexFilter::Linear;
  bool seamless = false;  // filter across face edges (SamplerConfig::seamless)
  struct Dynamic {
    std::optional<glm::dvec3> center;   // world space; default: the object's centre
    double near = 0, far = 0;           // 0: fitted per face (cube_face_fit_range)
    std::optional<DepthFormat> format;  // default: the scene's precision.depth_format
  } dynamic;
};

struct Material {
  std::string name;
  std::optional<glm::dvec3> ka, kd;  // default: the object colour
  glm::dvec3 ks{0, 0, 0};
  double shininess = 32;  // n
  SpecularModel specular = SpecularModel::Phong;
  std::optional<TextureDesc> texture;     // modulates k_a and k_d (phong) or the lit colour
  glm::dvec2 uv_scale{1, 1};              // texture coordinates = mesh uv * uv_scale
  std::optional<TextureDesc> bump_map;    // height map (red channel), perturbs the normal
  double bump_scale = 1;                  // height units per texel step
  std::optional<TextureDesc> normal_map;  // tangent-space normals (RGB = (n + 1) / 2)
  std::optional<CubeDesc> environment_map;
  double reflectivity = 1;  // colour = (1 - r) * lit + r * env(R)
  bool skybox = false;      // colour = env(P - eye), unlit
  std::optional<TextureDesc> displacement_map;
  int displacement_level = 0;  // subdivision level before displacing
  double displacement_scale = 0.1;
  bool uses_uv() const { return texture || bump_map || normal_map || displacement_map; }
};

struct Object {
  std::string name;
  std::string type;  // mesh type as named in the JSON (plane, quad, cube, sphere, grid, obj)
  std::string file;  // type obj: the resolved path of the OBJ file (an input of the run)
  Mesh mesh;
  glm::dmat4 model{1.0};
  glm::dvec4 color{1, 1, 1, 1};
  Shading shading = Shading::Gouraud;
  std::optional<Material> material;  // resolved (a copy of a named one, or inline)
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
  // Depth bias (polygon offset, fxr/depth/depth_bias.hpp), the JSON's doubles; converted to
  // fixed point when the raster core is configured. All zero: off.
  struct DepthBias {
    double constant = 0, slope = 0, clamp = 0;
  } depth_bias;
  DepthFunc depth_func = DepthFunc::Less;
  bool depth_write = true;
  CullMode cull = CullMode::None;
  bool front_ccw = true;
  ViewportConvention viewport_convention = ViewportConvention::GL;
  ClipDepth clip_depth = ClipDepth::NegOneToOne;
  std::optional<Light> light;         // legacy single light; excludes `lights` (docs/effects.md)
  std::vector<SceneLight> lights;     // the seed's illumination equation
  glm::dvec3 ambient{0.1, 0.1, 0.1};  // I_a (with `lights`)
  std::vector<Material> materials;    // named materials as declared (used or not)
  PrecisionConfig precision;
  Outputs outputs;
  std::vector<Object> objects;
};

// Load and validate a scene. Throws ConfigError whose message names the file, key path and line.
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& json_text, const std::string& source_name);
// The same with `--set KEY=VALUE` overrides applied first (as load_scene(path, overrides)).
Scene parse_scene(const std::string& json_text, const std::string& source_name,
                  const std::vector<std::string>& overrides);

// The bytes of the buffers a render of `s` allocates (fxr/common/limits.hpp): the framebuffer
// and a shadow map for every shadow-casting light (without the reference image of
// --compare-reference). The loader refuses a scene for which they exceed kMaxBufferBytes.
std::uint64_t buffer_bytes(const Scene& s);

// Apply `--set KEY=VALUE` overrides (KEY a JSON path such as precision.subpixel_bits) to the
// scene's JSON before parsing; unknown keys are errors like in the file.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides);

// Built-in meshes (object "type" in the JSON), in object space. Every triangle is
// counter-clockwise seen from the side its normal points to (outward for closed meshes).
Mesh make_plane(int subdivisions);            // the square [-1,1]^2 in z = 0, facing +z
Mesh make_cube();                             // [-1,1]^3, 24 vertices (4 per face), 12 triangles
Mesh make_uv_sphere(int slices, int stacks);  // radius 1; 2 + slices*(stacks-1) vertices
// With a texture seam: each ring gets a duplicate of its first vertex at u = 1 (2 +
// (slices+1)*(stacks-1) vertices), so texture coordinates do not wrap across a triangle.
Mesh make_uv_sphere_seamed(int slices, int stacks);
Mesh make_grid(int nx, int ny);  // the square [-1,1]^2 in y = 0, facing +y (a floor), as
                                 // nx*ny*2 triangles: nx cells along x, ny along z
// An OBJ file (at most kObjFile.limit bytes, fxr/common/input_file.hpp), checked line by line
// before tinyobjloader reads it, since tinyobjloader takes what it cannot parse as 0 (`v nan 0 0`)
// and wraps indices (`f 1 2 4294967299` is vertex 3): every number of a v, vn, vt line must be a
// finite decimal in the float range, every index of an f, l, p line a non-zero integer naming an
// existing element, a face 3 to kMaxObjFaceCorners corners; at most kMaxObjElements positions,
// normals, texture coordinates and triangles; no NUL byte. Errors (ConfigError) name the file
// and the line. Materials (mtllib, usemtl) are not read.
inline constexpr std::size_t kMaxObjElements = std::size_t(1) << 24;
inline constexpr std::size_t kMaxObjFaceCorners = 1024;
Mesh load_obj(const std::string& path);
// The same from the text of a file; `source` names it in the messages ("OBJ file 'SOURCE'").
Mesh parse_obj(const std::string& text, const std::string& source);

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
