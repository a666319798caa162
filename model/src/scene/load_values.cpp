// The value readers the scene loader's sections share (loader_sections.hpp): a name from a fixed
// list, a vector of 3 numbers, and the two colour forms ([r, g, b] or [r, g, b, a] in [0, 1], and
// [r, g, b] in [0, hi]). The keys that take them are listed in docs/scene-format.md.
#include <string>

#include "loader_sections.hpp"

namespace fxr::scene_detail {

int choice(const Ctx& c, const json& j, const std::string& path,
           std::initializer_list<const char*> names) {
  const std::string s = string(c, j, path);
  int k = 0;
  std::string all;
  for (const char* n : names) {
    if (s == n) return k;
    all += (all.empty() ? "" : ", ") + std::string(n);
    ++k;
  }
  c.fail(path, "unknown value '" + s + "'; expected one of: " + all);
}

glm::dvec3 vec3(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    c.fail(path, "expected an array of 3 numbers, got " + show(j));
  return {number(c, j[0], index_path(path, 0)), number(c, j[1], index_path(path, 1)),
          number(c, j[2], index_path(path, 2))};
}

glm::dvec4 color(const Ctx& c, const json& j, const std::string& path, bool need4) {
  if (!j.is_array() || j.size() < (need4 ? 4u : 3u) || j.size() > 4) {
    c.fail(path, std::string("expected an array of ") + (need4 ? "4" : "3 or 4") +
                     " numbers in [0, 1], got " + show(j));
  }
  glm::dvec4 v(1.0);
  for (std::size_t i = 0; i < j.size(); ++i)
    v[int(i)] = number_in(c, j[i], index_path(path, i), 0, 1);
  return v;
}

glm::dvec3 rgb(const Ctx& c, const json& j, const std::string& path, double hi) {
  if (!j.is_array() || j.size() != 3)
    c.fail(path, "expected an array of 3 numbers in [0, " + fmt_num(hi) + "], got " + show(j));
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i)
    v[i] = number_in(c, j[std::size_t(i)], index_path(path, std::size_t(i)), 0, hi);
  return v;
}

}  // namespace fxr::scene_detail
