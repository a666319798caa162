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

template <class Real>
constexpr Real kMinW = Real(0x1p-20);

enum Plane : int { kNear, kFar, kW, kXMin, kXMax, kYMin, kYMax, kNumPlanes };

template <class Real>
struct Planes {
  bool zero_to_one = false;
  Real xmin = -1, xmax = 1, ymin = -1, ymax = 1;  // guard band in NDC

  explicit Planes(const ClipConfig& cfg) : zero_to_one(cfg.clip_depth == ClipDepth::ZeroToOne) {
    // Inverse of the viewport transform at the band's edges, in double, rounded once (to float
    // for the FP32 front end).
    const double g = std::ldexp(1.0, cfg.guard_band_bits) - 1;
    auto ndc = [&](double win, int origin, int extent) {
      const double off = cfg.convention == ViewportConvention::GL ? 0.0 : (extent - 1) / 2.0;
      const double n = 2.0 * (win - origin - off) / extent;
      return Real(cfg.convention == ViewportConvention::GL ? n - 1.0 : n);
    };
    const Rect& vp = cfg.viewport;
    xmin = ndc(-g, vp.x0, vp.width());
    xmax = ndc(g, vp.x0, vp.width());
    ymin = ndc(-g, vp.y0, vp.height());
    ymax = ndc(g, vp.y0, vp.height());
  }

