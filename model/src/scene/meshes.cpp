// The built-in meshes of the scene format (plane, quad, grid, cube, UV sphere) and the OBJ
// loader. Object space, double precision; every triangle is counter-clockwise seen from the side
// its normal points to, so closed meshes face outward (GL's default front face). Vertex order is
// part of the format: `vertex_colors` in a scene lists one colour per vertex in this order
// (docs/scene-format.md, "Meshes").
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string_view>
#include <utility>
#include <vector>

#include <tiny_obj_loader.h>

#include "fxr/common/input_file.hpp"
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

namespace {

// -- The OBJ check before tinyobjloader (fxr/scene/scene.hpp, load_obj) --

// The lines of `text` as tinyobjloader splits them ('\n', "\r\n" or a lone '\r' ends one).
template <class F>
void for_each_obj_line(std::string_view text, F&& f) {
  std::size_t line = 1, b = 0;
  while (b < text.size()) {
    std::size_t e = b;
    while (e < text.size() && text[e] != '\n' && text[e] != '\r')
      ++e;
    f(line, text.substr(b, e - b));
    if (e < text.size() && text[e] == '\r' && e + 1 < text.size() && text[e + 1] == '\n') ++e;
    b = e + 1;
    ++line;
  }
}

bool obj_space(char c) {
  return c == ' ' || c == '\t';
}

// 'TOKEN' for a message (appended, not "'" + string: GCC 12 warns -Wrestrict on that).
std::string quoted(std::string_view t) {
  std::string q(1, '\'');
  q += printable(t, 40);
  q += '\'';
  return q;
}

// The keyword of a line as tinyobjloader recognises it ("v", "vn", "vt", "f", "l", "p"; "" for
// every other line, which it ignores or reads without indices) and the tokens after it.
std::string_view obj_keyword(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size() && obj_space(line[i]))
    ++i;
  line = line.substr(i);
  std::string_view kw;
  for (std::string_view k : {"v", "vn", "vt", "f", "l", "p"}) {
    if (line.size() > k.size() && line.compare(0, k.size(), k) == 0 && obj_space(line[k.size()])) {
      kw = k;
      break;
    }
  }
  if (kw.empty()) return kw;
  for (i = kw.size(); i < line.size();) {
    while (i < line.size() && obj_space(line[i]))
      ++i;
    const std::size_t b = i;
    while (i < line.size() && !obj_space(line[i]))
      ++i;
    if (i > b) tokens.push_back(line.substr(b, i - b));
  }
  return kw;
}

// A decimal as tinyobjloader parses one in full (sign, digits, fraction, exponent; no nan, inf,
// hex or trailing characters), finite and inside the float range tinyobjloader stores it in.
bool obj_number(std::string_view t, std::string& why) {
  std::size_t i = 0;
  auto digits = [&] {
    const std::size_t b = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9')
      ++i;
    return i - b;
  };
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const std::size_t whole = digits();
  std::size_t frac = 0;
  if (i < t.size() && t[i] == '.') {
    ++i;
    frac = digits();
  }
  bool ok = whole + frac > 0;
  if (ok && i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    ok = digits() > 0;
  }
  if (!ok || i != t.size()) {
    why = quoted(t) + " is not a decimal number";
    return false;
  }
  const double v = std::strtod(std::string(t).c_str(), nullptr);
  if (!std::isfinite(v) || std::fabs(v) > double(std::numeric_limits<float>::max())) {
    why = quoted(t) + " is outside the float range";
    return false;
  }
  return true;
}

struct ObjCounts {
  std::size_t v = 0, vt = 0, vn = 0;
};

// One index of a vertex reference: a non-zero integer, positive (1-based, against the file's
// total `total`) or negative (relative to the `sofar` elements before the line).
bool obj_index(std::string_view t, std::size_t total, std::size_t sofar, const char* what,
               const char* plural, std::string& why) {
  const bool neg = !t.empty() && t[0] == '-';
  const std::string_view d = neg ? t.substr(1) : t;
  std::size_t n = 0;
  bool ok = !d.empty() && d.size() <= 10;
  for (const char c : d)
    ok = ok && c >= '0' && c <= '9';
  if (!ok) {
    why = quoted(t) + " is not a " + what + " index";
    return false;
  }
  for (const char c : d)
    n = n * 10 + std::size_t(c - '0');
  if (n == 0) {
    why = std::string(what) + " index 0: OBJ indices start at 1";
    return false;
  }
  if (neg ? n > sofar : n > total) {
    why = std::string(what) + " index " + std::string(t) + " is out of range (" +
          std::to_string(neg ? sofar : total) + " " + plural + (neg ? " before this line)" : ")");
    return false;
  }
  return true;
}

// v, v/vt, v//vn or v/vt/vn.
bool obj_reference(std::string_view t, const ObjCounts& total, const ObjCounts& sofar,
                   std::string& why) {
  std::string_view part[3];
  std::size_t n = 0, b = 0;
  for (std::size_t i = 0; i <= t.size(); ++i) {
    if (i == t.size() || t[i] == '/') {
      if (n == 3) {
        why = quoted(t) + " is not a vertex reference (v, v/vt, v//vn, v/vt/vn)";
        return false;
      }
      part[n++] = t.substr(b, i - b);
      b = i + 1;
    }
  }
  if (n == 2 && part[1].empty()) {
    why = quoted(t) + " is not a vertex reference (v, v/vt, v//vn, v/vt/vn)";
    return false;
  }
  if (!obj_index(part[0], total.v, sofar.v, "vertex", "vertices", why)) return false;
  if (n >= 2 && !(n == 3 && part[1].empty()) &&
      !obj_index(part[1], total.vt, sofar.vt, "texture coordinate", "texture coordinates", why))
    return false;
  if (n == 3 && !obj_index(part[2], total.vn, sofar.vn, "normal", "normals", why)) return false;
  return true;
}

