// The scene loader's view sections (docs/scene-format.md "camera", "projection", and
// "framebuffer, viewport, scissor"): the camera and its checks (the eye differs from the target,
// up is neither zero nor parallel to the view direction), the projection (perspective, frustum or
// ortho, each with its own keys), and the viewport and scissor rectangles, which must lie inside
// the framebuffer. The framebuffer block itself is read at the top level (scene_loader.cpp): its
// bound comes from the precision block.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "loader_sections.hpp"

namespace fxr::scene_detail {

void parse_camera(const Ctx& c, const json& j, Camera& cam) {
  Obj o(c, j, "camera");
  if (const json* v = o.opt("eye")) cam.eye = vec3(c, *v, o.at("eye"));
  if (const json* v = o.opt("target")) cam.target = vec3(c, *v, o.at("target"));
  if (const json* v = o.opt("up")) cam.up = vec3(c, *v, o.at("up"));
  o.finish("the camera");
}

namespace {

// |v| without overflow or underflow in the squares (glm::length of [1e200, 0, 0] is inf): scaled
// by the largest component. 0 for the zero vector; inf when a component is.
double length_scaled(const glm::dvec3& v) {
  const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  if (!(m > 0) || !std::isfinite(m)) return m;
  return m * glm::length(v / m);
}

// A vector the view matrix normalizes (glm::normalize, matrices.cpp) must have a squared length
// that is a normal double: refuse the zero vector as `zero`, and the lengths whose square
// overflows or underflows with what they are (before, both read "must differ").
void check_normalizable(const Ctx& c, const glm::dvec3& v, const std::string& key,
                        const std::string& zero, const std::string& far, const std::string& near) {
  const double len = length_scaled(v);
  if (!std::isfinite(len)) c.fail(key, far + ": its length overflows a double");
  if (!(len > 0)) c.fail(key, zero);
  const double sq = glm::dot(v, v);
  if (!std::isfinite(sq))
    c.fail(key, far + ": the length " + fmt_num(len) +
                    " overflows a double when squared (at most about 1e154)");
  if (!(sq >= std::numeric_limits<double>::min()))
    c.fail(key, near + ": the length " + fmt_num(len) +
                    " underflows a double when squared (at least about 1e-154)");
}

}  // namespace

void check_camera(const Ctx& c, const Camera& cam) {
  const glm::dvec3 d = cam.eye - cam.target;
  check_normalizable(c, d, "camera.target", "must differ from camera.eye",
                     "is too far from camera.eye", "is too close to camera.eye");
  check_normalizable(c, cam.up, "camera.up", "must not be the zero vector", "is too long",
                     "is too short");
  const double len = glm::length(d), up = glm::length(cam.up);
  if (!(glm::length(glm::cross(cam.up / up, d / len)) > 1e-9))
    c.fail("camera.up", "is parallel to the view direction (eye - target)");
}

void parse_projection(const Ctx& c, const json& j, Projection& p) {
  Obj o(c, j, "projection");
  const int type = choice(c, o.req("type"), o.at("type"), {"perspective", "frustum", "ortho"});
  auto num = [&](const char* key, bool required, double& out) {
    if (const json* v = required ? &o.req(key) : o.opt(key)) out = number(c, *v, o.at(key));
  };
  if (type == 0) {
    p.kind = Projection::Kind::Perspective;
    if (const json* v = o.opt("fovy_deg"))
      p.fovy_deg = number_in(c, *v, o.at("fovy_deg"), 0, 180, true, true);
    if (const json* v = o.opt("aspect"))
      p.aspect = number_in(c, *v, o.at("aspect"), 0, 1e6, true, false);
    num("near", false, p.near);
    num("far", false, p.far);
  } else {
    p.kind = type == 1 ? Projection::Kind::Frustum : Projection::Kind::Ortho;
    num("left", true, p.left);
    num("right", true, p.right);
    num("bottom", true, p.bottom);
    num("top", true, p.top);
    num("near", true, p.near);
    num("far", true, p.far);
    if (!(p.right > p.left)) c.fail(o.at("right"), "must be greater than projection.left");
    if (!(p.top > p.bottom)) c.fail(o.at("top"), "must be greater than projection.bottom");
  }
  if (p.kind != Projection::Kind::Ortho && !(p.near > 0))
    c.fail(o.at("near"), "must be positive for a " +
                             std::string(type == 0 ? "perspective" : "frustum") +
                             " projection, got " + fmt_num(p.near));
  if (!(p.far > p.near))
    c.fail(o.at("far"),
           "must be greater than projection.near (" + fmt_num(p.near) + "), got " + fmt_num(p.far));
  o.finish(std::string("a ") +
           (type == 0   ? "perspective"
            : type == 1 ? "frustum"
                        : "ortho") +
           " projection");
}

Rect parse_rect(const Ctx& c, const json& j, const std::string& path, int fb_w, int fb_h,
                int min_size) {
  Obj o(c, j, path);
  const std::string inside = ": it must lie inside the framebuffer (" + std::to_string(fb_w) +
                             " x " + std::to_string(fb_h) + ")";
  const int x = integer(c, o.req("x"), o.at("x"), 0, fb_w - min_size, inside);
  const int y = integer(c, o.req("y"), o.at("y"), 0, fb_h - min_size, inside);
  const int w = integer(c, o.req("width"), o.at("width"), min_size, fb_w - x, inside);
  const int h = integer(c, o.req("height"), o.at("height"), min_size, fb_h - y, inside);
  o.finish("the " + path);
  return Rect{x, y, x + w, y + h};
}

}  // namespace fxr::scene_detail
