// The float64 reference of the fragment effects (private to fxr_reference; docs/reference.md
// "Effects"): the seed's illumination equation, 2D texture filtering, bump / normal maps and
// cube maps, all in double and written independently of the FP32 / fixed-point model. Only the
// texel data (the box-filtered pyramid, an exact integer construction) is shared.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "fxr/scene/scene.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr::refx {

// Attribute slots carried through clipping and interpolation in the reference.
enum Slot : int {
  kNx = 0,
  kNy,
  kNz,  // world normal
  kPx,
  kPy,
  kPz,  // world position
  kU,
  kV,  // texture coordinates (uv * uv_scale)
  kTx,
  kTy,
  kTz,  // world tangent
  kR,
  kG,
  kB,
  kA,  // base / Gouraud colour
  kSlots
};
using Attrs = std::array<double, kSlots>;

struct Tracer;
struct Env;

// An object's surface as the lighting sees it: its lighting switches, material and 2D texture
// (shared by the fragments of ObjectFx and the reflection's hits of Tracer).
struct Surface {
  bool lit = false, phong = false;
  glm::dvec3 ka{1}, kd{1}, ks{0};
  bool ka_set = false, kd_set = false, vertex_colors = false;
  double shininess = 32;
  bool blinn = false;
  const Texture* texture = nullptr;
  TextureDesc texture_desc;
};

// What one object's fragments compute in the reference.
struct ObjectFx : Surface {
  bool active = false;  // the effects path (else the legacy colour path)
  bool skybox = false;
  const Texture* bump = nullptr;
  TextureDesc bump_desc;
  double bump_scale = 1;
  const Texture* normal_map = nullptr;
  TextureDesc normal_desc;
  const CubeMap* cube = nullptr;
  bool cube_seamless = false;  // CubeDesc::seamless: filter across face edges
  double reflectivity = 1;
  // A dynamic environment map: the reflection ray cast into the scene (the object `self`
  // excluded), not a cube (docs/effects.md "Dynamic environment maps").
  const Tracer* tracer = nullptr;
  std::size_t self = 0;
};

// The scene's triangles with their world attributes, for the exact reflection of a dynamic
// environment map: the nearest hit of the ray P + tR (t > eps) on another object is shaded in
// double there — the lighting equation with the viewer at P (shadows for Phong objects, as the
// model's receivers), the legacy vertex formula, vertex colours, a 2D texture at its base level;
// a hit on another dynamic reflector shows its lit colour (one bounce, as the model); nothing
// hit: the clear colour. Bump and normal maps at the hit are not applied (the interpolated
// normal is used) and flat objects are lit at the hit point, not at the triangle's centroid.
struct Tracer {
  struct Object {
    glm::dvec3 lo{0}, hi{0};
    std::vector<glm::dvec3> pos, nrm;
    std::vector<glm::dvec4> col;
    std::vector<glm::dvec2> uv;
    std::vector<std::array<std::uint32_t, 3>> tris;
    bool flat = false, legacy = false;
    Surface surface;
  };
  std::vector<Object> objects;  // one per scene object, in order
  std::array<double, 4> clear{0, 0, 0, 1};
  double eps = 1e-9;
  std::array<double, 4> trace(const Env& env, std::size_t self, const glm::dvec3& P,
                              const glm::dvec3& R) const;
};

// The scene's triangles in world space, for the reference's shadows: the exact geometric
// shadow, a ray from the receiving point towards the light tested against every triangle (with
// a world-space bounding box per object to skip most of them). This is what a shadow map
// approximates; no map, bias or filtering is modelled.
struct Occluders {
  struct Object {
    glm::dvec3 lo{0}, hi{0};  // bounding box of its triangles
    std::vector<std::array<glm::dvec3, 3>> tris;
  };
  std::vector<Object> objects;
  double eps = 1e-9;  // smallest hit distance (a fraction of the scene's extent)
  // Does a triangle cross the open segment P + t*D, eps < t < tmax (D a unit vector)?
  bool occluded(const glm::dvec3& P, const glm::dvec3& D, double tmax) const;
};

// The scene's lights in double (the legacy light converted as in fxr/lighting/lighting.hpp).
struct Env {
  std::vector<SceneLight> lights;
  glm::dvec3 ambient{0};
  glm::dvec3 eye{0, 0, 5};
  Occluders occluders;  // filled when some light casts shadows
};
Env make_env(const Scene& s);

// shadowed: the terms of lights that cast shadows are dropped where the segment towards the
// light is occluded (the model's receivers are per-fragment (Phong) objects: docs/effects.md).
glm::dvec3 illuminate(const Env& env, const glm::dvec3& ka, const glm::dvec3& kd,
                      const glm::dvec3& ks, double n, bool blinn, const glm::dvec3& P,
                      const glm::dvec3& N, bool shadowed = false);

// Textures the reference needs (built from the scene descriptions, owned here).
class Resources {
 public:
  const Texture* texture(const TextureDesc& d);
  const CubeMap* cube(const CubeDesc& d);
  const Tracer* tracer(const Scene& s);  // built on first use

 private:
  std::unique_ptr<Tracer> tracer_;
  std::vector<std::pair<std::string, std::unique_ptr<Texture>>> tex_;
  std::vector<std::pair<std::string, std::unique_ptr<CubeMap>>> cube_;
};

ObjectFx object_fx(const Scene& s, const Object& o, Resources& res);

// Per-vertex tangents along +u (double).
std::vector<glm::dvec3> tangents(const Mesh& m);

// The colour of a fragment: a = attributes at the pixel centre, ax / ay at the centres one pixel
// to the right / above (from the same triangle's planes, for derivatives).
std::array<double, 4> shade(const Env& env, const ObjectFx& fx, const Attrs& a, const Attrs& ax,
                            const Attrs& ay);

}  // namespace fxr::refx
