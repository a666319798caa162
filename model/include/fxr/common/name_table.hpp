// fxr/common/name_table.hpp — the enum <-> name tables behind every name()/parse()/names_of()
// of the configuration enums (model/src/common/names.cpp, model/src/texture/texture_names.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <utility>

namespace fxr::names {

template <class E, std::size_t N>
using Table = std::array<std::pair<E, const char*>, N>;

// The name of e ("?" if the table lacks it).
template <class E, std::size_t N>
const char* lookup(const Table<E, N>& t, E e) {
  for (const auto& [v, n] : t)
    if (v == e) return n;
  return "?";
}
// The value named s, into out; false if no entry has that name.
template <class E, std::size_t N>
bool lookup(const Table<E, N>& t, const std::string& s, E& out) {
  for (const auto& [v, n] : t) {
    if (s == n) {
      out = v;
      return true;
    }
  }
  return false;
}
// "a, b, c": every name, for error messages and --help.
template <class E, std::size_t N>
std::string join(const Table<E, N>& t) {
  std::string s;
  for (const auto& [v, n] : t)
    s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

}  // namespace fxr::names
