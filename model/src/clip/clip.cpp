// Homogeneous clipping and the viewport transform in FP32 (Vulkan spec `vertexpostproc`:
// "Primitive Clipping", "Coordinate Transformations", "Controlling the Viewport"; derivations in
// docs/vertex-clip.md).
//
// Each clip plane is a linear function d(v) of the clip-space vertex, inside where d >= 0:
//   near   z + w >= 0 (ClipDepth::NegOneToOne) or z >= 0 (ZeroToOne)
//   far    w - z >= 0
//   w      w - 2^-20 >= 0 (the perspective divide never sees w <= 0)
//   guard  x - xmin*w >= 0, xmax*w - x >= 0, and the same in y, where [xmin, xmax] are the NDC
//          bounds that the viewport transform maps to the window band [-(2^g - 1), 2^g - 1].
// The order of tests: a non-finite position rejects the triangle; all three vertices outside
// one plane of the view volume (|x|, |y| <= w, near, far, w) cull it; all inside every clip
// plane accept it unclipped; otherwise Sutherland-Hodgman clips it plane by plane and the
// polygon is fanned from its first vertex. Window x, y of the result are clamped to the band and
// z to the depth range, which only removes the FP32 rounding of the quotients against the bounds.
#include <algorithm>
#include <cmath>

#include "fxr/clip/clip.hpp"

namespace fxr {

namespace {

constexpr float kMinW = 0x1p-20f;

enum Plane : int { kNear, kFar, kW, kXMin, kXMax, kYMin, kYMax, kNumPlanes };

struct Planes {
  bool zero_to_one = false;
  float xmin = -1, xmax = 1, ymin = -1, ymax = 1;  // guard band in NDC

  explicit Planes(const ClipConfig& cfg) : zero_to_one(cfg.clip_depth == ClipDepth::ZeroToOne) {
    // Inverse of the viewport transform at the band's edges, in double, rounded once.
    const double g = std::ldexp(1.0, cfg.guard_band_bits) - 1;
    auto ndc = [&](double win, int origin, int extent) {
      const double off = cfg.convention == ViewportConvention::GL ? 0.0 : (extent - 1) / 2.0;
      const double n = 2.0 * (win - origin - off) / extent;
      return float(cfg.convention == ViewportConvention::GL ? n - 1.0 : n);
    };
    const Rect& vp = cfg.viewport;
    xmin = ndc(-g, vp.x0, vp.width());
    xmax = ndc(g, vp.x0, vp.width());
    ymin = ndc(-g, vp.y0, vp.height());
    ymax = ndc(g, vp.y0, vp.height());
  }

  float distance(int p, const ClipVertex& v) const {
    const float x = v.pos[0], y = v.pos[1], z = v.pos[2], w = v.pos[3];
    switch (p) {
      case kNear:
        return zero_to_one ? z : z + w;
      case kFar:
        return w - z;
      case kW:
        return w - kMinW;
      case kXMin:
        return x - xmin * w;
      case kXMax:
        return xmax * w - x;
      case kYMin:
        return y - ymin * w;
      default:
        return ymax * w - y;
    }
  }

  // Put a vertex computed on plane p exactly onto it (removes the rounding of the lerp in the
  // plane's own coordinate, so later planes and the divide see it on the boundary).
  void snap(int p, ClipVertex& v) const {
    float& x = v.pos[0];
    float& y = v.pos[1];
    float& z = v.pos[2];
    float& w = v.pos[3];
    switch (p) {
      case kNear:
        z = zero_to_one ? 0.0f : -w;
        break;
      case kFar:
        z = w;
        break;
      case kW:
        w = kMinW;
        break;
      case kXMin:
        x = xmin * w;
        break;
      case kXMax:
        x = xmax * w;
        break;
      case kYMin:
        y = ymin * w;
        break;
      default:
        y = ymax * w;
        break;
    }
  }
};

// Outcode against the view volume (for culling): |x| <= w, |y| <= w, near, far, w > 0.
unsigned frustum_outcode(const Planes& pl, const ClipVertex& v) {
  const float x = v.pos[0], y = v.pos[1], w = v.pos[3];
  unsigned c = 0;
  if (x < -w) c |= 1u << 0;
  if (x > w) c |= 1u << 1;
  if (y < -w) c |= 1u << 2;
  if (y > w) c |= 1u << 3;
  if (pl.distance(kNear, v) < 0) c |= 1u << 4;
  if (pl.distance(kFar, v) < 0) c |= 1u << 5;
  if (pl.distance(kW, v) < 0) c |= 1u << 6;
  return c;
}

// Outcode against the clip planes (for trivial accept and for which planes to clip against).
unsigned clip_outcode(const Planes& pl, const ClipVertex& v) {
  unsigned c = 0;
  for (int p = 0; p < kNumPlanes; ++p)
    if (pl.distance(p, v) < 0) c |= 1u << p;
  return c;
}

// A convex polygon of at most 3 + kNumPlanes vertices (each plane adds at most one).
struct Polygon {
  std::array<ClipVertex, 3 + kNumPlanes> v{};
  int n = 0;
};

// The point where edge (in, out) meets plane p, always computed from the inside vertex so that
// the two triangles sharing an edge get the same point.
ClipVertex intersect(const Planes& pl, int p, const ClipVertex& in, float d_in,
                     const ClipVertex& out, float d_out, int num_attributes) {
  const float t = d_in / (d_in - d_out);
  ClipVertex r;
  for (int i = 0; i < 4; ++i)
    r.pos[i] = in.pos[i] + t * (out.pos[i] - in.pos[i]);
  for (int i = 0; i < num_attributes; ++i)
    r.attr[i] = in.attr[i] + t * (out.attr[i] - in.attr[i]);
  pl.snap(p, r);
  return r;
}

void clip_polygon(const Planes& pl, int p, const Polygon& in, Polygon& out, int num_attributes) {
  out.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const ClipVertex& a = in.v[i];
    const ClipVertex& b = in.v[(i + 1) % in.n];
    const float da = pl.distance(p, a), db = pl.distance(p, b);
    if (da >= 0) out.v[out.n++] = a;
    if ((da >= 0) != (db >= 0)) {
      out.v[out.n++] = da >= 0 ? intersect(pl, p, a, da, b, db, num_attributes)
                               : intersect(pl, p, b, db, a, da, num_attributes);
    }
  }
}

bool finite(const ClipVertex& v) {
  return std::isfinite(v.pos[0]) && std::isfinite(v.pos[1]) && std::isfinite(v.pos[2]) &&
         std::isfinite(v.pos[3]);
}

}  // namespace

