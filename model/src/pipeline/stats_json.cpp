// Statistics and configuration as JSON (fxr/pipeline/stats_json.hpp).
#include "fxr/pipeline/stats_json.hpp"

#include <cstdio>

namespace fxr {

using nlohmann::ordered_json;

namespace {
double rate(double n, double seconds) {
  return seconds > 0 ? n / seconds : 0.0;
}
}  // namespace

ordered_json stats_to_json(const PipelineStats& s) {
  ordered_json j;
  j["vertex"] = counters_to_json(s.vertex);
  if (s.vertex.lighting.evaluations > 0) j["vertex_lighting"] = counters_to_json(s.vertex.lighting);
  j["clip"] = counters_to_json(s.clip);
  j["setup"] = counters_to_json(s.setup);
  ordered_json levels = ordered_json::array();
  for (const RasterLevelStats& l : s.raster.levels) {
    ordered_json lj = {{"tile_size", l.tile_size}};
    lj.update(counters_to_json(l));
    lj["reject_ratio"] = l.tested ? double(l.rejected) / double(l.tested) : 0.0;
    levels.push_back(lj);
  }
  j["raster"] = counters_to_json(s.raster);
  j["raster"]["quad_occupancy"] =
      s.raster.quads ? double(s.raster.fragments) / (4.0 * double(s.raster.quads)) : 0.0;
  j["raster"]["levels"] = levels;
  if (s.interp.fragments > 0) j["interp"] = counters_to_json(s.interp);  // when interpolated
  j["depth"] = counters_to_json(s.depth);
  j["rop"] = counters_to_json(s.rop);
  const double back_end = s.host.setup + s.host.raster;
  j["host"] = {{"vertex_s", s.host.vertex},
               {"clip_s", s.host.clip},
               {"setup_s", s.host.setup},
               {"raster_and_fragment_s", s.host.raster},
               {"total_s", s.host.total},
               {"triangles_per_s", rate(double(s.setup.triangles_in), back_end)},
               {"covered_pixels_per_s", rate(double(s.raster.fragments), back_end)}};
  return j;
}

ordered_json budgets_to_json(const Budgets& b) {
  return {{"coord_bits", b.coord_bits},           {"edge_coef_bits", b.edge_coef_bits},
          {"edge_value_bits", b.edge_value_bits}, {"edge_accum_bits", b.edge_accum_bits},
          {"depth_out_bits", b.depth_out_bits},   {"depth_plane_frac", b.depth_plane_frac},
          {"depth_num_bits", b.depth_num_bits},   {"depth_coef_bits", b.depth_coef_bits},
          {"depth_eval_bits", b.depth_eval_bits}, {"persp_sum_bits", b.persp_sum_bits}};
}

namespace {

// One JSON member per key of the precision table, in its order.
struct KeyWriter {
  ordered_json& j;
  void operator()(const PrecisionKey& k, int v) const { j[k.name] = v; }
  void operator()(const PrecisionKey& k, fxp::Quant v) const { j[k.name] = fxp::name(v); }
  void operator()(const PrecisionKey& k, const std::vector<int>& v) const { j[k.name] = v; }
  void operator()(const PrecisionKey& k, const TexturePrecision& t) const {
    ordered_json tj = ordered_json::object();
    visit_texture_keys(t, KeyWriter{tj});
    j[k.name] = tj;
  }
  template <class E>
  void operator()(const PrecisionKey& k, E v) const {
    j[k.name] = name(v);
  }
};

}  // namespace

namespace {

std::string row(const std::string& key, const std::string& values, const std::string& unit,
                const std::string& desc) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "  %-34s %-24s %-10s %s\n", key.c_str(), values.c_str(),
                unit.c_str(), desc.c_str());
  return buf;
}

std::string quant_names() {
  std::string n;
  for (fxp::Quant m : {fxp::Quant::Trn, fxp::Quant::TrnZero, fxp::Quant::Rnd, fxp::Quant::RndZero,
                       fxp::Quant::RndMinInf, fxp::Quant::RndInf, fxp::Quant::RndConv}) {
    if (!n.empty()) n += '|';
    n += fxp::name(m);
  }
  return n;
}

// One line per precision key: its range or its choices.
struct KeyLister {
  std::string prefix;
  std::string& out;
  void operator()(const PrecisionKey& k, int) const {
    char range[48];
    std::snprintf(range, sizeof range, "[%d, %d]", k.lo, k.hi);
    out += row(prefix + k.name, range, k.unit, k.desc);
  }
  void operator()(const PrecisionKey& k, fxp::Quant) const {
    out += row(prefix + k.name, quant_names(), k.unit, k.desc);
  }
  void operator()(const PrecisionKey& k, const std::vector<int>&) const {
    out += row(prefix + k.name, "[T0, T1, ...]", k.unit, k.desc);
  }
  void operator()(const PrecisionKey& k, const TexturePrecision& t) const {
    visit_texture_keys(t, KeyLister{prefix + k.name + ".", out});
  }
  template <class E>
  void operator()(const PrecisionKey& k, E) const {
    std::string n;
    for (char ch : names_of<E>()) {  // "a, b" -> "a|b"
      if (ch == ' ') continue;
      n += ch == ',' ? '|' : ch;
    }
    out += row(prefix + k.name, n, k.unit, k.desc);
  }
};

}  // namespace

std::string field_row(const std::string& key, const char* unit, const char* desc) {
  return row(key, "", unit, desc);
}

std::string precision_keys_reference() {
  std::string out;
  const PrecisionConfig defaults;
  visit_precision_keys(defaults, KeyLister{"precision.", out});
  return out;
}

std::string pipeline_counters_reference() {
  return counters_reference<VertexStats>("vertex") +
         counters_reference<LightingStats>("vertex_lighting") +
         counters_reference<ClipStats>("clip") + counters_reference<SetupStats>("setup") +
         counters_reference<RasterStats>("raster") +
         counters_reference<RasterLevelStats>("raster.levels[i]") +
         counters_reference<InterpStats>("interp") + counters_reference<DepthStats>("depth") +
         counters_reference<RopStats>("rop");
}

ordered_json precision_to_json(const PrecisionConfig& p) {
  ordered_json j = ordered_json::object();
  visit_precision_keys(p, KeyWriter{j});
  return j;
}

}  // namespace fxr
