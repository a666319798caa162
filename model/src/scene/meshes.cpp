// The built-in meshes of the scene format (plane, quad, grid, cube, UV sphere) and the OBJ
// loader. Object space, double precision; every triangle is counter-clockwise seen from the side
// its normal points to, so closed meshes face outward (GL's default front face). Vertex order is
// part of the format: `vertex_colors` in a scene lists one colour per vertex in this order
// (docs/scene-format.md, "Meshes").
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <utility>

#include <tiny_obj_loader.h>

#include "fxr/scene/scene.hpp"

namespace fxr {

Mesh make_plane(int n) {
  // (n+1)^2 vertices in rows of increasing y, x increasing within a row; 2 n^2 triangles.
  Mesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.positions.emplace_back(-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n, 0.0);
      m.normals.emplace_back(0.0, 0.0, 1.0);
      m.uvs.emplace_back(double(i) / n, double(j) / n);
    }
  }
  const auto row = std::uint32_t(n + 1);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t v00 = j * row + i, v10 = v00 + 1, v01 = v00 + row, v11 = v01 + 1;
      m.triangles.push_back({v00, v10, v11});  // ccw seen from +z (x right, y up)
      m.triangles.push_back({v00, v11, v01});
    }
  }
  return m;
}

Mesh make_grid(int nx, int ny) {
  // (nx+1)(ny+1) vertices in rows of increasing z, x increasing within a row; the floor y = 0.
  Mesh m;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      m.positions.emplace_back(-1.0 + 2.0 * i / nx, 0.0, -1.0 + 2.0 * j / ny);
      m.normals.emplace_back(0.0, 1.0, 0.0);
      m.uvs.emplace_back(double(i) / nx, double(j) / ny);
    }
  }
  const auto row = std::uint32_t(nx + 1);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t v00 = j * row + i, v10 = v00 + 1, v01 = v00 + row, v11 = v01 + 1;
      // Seen from +y, (x, z) is a left-handed frame, so the order is the plane's reversed.
      m.triangles.push_back({v00, v11, v10});
      m.triangles.push_back({v00, v01, v11});
    }
  }
  return m;
}

