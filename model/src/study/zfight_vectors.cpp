// Depth-unit test vectors from the depth-precision study's scenes (fxr/study/zfight_vectors.hpp).
// The packing follows vectors/README.md ("File format"): fields MSB-first in the sidecar's
// order, one fixed-width lowercase hex word per line.
#include "fxr/study/zfight_vectors.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fxr/common/version.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/pipeline/stats_json.hpp"

namespace fxr::study {
namespace {

using fxp::i128;

struct Field {
  std::string name;
  int width;
  bool is_signed;
  bool out;
};

bool pixel_covered(const SetupTriangle& t, int px, int py, int S) {
  const std::int64_t xs = sample_coord(px, S), ys = sample_coord(py, S);
  for (const EdgeEq& e : t.edge)
    if (e.eval(xs, ys) < e.bias) return false;
  return true;
}

const SetupTriangle* covering(const std::vector<SetupTriangle>& tris, std::size_t first, int px,
                              int py, int S) {
  for (std::size_t i = first; i < first + 2 && i < tris.size(); ++i)
    if (pixel_covered(tris[i], px, py, S)) return &tris[i];
  return nullptr;
}

std::string pack(const std::vector<Field>& fields, const std::vector<i128>& v, int hex_digits) {
  std::vector<int> bits;  // MSB first
  const int word = hex_digits * 4;
  int total = 0;
  for (const Field& f : fields)
    total += f.width;
  bits.assign(std::size_t(word - total), 0);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const fxp::u128 u = static_cast<fxp::u128>(v[i]);
    for (int b = fields[i].width - 1; b >= 0; --b)
      bits.push_back(int((u >> b) & 1));
  }
  std::string s;
  for (std::size_t i = 0; i < bits.size(); i += 4)
    s += "0123456789abcdef"[bits[i] * 8 + bits[i + 1] * 4 + bits[i + 2] * 2 + bits[i + 3]];
  return s;
}

int func_code(DepthFunc f) {
  return int(f);  // 0 never .. 7 always, the enum's order (vectors/README.md)
}

}  // namespace

