// fxr/study/sweep.hpp — the accuracy / cycles / host-time / datapath-cost sweep behind
// `fxraster sweep` (docs/sweep.md): a spec names inputs (scene files, raw triangle lists, the
// depth-fighting study's plane pairs), axes (scene keys such as precision.*, timing keys) and a
// design (grid, random, Latin hypercube); every point is rendered on every input and measured
// against the float64 reference (scenes), the baseline point, the timing model, the z-fight
// fraction (pairs) and the datapath cost proxy (fxr/study/datapath_cost.hpp).
//
// The pieces are separable so that a run can be split across processes and machines: the spec and
// its points are pure functions of the spec file; one point's result is a record (PointRecord)
// written to its own file; the CSVs are assembled from the records alone, in point order, so the
// same records give the same bytes however they were produced (one process, --jobs N, shards
// merged).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fxr/common/precision.hpp"

namespace fxr::study {

// One axis: a key and its values. A key starting with "timing." is a timing-model key (given to
// it without the prefix, as --timing-set), any other a scene key (as --set).
struct SweepAxis {
  std::string key;
  bool timing = false;
  std::string target;  // the key without the "timing." prefix
  std::vector<nlohmann::json> values;
  std::vector<std::string> where;  // per value: "SPEC, line N" (for messages)
};

inline constexpr int kDefaultHostRepeats = 3;
inline constexpr int kMaxHostRepeats = 1000;

enum class SweepDesign { Grid, Random, Lhs, OneAtATime, List };
// A value index meaning "this axis is not overridden at this point".
inline constexpr std::size_t kNotSet = ~std::size_t(0);
const char* name(SweepDesign d);

// One entry of the spec's "scenes" (docs/sweep.md, "Inputs"): a scene file (a string), a raw
// triangle list rendered as `fxraster raster` renders it ({"triangles": FILE, ...}, the raster
// command's options by their names), or one of the depth-fighting study's plane pairs
// ({"zfight": {...}}, fxr/study/zfight.hpp, near plane at 1).
enum class SweepInputKind { Scene, Triangles, Zfight };
struct SweepInput {
  SweepInputKind kind = SweepInputKind::Scene;
  // Triangles: `fxraster raster FILE --size WxH [--window] [--subpixel-bits S] [--depth F]
  // [--tie-rule R] [--depth-func F] [--cull C]`.
  bool window = false;
  int width = 0, height = 0;
  int subpixel_bits = 8;
  DepthFormat depth = DepthFormat::D24;
  TieRule tie_rule = TieRule::TopLeft;
  DepthFunc depth_func = DepthFunc::Less;
  CullMode cull = CullMode::None;
  // Zfight: one render_pair() configuration: the set-up (its depth format, reversed Z, ZF and
  // guard band), f:n (n = 1), the eye distance z, the separation d = d_rel z, the pair.
  std::string setup = "d24";
  double ratio = 1000, z = 0, d_rel = 0;
  bool tilted = false;
  int size = 64;
};

struct SweepSpec {
  std::string source;                    // the spec file (or the name given to parse_sweep_spec)
  std::vector<std::string> scenes;       // as written: the file, or the entry's label
  std::vector<std::string> scene_paths;  // resolved against the spec file's directory
  std::vector<std::string> scene_where;  // "SPEC, line N" of each (for messages)
  std::vector<SweepInput> inputs;        // per scene: what kind of input, and its options
  std::vector<SweepAxis> axes;
  SweepDesign design = SweepDesign::Grid;
  int samples = 0;                               // random / lhs: points besides the baseline
  std::vector<std::vector<std::size_t>> listed;  // list: per point, per axis, a value index
  std::uint64_t seed = 1;
  bool reference = true;  // compare against the float64 reference
  bool timing = true;     // run the timing model
  // host.csv: each host time is the minimum over this many runs of the same work (the spec's
  // "host_repeats", or --host-repeats). Not in `canonical` (sweep.csv does not depend on it); in
  // the run key.
  int host_repeats = kDefaultHostRepeats;
  std::vector<std::string> objectives;  // pareto.csv: sweep.csv columns, each minimized
  nlohmann::ordered_json canonical;     // the spec normalized: what the hash covers
  std::uint64_t hash = 0;               // FNV-1a 64 of canonical.dump()
  bool has_zfight() const;              // some input is a z-fight pair: the zfight_fraction column
};

// Throws ConfigError naming the file, key path and line (as the scene loader does).
SweepSpec load_sweep_spec(const std::string& path);
SweepSpec parse_sweep_spec(const std::string& text, const std::string& source);
// The spec again from its canonical form (sweep.json's "spec"; no file is read, scene paths are
// not resolved): for merging records.
SweepSpec sweep_spec_from_canonical(const nlohmann::ordered_json& canonical,
                                    const std::string& source);

// Every axis value alone, on every scene (or the timing model): a value the model refuses by
// itself is an error of the spec (ConfigError naming the spec's key path and line, and the
// model's message); combinations the model refuses are recorded as invalid points instead.
void check_sweep_values(const SweepSpec& spec);

// The precision a triangle list or z-fight input renders with at a point: the input's own (the
// raster command's defaults and options, or the z-fight set-up's) with the point's scene
// overrides applied by the scene loader's rules (precision.* keys only; ConfigError otherwise, or
// for a value the loader or derive_budgets refuses).
PrecisionConfig sweep_input_precision(const SweepSpec& spec, int scene,
                                      const std::vector<std::string>& scene_overrides);

struct SweepPoint {
  int index = 0;  // 0: the baseline (every axis at the scene's or timing model's own value)
  std::vector<std::optional<nlohmann::json>> values;  // per axis; nullopt: not overridden
  std::uint64_t hash = 0;  // FNV-1a 64 of the overrides' text ("" for the baseline)
  std::vector<std::string> scene_overrides, timing_overrides;  // KEY=VALUE
  std::string label() const;  // "baseline" or the overrides, space-separated
};

// The baseline, then the design's points: the full grid in axis order (the last axis fastest),
// `samples` random / Latin-hypercube points drawn from the seed, one axis at a time (each value
// of each axis with every other axis at the baseline), or the listed points (docs/sweep.md).
std::vector<SweepPoint> sweep_points(const SweepSpec& spec);

// A point's result on every scene of the spec: sweep.csv's and host.csv's cells, in the order
// of sweep_columns() / host_columns().
struct SceneResult {
  std::vector<std::string> cells;
  std::vector<std::string> host;
};
struct PointRecord {
  std::uint64_t key = 0;  // the run key (sweep_run_key) of the sweep that wrote it
  int point = 0;
  std::uint64_t point_hash = 0;
  std::vector<SceneResult> scenes;
};
nlohmann::ordered_json record_to_json(const PointRecord& r);
// Throws ConfigError naming `source` for a record that is not one.
PointRecord record_from_json(const nlohmann::json& j, const std::string& source);
// "points/p000012-0123456789abcdef.json": where a point's record lives inside the sweep directory.
std::string record_name(const SweepPoint& p);

std::vector<std::string> sweep_columns(const SweepSpec& spec);
std::vector<std::string> host_columns(const SweepSpec& spec);

// The baseline's images on one scene, for the pixels a point changes: colours as RGBA8, depths
// as stored (compared as stored values in the same format, as depth values across formats).
struct SweepBaseline {
  int width = 0, height = 0;
  DepthFormat depth_format = DepthFormat::D24;
  std::vector<std::uint32_t> color, depth;
};

// Renders `point` on scene `scene` and measures it. A configuration the model refuses
// (ConfigError: a precision out of range, a width no datapath has) gives a row whose status is
// "invalid: MESSAGE" and whose metrics are empty; anything else propagates. `base` (the baseline's
// images; null for the baseline itself) gives the changed-pixel counts; `keep`, when not null,
// receives this render's images (the baseline's, for the points after it).
SceneResult run_sweep_scene(const SweepSpec& spec, const SweepPoint& point, int scene,
                            const SweepBaseline* base, SweepBaseline* keep);

// The files assembled from every point's record (records[i] for point i): sweep.csv, host.csv
// and pareto.csv (per scene, the rows no other row of the scene dominates on the objectives).
std::string sweep_csv(const SweepSpec& spec, const std::vector<PointRecord>& records);
std::string host_csv(const SweepSpec& spec, const std::vector<PointRecord>& records);
std::string pareto_csv(const SweepSpec& spec, const std::vector<PointRecord>& records);

// The indices of the non-dominated vectors (every objective minimized): v is dominated when
// some w is <= in every objective and < in one. Equal vectors do not dominate each other.
std::vector<std::size_t> pareto_front(const std::vector<std::vector<double>>& objectives);

// The files an input reads, each with the FNV-1a 64 of its bytes (sweep.json's "inputs"): per
// entry of `scenes`, {"scene": LABEL, "files": [{"file": PATH, "fnv1a64": HEX}, ...]}: a scene
// file, then the OBJ meshes, image textures and cube-map faces it names (as the scene loads
// without overrides); a triangle list's file; a z-fight pair none. PATH is relative to the spec's
// directory. Throws ConfigError for a file that cannot be read.
nlohmann::ordered_json sweep_input_files(const SweepSpec& spec);
// The run key: what a point's record depends on besides the point: FNV-1a 64 of the canonical
// spec, the inputs' digests (their contents only, not their paths), the fxraster revision, the
// model version and host_repeats. Records and sweep.json carry it; a resumed run or a merge
// refuses another key.
std::uint64_t sweep_run_key(const SweepSpec& spec, const nlohmann::ordered_json& inputs,
                            const std::string& revision, const std::string& model_version);

// FNV-1a, 64 bits (the hashes of specs and points), and its 16-digit hex form.
std::uint64_t fnv1a64(const std::string& text);
std::string hex64(std::uint64_t v);

}  // namespace fxr::study