Mesh make_cube() {
  // Faces +x, -x, +y, -y, +z, -z; on each, tangents s, t with s x t = n, and the corners
  // n - s - t, n + s - t, n + s + t, n - s + t (counter-clockwise around n).
  struct Face {
    glm::dvec3 n, s, t;
  };
  const glm::dvec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  const Face faces[6] = {{X, Y, Z}, {-X, Z, Y}, {Y, Z, X}, {-Y, X, Z}, {Z, X, Y}, {-Z, Y, X}};
  Mesh m;
  for (const Face& f : faces) {
    const auto base = std::uint32_t(m.positions.size());
    const glm::dvec3 corners[4] = {f.n - f.s - f.t, f.n + f.s - f.t, f.n + f.s + f.t,
                                   f.n - f.s + f.t};
    const glm::dvec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // u along s, v along t
    for (int k = 0; k < 4; ++k) {
      m.positions.push_back(corners[k]);
      m.normals.push_back(f.n);
      m.uvs.push_back(uv[k]);
    }
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  return m;
}

namespace {

// Rings of `ring` vertices (ring = slices, or slices + 1 with the seam column), texture
// coordinates u = s / slices, v = 1 - k / stacks; the poles get u = 1/2.
Mesh uv_sphere(int slices, int stacks, bool seam) {
  Mesh m;
  const int ring_n = seam ? slices + 1 : slices;
  m.positions.emplace_back(0.0, 1.0, 0.0);
  m.uvs.emplace_back(0.5, 1.0);
  for (int k = 1; k < stacks; ++k) {
    const double phi = std::numbers::pi * k / stacks;
    for (int s = 0; s < ring_n; ++s) {
      const double theta = 2 * std::numbers::pi * (s % slices) / slices;
      m.positions.emplace_back(std::sin(phi) * std::cos(theta), std::cos(phi),
                               -std::sin(phi) * std::sin(theta));
      m.uvs.emplace_back(double(s) / slices, 1.0 - double(k) / stacks);
    }
  }
  m.positions.emplace_back(0.0, -1.0, 0.0);
  m.uvs.emplace_back(0.5, 0.0);
  m.normals = m.positions;
  const auto south = std::uint32_t(m.positions.size() - 1);
  auto ring = [&](int k, int s) {
    return std::uint32_t(1 + (k - 1) * ring_n + (seam ? s : s % slices));
  };
  for (int s = 0; s < slices; ++s)
    m.triangles.push_back({0, ring(1, s), ring(1, s + 1)});
  for (int k = 1; k + 1 < stacks; ++k) {
    for (int s = 0; s < slices; ++s) {
      const std::uint32_t a = ring(k, s), b = ring(k, s + 1), c = ring(k + 1, s),
                          d = ring(k + 1, s + 1);
      m.triangles.push_back({c, d, b});
      m.triangles.push_back({c, b, a});
    }
  }
  for (int s = 0; s < slices; ++s)
    m.triangles.push_back({ring(stacks - 1, s), south, ring(stacks - 1, s + 1)});
  return m;
}

}  // namespace

Mesh make_uv_sphere(int slices, int stacks) {
  // Vertex 0 is the north pole (0, 1, 0); then stacks-1 rings from north to south, each of
  // `slices` vertices at polar angle phi = pi*k/stacks and azimuth theta = 2*pi*s/slices,
  // (sin(phi) cos(theta), cos(phi), -sin(phi) sin(theta)); the south pole is last. The normal
  // is the position. Triangles: the north cap, the bands, the south cap.
  return uv_sphere(slices, stacks, false);
}

Mesh make_uv_sphere_seamed(int slices, int stacks) {
  return uv_sphere(slices, stacks, true);
}

Mesh load_obj(const std::string& path) {
  const std::string where = "OBJ file '" + path + "'";
  if (!std::filesystem::is_regular_file(path))
    throw ConfigError("", where + " does not exist or is not a regular file");
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;  // polygons become fans from their first vertex
  config.vertex_color = false;
  config.mtl_search_path = std::filesystem::path(path).parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    throw ConfigError(
        "", where + ": " + (reader.Error().empty() ? "cannot be parsed" : reader.Error()));
  }
  const tinyobj::attrib_t& a = reader.GetAttrib();
  const auto nv = a.vertices.size() / 3, nn = a.normals.size() / 3;
  // One mesh vertex per distinct (position, normal, texcoord) triple; normals (texture
  // coordinates) are used only when every corner has one (otherwise the vertex stage uses face
  // normals; the mesh has no uv).
  bool all_normals = true, all_uvs = true;
  const auto nt = a.texcoords.size() / 2;
  for (const auto& shape : reader.GetShapes()) {
    for (const auto& idx : shape.mesh.indices) {
      all_normals = all_normals && idx.normal_index >= 0;
      all_uvs = all_uvs && idx.texcoord_index >= 0 && std::size_t(idx.texcoord_index) < nt;
    }
  }
  Mesh m;
  std::map<std::array<int, 3>, std::uint32_t> seen;
  for (const auto& shape : reader.GetShapes()) {
    const auto& ids = shape.mesh.indices;
    std::size_t corner = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const unsigned fv = shape.mesh.num_face_vertices[f];
      if (fv != 3)
        throw ConfigError(
            "", where + ": a face has " + std::to_string(fv) + " vertices after triangulation");
      std::array<std::uint32_t, 3> tri{};
      for (unsigned k = 0; k < 3; ++k, ++corner) {
        const auto& idx = ids[corner];
        if (idx.vertex_index < 0 || std::size_t(idx.vertex_index) >= nv)
          throw ConfigError("", where + ": face " + std::to_string(f + 1) + " of shape '" +
                                    shape.name + "' refers to a missing vertex");
        const int ni = all_normals ? idx.normal_index : -1;
        if (ni >= 0 && std::size_t(ni) >= nn)
          throw ConfigError("", where + ": face " + std::to_string(f + 1) + " of shape '" +
                                    shape.name + "' refers to a missing normal");
        const int ti = all_uvs ? idx.texcoord_index : -1;
        const std::array<int, 3> key{idx.vertex_index, ni, ti};
        auto it = seen.find(key);
        if (it == seen.end()) {
          const auto vi = std::size_t(idx.vertex_index) * 3;
          m.positions.emplace_back(a.vertices[vi], a.vertices[vi + 1], a.vertices[vi + 2]);
          if (ni >= 0) {
            const auto n3 = std::size_t(ni) * 3;
            m.normals.emplace_back(a.normals[n3], a.normals[n3 + 1], a.normals[n3 + 2]);
          }
          if (ti >= 0) {
            const auto t2 = std::size_t(ti) * 2;
            m.uvs.emplace_back(a.texcoords[t2], a.texcoords[t2 + 1]);
          }
          it = seen.emplace(key, std::uint32_t(m.positions.size() - 1)).first;
        }
        tri[k] = it->second;
      }
      m.triangles.push_back(tri);
    }
  }
  if (m.triangles.empty()) throw ConfigError("", where + " has no faces");
  for (const glm::dvec3& p : m.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw ConfigError("", where + " has a non-finite vertex position");
  return m;
}

}  // namespace fxr
