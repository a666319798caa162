// fxr/common/fields.hpp — each statistics struct declares its counters once, in a field table
// (name, member, unit, description; the model is gem5's ADD_STAT), and everything else is derived
// from the table: operator+= (add_counters), the stats.json section (counters_to_json in
// fxr/pipeline/stats_json.hpp), `fxraster info --fields`, and the tests that every field reaches
// the output. Beside its struct, each table is checked at compile time to hold every member
// (the struct's size is its counters' size, plus what the static_assert names) exactly once.
//
//   struct ClipStats { std::uint64_t triangles_in = 0; ...; ClipStats& operator+=(...); };
//   inline constexpr CounterField<ClipStats> kClipStatsFields[] = {{"triangles_in", ...}, ...};
//   constexpr std::span<const CounterField<ClipStats>> stat_fields(const ClipStats*) {...}
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace fxr {

// One counter: its stats.json key, the member, the unit it counts in and what it counts.
template <class S>
struct CounterField {
  const char* name;
  std::uint64_t S::*member;
  const char* unit;
  const char* desc;
};

// The table of S, found by argument-dependent lookup of stat_fields(const S*).
template <class S>
constexpr std::span<const CounterField<S>> fields_of() {
  return stat_fields(static_cast<const S*>(nullptr));
}

// a += b, counter by counter.
template <class S>
S& add_counters(S& a, const S& b) {
  for (const CounterField<S>& f : fields_of<S>())
    a.*f.member += b.*f.member;
  return a;
}

// True when no member appears twice in the table (with the size check, every member once).
template <class S, std::size_t N>
constexpr bool distinct_members(const CounterField<S> (&t)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = i + 1; j < N; ++j)
      if (t[i].member == t[j].member) return false;
  return true;
}

// The compile-time check of a table: every member once. `other_bytes` is the size of the
// struct's members that are not counters of this table (named where the check is written).
template <class S, std::size_t N>
constexpr bool table_complete(const CounterField<S> (&t)[N], std::size_t other_bytes = 0) {
  return sizeof(S) == N * sizeof(std::uint64_t) + other_bytes && distinct_members(t);
}

}  // namespace fxr
