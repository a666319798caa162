// The scene loader's "precision" section (docs/scene-format.md "precision"): every key of the
// precision table (visit_precision_keys in fxr/common/precision.hpp) by its name, the rounding
// modes by the names of fixedpoint's Quant, and the texture unit's keys. Only the types are
// checked here; the ranges and the budgets they imply are derive_budgets()'s, which the top level
// (scene_loader.cpp) runs on the result.
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "loader_sections.hpp"

namespace fxr::scene_detail {

namespace {

fxp::Quant quant(const Ctx& c, const json& j, const std::string& path) {
  const std::string s = string(c, j, path);
  fxp::Quant q{};
  if (!fxp::parse(s, q)) {
    std::string names;
    for (fxp::Quant m : {fxp::Quant::Trn, fxp::Quant::TrnZero, fxp::Quant::Rnd, fxp::Quant::RndZero,
                         fxp::Quant::RndMinInf, fxp::Quant::RndInf, fxp::Quant::RndConv})
      names += (names.empty() ? "" : ", ") + std::string(fxp::name(m));
    c.fail(path, "unknown rounding mode '" + s + "'; expected one of: " + names);
  }
  return q;
}

// Reads each key of the table (fxr/common/precision.hpp, visit_precision_keys) that the object
// has, by its type; the ranges are derive_budgets()'s.
struct KeyReader {
  const Ctx& c;
  Obj& o;
  static constexpr long long kLo = std::numeric_limits<int>::min();
  static constexpr long long kHi = std::numeric_limits<int>::max();

  void operator()(const PrecisionKey& k, int& v) const {
    if (const json* x = o.opt(k.name)) v = integer(c, *x, o.at(k.name), kLo, kHi);
  }
  void operator()(const PrecisionKey& k, fxp::Quant& v) const {
    if (const json* x = o.opt(k.name)) v = quant(c, *x, o.at(k.name));
  }
  void operator()(const PrecisionKey& k, std::vector<int>& v) const {
    const json* x = o.opt(k.name);
    if (!x) return;
    const std::string path = o.at(k.name);
    if (!x->is_array()) c.fail(path, "expected an array of integers, got " + show(*x));
    v.clear();
    for (std::size_t i = 0; i < x->size(); ++i)
      v.push_back(integer(c, (*x)[i], index_path(path, i), kLo, kHi));
  }
  void operator()(const PrecisionKey& k, TexturePrecision& t) const {
    const json* x = o.opt(k.name);
    if (!x) return;
    Obj to(c, *x, o.at(k.name));
    visit_texture_keys(t, KeyReader{c, to});
    to.finish("precision.texture");
  }
  template <class E>
  void operator()(const PrecisionKey& k, E& v) const {  // the enums of fxr/common
    if (const json* x = o.opt(k.name)) v = enumeration<E>(c, *x, o.at(k.name));
  }
};

}  // namespace

void parse_precision(const Ctx& c, const json& j, PrecisionConfig& p) {
  Obj o(c, j, "precision");
  visit_precision_keys(p, KeyReader{c, o});
  o.finish("precision");
}

}  // namespace fxr::scene_detail
