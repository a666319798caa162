// Displacement mapping (fxr/displace/displace.hpp, docs/displacement.md). Vertex-stage
// arithmetic: double here (the vertex stage rounds the displaced mesh to FP32 like any other).
#include "fxr/displace/displace.hpp"

#include <cmath>
#include <string>
#include <unordered_map>

#include "fxr/common/precision.hpp"

namespace fxr {

HeightMap HeightMap::constant(float h) {
  HeightMap m;
  m.width = m.height = 1;
  m.texels = {h};
  return m;
}

double HeightMap::sample(const glm::dvec2& uv) const {
  if (width < 1 || height < 1 || texels.size() != std::size_t(width) * std::size_t(height))
    throw ConfigError("displacement.height_map", "empty or malformed height map");
  // Texel space with centres at integers: s = u * W - 1/2.
  const double s = uv.x * width - 0.5, t = uv.y * height - 0.5;
  const double fs = std::floor(s), ft = std::floor(t);
  const double a = s - fs, b = t - ft;
  auto fetch = [&](double i, double j) {
    long long x = static_cast<long long>(i), y = static_cast<long long>(j);
    if (wrap == Wrap::Repeat) {
      x %= width;
      if (x < 0) x += width;
      y %= height;
      if (y < 0) y += height;
    } else {
      x = x < 0 ? 0 : (x >= width ? width - 1 : x);
      y = y < 0 ? 0 : (y >= height ? height - 1 : y);
    }
    return double(at(int(x), int(y)));
  };
  if (!std::isfinite(fs) || !std::isfinite(ft))
    throw ConfigError("displacement.uv", "non-finite texture coordinate");
  // Two lerps along s, one along t, each x + w (y - x): exact where the taps are equal (a
  // constant map returns its value exactly).
  auto lerp = [](double x, double y, double w) { return x + w * (y - x); };
  return lerp(lerp(fetch(fs, ft), fetch(fs + 1, ft), a),
              lerp(fetch(fs, ft + 1), fetch(fs + 1, ft + 1), a), b);
}

std::vector<glm::dvec3> vertex_normals(const Mesh& mesh) {
  std::vector<glm::dvec3> n(mesh.positions.size(), glm::dvec3(0));
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 &p0 = mesh.positions[t[0]], &p1 = mesh.positions[t[1]],
                     &p2 = mesh.positions[t[2]];
    const glm::dvec3 fn = glm::cross(p1 - p0, p2 - p0);  // |fn| = 2 * area: area weighting
    for (std::uint32_t i : t)
      n[i] += fn;
  }
  for (glm::dvec3& v : n) {
    const double l = glm::length(v);
    v = (l > 0 && std::isfinite(l)) ? v / l : glm::dvec3(0, 0, 1);
  }
  return n;
}

