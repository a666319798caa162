// Statistics and configuration as JSON (fxr/pipeline/stats_json.hpp).
#include "fxr/pipeline/stats_json.hpp"

namespace fxr {

using nlohmann::ordered_json;

namespace {
double rate(double n, double seconds) {
  return seconds > 0 ? n / seconds : 0.0;
}
}  // namespace

ordered_json stats_to_json(const PipelineStats& s) {
  ordered_json j;
  j["vertex"] = {{"vertices", s.vertex.vertices}, {"triangles", s.vertex.triangles}};
  if (s.vertex.lit_vertices > 0) j["vertex_lighting"] = {{"evaluations", s.vertex.lit_vertices}};
  j["clip"] = {{"triangles_in", s.clip.triangles_in},
               {"trivially_accepted", s.clip.trivially_accepted},
               {"clipped", s.clip.clipped},
               {"culled", s.clip.culled},
               {"rejected_nonfinite", s.clip.rejected_nonfinite},
               {"triangles_out", s.clip.triangles_out}};
  j["setup"] = {{"triangles_in", s.setup.triangles_in},
                {"zero_area", s.setup.zero_area},
                {"culled", s.setup.culled},
                {"outside", s.setup.outside},
                {"rejected_range", s.setup.rejected_range},
                {"triangles_out", s.setup.triangles_out}};
  ordered_json levels = ordered_json::array();
  for (const RasterLevelStats& l : s.raster.levels) {
    levels.push_back({{"tile_size", l.tile_size},
                      {"tested", l.tested},
                      {"rejected", l.rejected},
                      {"accepted", l.accepted},
                      {"partial", l.partial},
                      {"reject_ratio", l.tested ? double(l.rejected) / double(l.tested) : 0.0}});
  }
  j["raster"] = {
      {"triangles", s.raster.triangles},
      {"quads", s.raster.quads},
      {"fragments", s.raster.fragments},
      {"quad_occupancy",
       s.raster.quads ? double(s.raster.fragments) / (4.0 * double(s.raster.quads)) : 0.0},
      {"levels", levels}};
  if (s.interp.fragments > 0) {  // only when some triangle was interpolated
    j["interp"] = {{"fragments", s.interp.fragments}, {"reciprocals", s.interp.reciprocals}};
  }
  j["depth"] = {{"tested", s.depth.tested},
                {"passed", s.depth.passed},
                {"failed", s.depth.failed},
                {"written", s.depth.written}};
  j["rop"] = {{"pixels_written", s.pixels_written}};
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

ordered_json precision_to_json(const PrecisionConfig& p) {
  return {{"subpixel_bits", p.subpixel_bits},
          {"snap_rounding", fxp::name(p.snap_rounding)},
          {"tie_rule", name(p.tie_rule)},
          {"guard_band_bits", p.guard_band_bits},
          {"max_viewport_bits", p.max_viewport_bits},
          {"tile_levels", p.tile_levels},
          {"depth_format", name(p.depth_format)},
          {"depth_rounding", fxp::name(p.depth_rounding)},
          {"depth_vertex_frac_bits", p.depth_vertex_frac_bits},
          {"depth_plane_guard_bits", p.depth_plane_guard_bits},
          {"depth_bias_r", name(p.depth_bias_r)},
          {"depth_bias_slope", name(p.depth_bias_slope)},
          {"interpolation", name(p.interpolation)},
          {"inv_w_bits", p.inv_w_bits},
          {"bary_frac_bits", p.bary_frac_bits},
          {"attr_frac_bits", p.attr_frac_bits},
          {"recip_input_bits", p.recip_input_bits},
          {"recip_table_bits", p.recip_table_bits},
          {"recip_iterations", p.recip_iterations},
          {"recip_output_bits", p.recip_output_bits},
          {"texture",
           {{"subtexel_bits", p.texture.subtexel_bits},
            {"lod_frac_bits", p.texture.lod_frac_bits},
            {"coord_frac_bits", p.texture.coord_frac_bits}}}};
}

}  // namespace fxr
