// The scene loader's "precision" section (docs/scene-format.md "precision"): every field of
// fxr::PrecisionConfig by its C++ name, the rounding modes by the names of fixedpoint's Quant, and
// the texture unit's precision. Only the types are checked here; the ranges and the budgets they
// imply are derive_budgets()'s, which the top level (scene_loader.cpp) runs on the result.
#include <limits>
#include <string>
#include <utility>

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

}  // namespace

void parse_precision(const Ctx& c, const json& j, PrecisionConfig& p) {
  Obj o(c, j, "precision");
  struct IntKey {
    const char* key;
    int PrecisionConfig::*field;
  };
  static constexpr IntKey kInts[] = {
      {"subpixel_bits", &PrecisionConfig::subpixel_bits},
      {"guard_band_bits", &PrecisionConfig::guard_band_bits},
      {"max_viewport_bits", &PrecisionConfig::max_viewport_bits},
      {"depth_vertex_frac_bits", &PrecisionConfig::depth_vertex_frac_bits},
      {"depth_plane_guard_bits", &PrecisionConfig::depth_plane_guard_bits},
      {"inv_w_bits", &PrecisionConfig::inv_w_bits},
      {"bary_frac_bits", &PrecisionConfig::bary_frac_bits},
      {"attr_frac_bits", &PrecisionConfig::attr_frac_bits},
      {"recip_input_bits", &PrecisionConfig::recip_input_bits},
      {"recip_table_bits", &PrecisionConfig::recip_table_bits},
      {"recip_iterations", &PrecisionConfig::recip_iterations},
      {"recip_output_bits", &PrecisionConfig::recip_output_bits},
  };
  // Ranges are derive_budgets()'s; here only "an integer".
  const long long lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  for (const IntKey& k : kInts)
    if (const json* v = o.opt(k.key)) p.*(k.field) = integer(c, *v, o.at(k.key), lo, hi);
  if (const json* v = o.opt("snap_rounding")) p.snap_rounding = quant(c, *v, o.at("snap_rounding"));
  if (const json* v = o.opt("depth_rounding"))
    p.depth_rounding = quant(c, *v, o.at("depth_rounding"));
  if (const json* v = o.opt("tie_rule")) p.tie_rule = enumeration<TieRule>(c, *v, o.at("tie_rule"));
  if (const json* v = o.opt("depth_format"))
    p.depth_format = enumeration<DepthFormat>(c, *v, o.at("depth_format"));
  if (const json* v = o.opt("interpolation"))
    p.interpolation = enumeration<InterpMode>(c, *v, o.at("interpolation"));
  if (const json* v = o.opt("depth_bias_r"))
    p.depth_bias_r = enumeration<DepthBiasR>(c, *v, o.at("depth_bias_r"));
  if (const json* v = o.opt("depth_bias_slope"))
    p.depth_bias_slope = enumeration<DepthBiasSlope>(c, *v, o.at("depth_bias_slope"));
  if (const json* v = o.opt("texture")) {
    Obj t(c, *v, o.at("texture"));
    for (auto [key, field] : {std::pair{"subtexel_bits", &TexturePrecision::subtexel_bits},
                              std::pair{"lod_frac_bits", &TexturePrecision::lod_frac_bits},
                              std::pair{"coord_frac_bits", &TexturePrecision::coord_frac_bits}})
      if (const json* x = t.opt(key)) p.texture.*field = integer(c, *x, t.at(key), lo, hi);
    t.finish("precision.texture");
    try {
      validate(p.texture, "precision.texture");
    } catch (const ConfigError& e) {
      std::string msg = e.what();
      if (!e.path().empty() && msg.size() > e.path().size() + 2)
        msg = msg.substr(e.path().size() + 2);
      c.fail(e.path(), msg);
    }
  }
  if (const json* v = o.opt("tile_levels")) {
    const std::string path = o.at("tile_levels");
    if (!v->is_array()) c.fail(path, "expected an array of integers, got " + show(*v));
    p.tile_levels.clear();
    for (std::size_t i = 0; i < v->size(); ++i)
      p.tile_levels.push_back(integer(c, (*v)[i], index_path(path, i), lo, hi));
  }
  o.finish("precision");
}

}  // namespace fxr::scene_detail