namespace {

void check_mesh(const Mesh& m) {
  const std::size_t nv = m.positions.size();
  auto check = [&](std::size_t n, const char* what) {
    if (n != 0 && n != nv)
      throw ConfigError(std::string("mesh.") + what,
                        std::to_string(n) + " values for " + std::to_string(nv) + " vertices");
  };
  check(m.normals.size(), "normals");
  check(m.colors.size(), "colors");
  check(m.uvs.size(), "uvs");
  for (const auto& t : m.triangles)
    for (std::uint32_t i : t)
      if (i >= nv)
        throw ConfigError("mesh.triangles", "index " + std::to_string(i) + " out of range (" +
                                                std::to_string(nv) + " vertices)");
}

// One level of midpoint subdivision. Each undirected edge {a, b} gets one midpoint vertex,
// looked up by the key (min, max), so the two triangles sharing an edge share its midpoint.
Mesh subdivide_once(const Mesh& m) {
  Mesh out = m;
  out.triangles.clear();
  out.triangles.reserve(m.triangles.size() * 4);
  std::unordered_map<std::uint64_t, std::uint32_t> mid;
  mid.reserve(m.triangles.size() * 2);
  auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
    auto [it, fresh] = mid.try_emplace(key, std::uint32_t(out.positions.size()));
    if (fresh) {
      out.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
      if (!m.normals.empty()) {
        const glm::dvec3 s = m.normals[a] + m.normals[b];
        const double l = glm::length(s);
        out.normals.push_back(l > 0 ? s / l : m.normals[a]);
      }
      if (!m.colors.empty()) out.colors.push_back(0.5 * (m.colors[a] + m.colors[b]));
      if (!m.uvs.empty()) out.uvs.push_back(0.5 * (m.uvs[a] + m.uvs[b]));
    }
    return it->second;
  };
  for (const auto& t : m.triangles) {
    const std::uint32_t a = t[0], b = t[1], c = t[2];
    const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    // Same winding as the parent.
    out.triangles.push_back({a, ab, ca});
    out.triangles.push_back({ab, b, bc});
    out.triangles.push_back({ca, bc, c});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

void check_level(int level) {
  if (level < 0 || level > kMaxDisplaceLevel)
    throw ConfigError("displacement.level",
                      "must be within [0, " + std::to_string(kMaxDisplaceLevel) + "]");
}

}  // namespace

Mesh subdivide(const Mesh& mesh, int level) {
  check_level(level);
  check_mesh(mesh);
  Mesh m = mesh;
  for (int i = 0; i < level; ++i)
    m = subdivide_once(m);
  return m;
}

namespace {

template <class HeightFn>
Mesh displace_with(const Mesh& mesh, const HeightFn& height_at, int level, double scale,
                   DisplaceStats* stats) {
  check_level(level);
  check_mesh(mesh);
  if (mesh.uvs.empty() && !mesh.positions.empty())
    throw ConfigError("displacement", "the mesh has no texture coordinates (uvs)");
  if (!std::isfinite(scale)) throw ConfigError("displacement.scale", "must be finite");
  Mesh m = subdivide(mesh, level);
  if (m.normals.empty()) m.normals = vertex_normals(m);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const double l = glm::length(m.normals[v]);
    const glm::dvec3 n = l > 0 ? m.normals[v] / l : glm::dvec3(0, 0, 1);
    m.positions[v] += n * (scale * height_at(m.uvs[v]));
  }
  m.normals = vertex_normals(m);
  if (stats) {
    stats->vertices_in += mesh.positions.size();
    stats->triangles_in += mesh.triangles.size();
    stats->vertices_out += m.positions.size();
    stats->triangles_out += m.triangles.size();
    stats->height_samples += m.positions.size();
  }
  return m;
}

}  // namespace

Mesh displace(const Mesh& mesh, const HeightMap& height, int level, double scale,
              DisplaceStats* stats) {
  return displace_with(
      mesh, [&](const glm::dvec2& uv) { return height.sample(uv); }, level, scale, stats);
}

Mesh displace(const Mesh& mesh, const Texture& height, const SamplerConfig& sampler, int channel,
              int level, double scale, DisplaceStats* stats, TextureStats* tex_stats) {
  if (height.empty()) throw ConfigError("displacement.texture", "empty texture");
  if (channel < 0 || channel > 3)
    throw ConfigError("displacement.channel", "must be 0..3 (r, g, b, a)");
  validate(sampler.precision, "displacement.sampler.precision");
  TextureStats local;
  TextureStats& ts = tex_stats ? *tex_stats : local;
  const int cf = sampler.precision.coord_frac_bits;
  auto to_fixed = [&](double c) {
    if (!(std::abs(c) < 32768.0))
      throw ConfigError("displacement.uv", "texture coordinate outside (-2^15, 2^15)");
    const fxp::i128 q = fxp::from_double(c, cf, fxp::Quant::RndConv);
    const fxp::i128 lim = fxp::i128(1) << 31;
    return std::int32_t(q >= lim ? lim - 1 : (q < -lim ? -lim : q));
  };
  return displace_with(
      mesh,
      [&](const glm::dvec2& uv) {
        const Texel t =
            sample_lod(height, sampler, to_fixed(uv.x), to_fixed(uv.y), kLodMinusInfinity, ts);
        return double(t[std::size_t(channel)]) / 255.0;
      },
      level, scale, stats);
}

}  // namespace fxr