void write_zfight_vectors(OutputSet& out, const ZfightResult& r, const std::string& dir) {
  out.make_directories(dir);
  for (const DepthSetup& s : r.cfg.setups) {
    PrecisionConfig p;
    p.depth_format = s.format;
    p.depth_vertex_frac_bits = s.vertex_frac_bits;
    p.guard_band_bits = s.guard_band_bits;
    p.max_viewport_bits = std::min(12, s.guard_band_bits);
    const Budgets b = derive_budgets(p);
    const int N = s.format == DepthFormat::D16 ? 16 : s.format == DepthFormat::D24 ? 24 : 32;
    const int zw = b.depth_out_bits + b.depth_plane_frac + 1, V = p.max_viewport_bits;
    const std::vector<Field> fields = {{"z0", zw, false, false},
                                       {"dzdx", b.depth_coef_bits, true, false},
                                       {"dzdy", b.depth_coef_bits, true, false},
                                       {"x_ref", b.coord_bits, true, false},
                                       {"y_ref", b.coord_bits, true, false},
                                       {"zmin", zw, false, false},
                                       {"zmax", zw, false, false},
                                       {"px", V, false, false},
                                       {"py", V, false, false},
                                       {"stored", N, false, false},
                                       {"func", 3, false, false},
                                       {"write", 1, false, false},
                                       {"z", N, false, true},
                                       {"pass", 1, false, true},
                                       {"new_stored", N, false, true}};
    int word_bits = 0;
    for (const Field& f : fields)
      word_bits += f.width;
    const int hex_digits = (word_bits + 3) / 4;
    // p's format and ZF (D32F encodes depth * 2^(ZF + P)), rnd_conv.
    const DepthConfig dc = make_depth_config(p, s.reversed ? DepthFunc::Greater : DepthFunc::Less);
    const int S = p.subpixel_bits;
    std::ostringstream hex;
    int count = 0;
    nlohmann::ordered_json sources = nlohmann::ordered_json::array();
    // The tilted pair at the middle distance of each ratio, at a fighting separation (1/4 of the
    // analytic resolution) and at the analytic resolution.
    for (double ratio : r.cfg.ratios) {
      const double n = r.cfg.near, f = n * ratio, z = n * std::sqrt(ratio);
      for (double mult : {0.25, 1.0}) {
        const double d = mult * analytic_resolution(s, n, f, z);
        if ((z + d) * 1.06 > f) continue;
        const PairRender pr = render_pair(s, r.cfg.size, n, f, z, d, true);
        if (pr.tris.size() < 4) continue;
        sources.push_back({{"ratio", ratio}, {"z", z}, {"d", d}, {"pair", "tilted"}});
        const int step = std::max(1, r.cfg.size / 4);  // 4 x 4 pixels per scene
        for (int py = step / 2; py < r.cfg.size; py += step)
          for (int px = step / 2; px < r.cfg.size; px += step) {
            const SetupTriangle* tn = covering(pr.tris, 0, px, py, S);
            const SetupTriangle* tf = covering(pr.tris, 2, px, py, S);
            if (!tn || !tf) continue;
            const std::uint32_t zn = depth_at(dc, tn->depth, px, py, S);
            const std::uint32_t zf = depth_at(dc, tf->depth, px, py, S);
            // Far fragment against the near plane's stored value, then the reverse.
            for (int k = 0; k < 2; ++k) {
              const DepthPlane& pl = k == 0 ? tf->depth : tn->depth;
              const std::uint32_t stored = k == 0 ? zn : zf;
              const std::uint32_t zz = depth_at(dc, pl, px, py, S);
              const bool pass = depth_test(dc.func, zz, stored);
              const std::vector<i128> v = {pl.z0,
                                           pl.dzdx,
                                           pl.dzdy,
                                           pl.x_ref,
                                           pl.y_ref,
                                           pl.zmin,
                                           pl.zmax,
                                           px,
                                           py,
                                           stored,
                                           func_code(dc.func),
                                           1,
                                           zz,
                                           pass,
                                           pass ? zz : stored};
              hex << pack(fields, v, hex_digits) << '\n';
              ++count;
            }
          }
      }
    }
    nlohmann::ordered_json js;
    js["format"] = "fxraster-vectors";
    js["format_version"] = 1;
    js["unit"] = "depth";
    js["count"] = count;
    js["word_bits"] = word_bits;
    js["hex_digits"] = hex_digits;
    js["padded_bits"] = hex_digits * 4;
    nlohmann::ordered_json fl = nlohmann::ordered_json::array();
    int msb = word_bits - 1;
    for (const Field& f : fields) {
      fl.push_back({{"name", f.name},
                    {"width", f.width},
                    {"signed", f.is_signed},
                    {"dir", f.out ? "out" : "in"},
                    {"msb", msb},
                    {"lsb", msb - f.width + 1}});
      msb -= f.width;
    }
    js["fields"] = fl;
    js["parameters"] = {{"subpixel_bits", S},
                        {"depth_format", name(s.format)},
                        {"depth_rounding", fxp::name(p.depth_rounding)},
                        {"depth_plane_frac", b.depth_plane_frac},
                        {"depth_vertex_frac_bits", p.depth_vertex_frac_bits},
                        {"stored_bits", N},
                        {"eval_bits", b.depth_eval_bits}};
    js["precision"] = precision_to_json(p);
    js["budgets"] = budgets_to_json(b);
    js["generator"] = {
        {"study", "zfight"},
        {"setup", s.name},
        {"reversed_z", s.reversed},
        {"count", count},
        {"directed", count},
        {"random", 0},
        {"scenes", sources},
        {"command", std::string("fxraster zfight") + (r.cfg.quick ? " --quick" : "") +
                        " -o docs/images/zfight --vectors vectors/zfight"}};
    js["model_version"] = version();
    const std::string base = dir + "/zfight_" + s.name + ".hex";
    out.stage(base, [&](std::ostream& os) { os << hex.str(); });
    out.stage(base + ".json", [&](std::ostream& os) { os << js.dump(2) << '\n'; });
  }
}

}  // namespace fxr::study