WindowVertex to_window(const ClipConfig& cfg, const ClipVertex& v, int num_attributes) {
  const float w = v.pos[3];
  const float xn = v.pos[0] / w, yn = v.pos[1] / w, zn = v.pos[2] / w;
  const Rect& vp = cfg.viewport;
  const float half_w = float(vp.width()) * 0.5f, half_h = float(vp.height()) * 0.5f;
  WindowVertex out;
  if (cfg.convention == ViewportConvention::GL) {
    out.x = (xn + 1.0f) * half_w + float(vp.x0);
    out.y = (yn + 1.0f) * half_h + float(vp.y0);
  } else {  // the seed: x_w = x_n * W/2 + (W - 1)/2 + x0
    out.x = xn * half_w + (float(vp.width() - 1) * 0.5f + float(vp.x0));
    out.y = yn * half_h + (float(vp.height() - 1) * 0.5f + float(vp.y0));
  }
  const float n = float(cfg.depth_near), f = float(cfg.depth_far);
  out.z = cfg.clip_depth == ClipDepth::NegOneToOne ? n + (f - n) * ((zn + 1.0f) * 0.5f)
                                                   : n + (f - n) * zn;
  out.inv_w = 1.0f / w;
  for (int i = 0; i < num_attributes; ++i)
    out.attr[i] = v.attr[i];
  return out;
}

const char* name(ClipOutcome o) {
  switch (o) {
    case ClipOutcome::Accepted:
      return "accepted";
    case ClipOutcome::Clipped:
      return "clipped";
    case ClipOutcome::Culled:
      return "culled";
    case ClipOutcome::Rejected:
      return "rejected";
  }
  return "?";
}

ClipOutcome clip_triangle(const ClipConfig& cfg, const ClipTriangle& tri,
                          std::vector<WindowTriangle>& out, ClipStats& stats) {
  ++stats.triangles_in;
  if (!finite(tri.v[0]) || !finite(tri.v[1]) || !finite(tri.v[2])) {
    ++stats.rejected_nonfinite;
    return ClipOutcome::Rejected;
  }
  const Planes pl(cfg);
  if ((frustum_outcode(pl, tri.v[0]) & frustum_outcode(pl, tri.v[1]) &
       frustum_outcode(pl, tri.v[2])) != 0) {
    ++stats.culled;
    return ClipOutcome::Culled;
  }
  const int na = std::clamp(tri.num_attributes, 0, kMaxAttributes);
  const unsigned any_out =
      clip_outcode(pl, tri.v[0]) | clip_outcode(pl, tri.v[1]) | clip_outcode(pl, tri.v[2]);

  Polygon a, b;
  a.n = 3;
  for (int i = 0; i < 3; ++i)
    a.v[i] = tri.v[i];
  Polygon* cur = &a;
  Polygon* next = &b;
  for (int p = 0; p < kNumPlanes && cur->n >= 3; ++p) {
    if (!(any_out >> p & 1u)) continue;
    clip_polygon(pl, p, *cur, *next, na);
    std::swap(cur, next);
  }
  if (cur->n < 3) {  // crossed planes, yet nothing is left inside: as good as culled
    ++stats.culled;
    return ClipOutcome::Culled;
  }
  const ClipOutcome outcome = any_out == 0 ? ClipOutcome::Accepted : ClipOutcome::Clipped;
  ++(outcome == ClipOutcome::Accepted ? stats.trivially_accepted : stats.clipped);

  // The clip planes bound x_w, y_w and z_w up to FP32 rounding; the clamps make the bounds
  // exact (they move a coordinate by a few ulps of the quotient, see docs/vertex-clip.md).
  const float band = float(std::ldexp(1.0, cfg.guard_band_bits) - 1);
  const float zlo = float(std::min(cfg.depth_near, cfg.depth_far));
  const float zhi = float(std::max(cfg.depth_near, cfg.depth_far));
  std::array<WindowVertex, 3 + kNumPlanes> win;
  for (int i = 0; i < cur->n; ++i) {
    win[i] = to_window(cfg, cur->v[i], na);
    win[i].x = std::clamp(win[i].x, -band, band);
    win[i].y = std::clamp(win[i].y, -band, band);
    win[i].z = std::clamp(win[i].z, zlo, zhi);
  }
  for (int i = 1; i + 1 < cur->n; ++i) {
    WindowTriangle t;
    t.v = {win[0], win[i], win[i + 1]};
    t.num_attributes = na;
    t.id = tri.id;
    t.flat_rgba = tri.flat_rgba;
    out.push_back(t);
    ++stats.triangles_out;
  }
  return outcome;
}

}  // namespace fxr