  Real distance(int p, const ClipVertexT<Real>& v) const {
    const Real x = v.pos[0], y = v.pos[1], z = v.pos[2], w = v.pos[3];
    switch (p) {
      case kNear:
        return zero_to_one ? z : z + w;
      case kFar:
        return w - z;
      case kW:
        return w - kMinW<Real>;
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
  void snap(int p, ClipVertexT<Real>& v) const {
    Real& x = v.pos[0];
    Real& y = v.pos[1];
    Real& z = v.pos[2];
    Real& w = v.pos[3];
    switch (p) {
      case kNear:
        z = zero_to_one ? Real(0) : -w;
        break;
      case kFar:
        z = w;
        break;
      case kW:
        w = kMinW<Real>;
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
template <class Real>
unsigned frustum_outcode(const Planes<Real>& pl, const ClipVertexT<Real>& v) {
  const Real x = v.pos[0], y = v.pos[1], w = v.pos[3];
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
template <class Real>
unsigned clip_outcode(const Planes<Real>& pl, const ClipVertexT<Real>& v) {
  unsigned c = 0;
  for (int p = 0; p < kNumPlanes; ++p)
    if (pl.distance(p, v) < 0) c |= 1u << p;
  return c;
}

// A convex polygon of at most 3 + kNumPlanes vertices (each plane adds at most one).
template <class Real>
struct Polygon {
  std::array<ClipVertexT<Real>, 3 + kNumPlanes> v{};
  int n = 0;
};

// The point where edge (in, out) meets plane p, always computed from the inside vertex so that
// the two triangles sharing an edge get the same point. (FP64: the attributes are interpolated
// in double and rounded once to FP32.)
template <class Real>
ClipVertexT<Real> intersect(const Planes<Real>& pl, int p, const ClipVertexT<Real>& in, Real d_in,
                            const ClipVertexT<Real>& out, Real d_out, int num_attributes) {
  const Real t = d_in / (d_in - d_out);
  ClipVertexT<Real> r;
  for (int i = 0; i < 4; ++i)
    r.pos[i] = in.pos[i] + t * (out.pos[i] - in.pos[i]);
  for (int i = 0; i < num_attributes; ++i)
    r.attr[i] = float(in.attr[i] + t * (Real(out.attr[i]) - in.attr[i]));
  pl.snap(p, r);
  return r;
}

template <class Real>
void clip_polygon(const Planes<Real>& pl, int p, const Polygon<Real>& in, Polygon<Real>& out,
                  int num_attributes) {
  out.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const ClipVertexT<Real>& a = in.v[i];
    const ClipVertexT<Real>& b = in.v[(i + 1) % in.n];
    const Real da = pl.distance(p, a), db = pl.distance(p, b);
    if (da >= 0) out.v[out.n++] = a;
    if ((da >= 0) != (db >= 0)) {
      out.v[out.n++] = da >= 0 ? intersect(pl, p, a, da, b, db, num_attributes)
                               : intersect(pl, p, b, db, a, da, num_attributes);
    }
  }
}

template <class Real>
bool finite(const ClipVertexT<Real>& v) {
  return std::isfinite(v.pos[0]) && std::isfinite(v.pos[1]) && std::isfinite(v.pos[2]) &&
         std::isfinite(v.pos[3]);
}

}  // namespace

namespace {

template <class Real>
WindowVertexT<Real> to_window_t(const ClipConfig& cfg, const ClipVertexT<Real>& v,
                                int num_attributes) {
  const Real w = v.pos[3];
  const Real xn = v.pos[0] / w, yn = v.pos[1] / w, zn = v.pos[2] / w;
  const Rect& vp = cfg.viewport;
  const Real half = Real(0.5), one = Real(1);
  const Real half_w = Real(vp.width()) * half, half_h = Real(vp.height()) * half;
  WindowVertexT<Real> out;
  if (cfg.convention == ViewportConvention::GL) {
    out.x = (xn + one) * half_w + Real(vp.x0);
    out.y = (yn + one) * half_h + Real(vp.y0);
  } else {  // the seed: x_w = x_n * W/2 + (W - 1)/2 + x0
    out.x = xn * half_w + (Real(vp.width() - 1) * half + Real(vp.x0));
    out.y = yn * half_h + (Real(vp.height() - 1) * half + Real(vp.y0));
  }
  const Real n = Real(cfg.depth_near), f = Real(cfg.depth_far);
  out.z = cfg.clip_depth == ClipDepth::NegOneToOne ? n + (f - n) * ((zn + one) * half)
                                                   : n + (f - n) * zn;
  out.inv_w = one / w;
  for (int i = 0; i < num_attributes; ++i)
    out.attr[i] = v.attr[i];
  return out;
}

}  // namespace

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

namespace {

template <class Real>
ClipOutcome clip_triangle_t(const ClipConfig& cfg, const ClipTriangleT<Real>& tri,
                            std::vector<WindowTriangleT<Real>>& out, ClipStats& stats) {
  ++stats.triangles_in;
  if (!finite(tri.v[0]) || !finite(tri.v[1]) || !finite(tri.v[2])) {
    ++stats.rejected_nonfinite;
    return ClipOutcome::Rejected;
  }
  const Planes<Real> pl(cfg);
  if ((frustum_outcode(pl, tri.v[0]) & frustum_outcode(pl, tri.v[1]) &
       frustum_outcode(pl, tri.v[2])) != 0) {
    ++stats.culled;
    return ClipOutcome::Culled;
  }
  const int na = std::clamp(tri.num_attributes, 0, kMaxAttributes);
  const unsigned any_out =
      clip_outcode(pl, tri.v[0]) | clip_outcode(pl, tri.v[1]) | clip_outcode(pl, tri.v[2]);

  // The clip planes bound x_w, y_w and z_w up to FP32 rounding; the clamps make the bounds
  // exact (they move a coordinate by a few ulps of the quotient, see docs/vertex-clip.md).
  const Real band = Real(std::ldexp(1.0, cfg.guard_band_bits) - 1);
  const Real zlo = Real(std::min(cfg.depth_near, cfg.depth_far));
  const Real zhi = Real(std::max(cfg.depth_near, cfg.depth_far));
  auto window = [&](const ClipVertexT<Real>& v) {
    WindowVertexT<Real> w = to_window_t(cfg, v, na);
    w.x = std::clamp(w.x, -band, band);
    w.y = std::clamp(w.y, -band, band);
    w.z = std::clamp(w.z, zlo, zhi);
    return w;
  };
  if (any_out == 0) {  // inside every plane: the triangle itself (no polygon copies)
    ++stats.trivially_accepted;
    WindowTriangleT<Real>& t = out.emplace_back();
    for (int i = 0; i < 3; ++i)
      t.v[std::size_t(i)] = window(tri.v[std::size_t(i)]);
    t.num_attributes = na;
    t.id = tri.id;
    t.flat_rgba = tri.flat_rgba;
    ++stats.triangles_out;
    return ClipOutcome::Accepted;
  }

  Polygon<Real> a, b;
  a.n = 3;
  for (int i = 0; i < 3; ++i)
    a.v[i] = tri.v[i];
  Polygon<Real>* cur = &a;
  Polygon<Real>* next = &b;
  for (int p = 0; p < kNumPlanes && cur->n >= 3; ++p) {
    if (!(any_out >> p & 1u)) continue;
    clip_polygon(pl, p, *cur, *next, na);
    std::swap(cur, next);
  }
  if (cur->n < 3) {  // crossed planes, yet nothing is left inside: as good as culled
    ++stats.culled;
    return ClipOutcome::Culled;
  }
  const ClipOutcome outcome = ClipOutcome::Clipped;
  ++stats.clipped;
  std::array<WindowVertexT<Real>, 3 + kNumPlanes> win;
  for (int i = 0; i < cur->n; ++i)
    win[i] = window(cur->v[i]);
  for (int i = 1; i + 1 < cur->n; ++i) {
    WindowTriangleT<Real> t;
    t.v = {win[0], win[i], win[i + 1]};
    t.num_attributes = na;
    t.id = tri.id;
    t.flat_rgba = tri.flat_rgba;
    out.push_back(t);
    ++stats.triangles_out;
  }
  return outcome;
}

}  // namespace

WindowVertex to_window(const ClipConfig& cfg, const ClipVertex& v, int num_attributes) {
  return to_window_t(cfg, v, num_attributes);
}

WindowVertex64 to_window(const ClipConfig& cfg, const ClipVertex64& v, int num_attributes) {
  return to_window_t(cfg, v, num_attributes);
}

ClipOutcome clip_triangle(const ClipConfig& cfg, const ClipTriangle& tri,
                          std::vector<WindowTriangle>& out, ClipStats& stats) {
  return clip_triangle_t(cfg, tri, out, stats);
}

ClipOutcome clip_triangle(const ClipConfig& cfg, const ClipTriangle64& tri,
                          std::vector<WindowTriangle64>& out, ClipStats& stats) {
  return clip_triangle_t(cfg, tri, out, stats);
}

}  // namespace fxr