void check_obj_text(std::string_view text, const std::string& where) {
  if (const std::size_t line = nul_line(text))
    throw ConfigError(
        "", where + ", line " + std::to_string(line) + ": a NUL byte; an OBJ file is text");
  auto fail = [&](std::size_t line, const std::string& why) {
    throw ConfigError("", where + ", line " + std::to_string(line) + ": " + why);
  };
  std::vector<std::string_view> tok;
  std::string why;
  // Pass 1: the numbers of v, vn, vt and the counts (a positive index may name an element
  // declared later in the file, as tinyobjloader resolves them at the end).
  ObjCounts total;
  for_each_obj_line(text, [&](std::size_t line, std::string_view l) {
    const std::string_view kw = obj_keyword(l, tok);
    std::size_t lo = 0, hi = 0, *count = nullptr;
    if (kw == "v") {
      lo = 3, hi = 7, count = &total.v;  // x y z [w] or x y z r g b [w]
    } else if (kw == "vn") {
      lo = 3, hi = 3, count = &total.vn;
    } else if (kw == "vt") {
      lo = 1, hi = 3, count = &total.vt;
    } else {
      return;
    }
    std::size_t n = 0;
    for (const std::string_view t : tok) {
      if (!t.empty() && t[0] == '#') break;  // a comment to the end of the line
      if (!obj_number(t, why)) fail(line, std::string(kw) + ": " + why);
      ++n;
    }
    if (n < lo || n > hi) {
      fail(line,
           std::string(kw) + " takes " +
               (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) +
               " numbers, found " + std::to_string(n));
    }
    if (++*count > kMaxObjElements) {
      fail(line, "more than " + std::to_string(kMaxObjElements) + " " + std::string(kw) +
                     " lines (the limit of an OBJ file)");
    }
  });
  // Pass 2: the references of f, l, p; the corner and triangle counts.
  ObjCounts sofar;
  std::size_t triangles = 0;
  for_each_obj_line(text, [&](std::size_t line, std::string_view l) {
    const std::string_view kw = obj_keyword(l, tok);
    if (kw == "v") ++sofar.v;
    if (kw == "vn") ++sofar.vn;
    if (kw == "vt") ++sofar.vt;
    if (kw != "f" && kw != "l" && kw != "p") return;
    for (const std::string_view t : tok)
      if (!obj_reference(t, total, sofar, why)) fail(line, std::string(kw) + ": " + why);
    if (kw != "f") return;
    if (tok.size() < 3)
      fail(line, "a face needs at least 3 vertices, found " + std::to_string(tok.size()));
    if (tok.size() > kMaxObjFaceCorners) {
      fail(line, "a face of " + std::to_string(tok.size()) + " vertices; at most " +
                     std::to_string(kMaxObjFaceCorners));
    }
    triangles += tok.size() - 2;
    if (triangles > kMaxObjElements) {
      fail(line, "more than " + std::to_string(kMaxObjElements) +
                     " triangles (the limit of an OBJ file)");
    }
  });
}

Mesh mesh_from_obj(const tinyobj::ObjReader& reader, const std::string& where);

}  // namespace

Mesh load_obj(const std::string& path) {
  const std::string where = "OBJ file '" + path + "'";
  if (!std::filesystem::is_regular_file(path))
    throw ConfigError("", where + " does not exist or is not a regular file");
  return parse_obj(guard_input(where, [&] { return read_input_file(path, kObjFile); }), path);
}

Mesh parse_obj(const std::string& text, const std::string& source) {
  const std::string where = "OBJ file '" + source + "'";
  return guard_input(where, [&] {
    check_obj_text(text, where);
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;  // triangles, quads split, polygons ear-clipped (tinyobjloader)
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, "", config)) {
      // Its message may be several lines: the first is the reason.
      std::string e = reader.Error();
      e = e.substr(0, e.find('\n'));
      throw ConfigError("", where + ": " + (e.empty() ? "cannot be parsed" : printable(e, 200)));
    }
    return mesh_from_obj(reader, where);
  });
}

namespace {

Mesh mesh_from_obj(const tinyobj::ObjReader& reader, const std::string& where) {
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
                                    printable(shape.name) + "' refers to a missing vertex");
        const int ni = all_normals ? idx.normal_index : -1;
        if (ni >= 0 && std::size_t(ni) >= nn)
          throw ConfigError("", where + ": face " + std::to_string(f + 1) + " of shape '" +
                                    printable(shape.name) + "' refers to a missing normal");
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
  for (const glm::dvec3& n : m.normals)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
      throw ConfigError("", where + " has a non-finite normal");
  for (const glm::dvec2& t : m.uvs)
    if (!std::isfinite(t.x) || !std::isfinite(t.y))
      throw ConfigError("", where + " has a non-finite texture coordinate");
  return m;
}

}  // namespace

}  // namespace fxr
