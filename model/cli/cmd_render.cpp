// fxraster render SCENE.json [-o DIR] [--set KEY=VALUE ...] [--compare-reference]
//                 [--timing] [--timing-config FILE.json] [--timing-set KEY=VALUE ...] [--repeat N]
//                 [--timing-trace FILE.json] [--timing-window FIRST:LAST]
//                 [--timing-pipeview FILE.log] [--timing-pipeview-unit triangle|quad]
//                 [--timing-utilization FILE.csv] [--timing-utilization-window N]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "fxr/common/limits.hpp"
#include "fxr/io/image_io.hpp"
#include "fxr/io/json_io.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/io/outputs.hpp"
#include "fxr/io/raw_io.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "fxr/reference/compare.hpp"
#include "fxr/reference/reference.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shade/render.hpp"
#include "fxr/timing/timing.hpp"
#include "fxr/timing/views.hpp"

namespace fxr::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// The files a render writes, in the order they are staged: what the scene's `outputs` block
// asks for, the difference images with --compare-reference, stats.json last.
std::vector<std::string> render_outputs(const fxr::OutputPaths& p, const fxr::Outputs& o,
                                        bool compare) {
  std::vector<std::string> v;
  if (o.color_png) v.push_back(p.color_png);
  if (o.depth_png) v.push_back(p.depth_png);
  if (o.depth_exr) v.push_back(p.depth_exr);
  if (o.raw) {
    v.push_back(p.coverage_raw);
    v.push_back(p.depth_raw);
  }
  if (compare) {
    v.push_back(p.color_diff_png);
    v.push_back(p.depth_error_png);
  }
  if (o.stats_json) v.push_back(p.stats_json);
  return v;
}

void add_texture(std::vector<std::string>& v, const std::optional<fxr::TextureDesc>& t) {
  if (t && t->source == fxr::TextureDesc::Source::File) v.push_back(t->file);
}

void add_material(std::vector<std::string>& v, const fxr::Material& m) {
  add_texture(v, m.texture);
  add_texture(v, m.bump_map);
  add_texture(v, m.normal_map);
  add_texture(v, m.displacement_map);
  if (m.environment_map) {
    const fxr::CubeDesc& c = *m.environment_map;
    if (c.source == fxr::CubeDesc::Source::Faces) v.insert(v.end(), c.faces.begin(), c.faces.end());
    if (c.source == fxr::CubeDesc::Source::Cross) v.push_back(c.cross);
  }
}

// Every file a render reads: the scene, its OBJ meshes and image textures, the timing
// configuration. None of them may be an output (docs/cli.md).
std::vector<std::string> render_inputs(const fxr::Scene& scene, const std::string& scene_path,
                                       const std::string& timing_file) {
  std::vector<std::string> v = {scene_path};
  if (!timing_file.empty()) v.push_back(timing_file);
  for (const fxr::Material& m : scene.materials)
    add_material(v, m);
  for (const fxr::Object& o : scene.objects) {
    if (!o.file.empty()) v.push_back(o.file);
    if (o.material) add_material(v, *o.material);
  }
  return v;
}

struct TimingRequest {
  bool on = false;
  std::string file;  // empty: the defaults
  std::vector<std::string> sets;
  // The trace files (docs/timing.md, "Traces"); empty: not asked for.
  std::string trace, pipeview, utilization;
  fxr::timing::CycleWindow window;  // --timing-window (trace and pipeview)
  bool window_given = false;
  fxr::timing::PipeviewUnit unit = fxr::timing::PipeviewUnit::Triangle;
  std::uint64_t utilization_window = 256;
  bool recording() const { return !trace.empty() || !pipeview.empty() || !utilization.empty(); }
};

// The trace files as (option, path), in the order they are staged.
std::vector<std::pair<std::string, std::string>> trace_outputs(const TimingRequest& t) {
  std::vector<std::pair<std::string, std::string>> v;
  if (!t.trace.empty()) v.emplace_back("--timing-trace", t.trace);
  if (!t.pipeview.empty()) v.emplace_back("--timing-pipeview", t.pipeview);
  if (!t.utilization.empty()) v.emplace_back("--timing-utilization", t.utilization);
  return v;
}

std::string normal_path(const std::string& p) {
  return fs::absolute(fs::path(p)).lexically_normal().string();
}

int cmd_render(const std::string& scene_path, const std::string& out_dir,
               const std::vector<std::string>& sets, bool compare_reference,
               const TimingRequest& timing, int passes) {
  const fxr::Scene scene = fxr::load_scene(scene_path, sets);
  if (compare_reference) {  // the loader counted the render's buffers; the reference adds its own
    const std::uint64_t ref =
        std::uint64_t(scene.width) * std::uint64_t(scene.height) * fxr::kReferenceBytesPerPixel;
    if (const std::string ex = fxr::buffer_excess(fxr::buffer_bytes(scene) + ref); !ex.empty()) {
      throw InputError("--compare-reference: the render of " + scene_path + " with its " +
                       std::to_string(scene.width) + " x " + std::to_string(scene.height) +
                       " float64 reference (" + std::to_string(fxr::kReferenceBytesPerPixel) +
                       " bytes a pixel) " + ex +
                       "; reduce framebuffer.width or framebuffer.height, or leave the "
                       "comparison out");
    }
  }
  const std::string prefix = (fs::path(out_dir) / fs::path(scene_path).stem()).string();
  const fxr::OutputPaths paths = fxr::output_paths(prefix);
  const std::vector<std::string> inputs = render_inputs(scene, scene_path, timing.file);
  // An output that is one of the inputs is refused before anything runs (exit status 2).
  std::vector<std::string> outputs = render_outputs(paths, scene.outputs, compare_reference);
  // A trace file may not be an input, nor another output of the run (exit status 2).
  for (const auto& [option, path] : trace_outputs(timing)) {
    for (const std::string& o : outputs) {
      if (normal_path(o) == normal_path(path) || fxr::same_file(o, path))
        throw InputError(option + ": '" + path + "' is also another output of this run ('" + o +
                         "')");
    }
    try {
      fxr::refuse_overwriting_inputs(inputs, {path});
    } catch (const std::exception& e) {
      throw InputError(option + ": " + e.what());
    }
    outputs.push_back(path);
  }
  fxr::refuse_overwriting_inputs(inputs, outputs);
  // The timing model runs only when asked (docs/timing.md); its configuration is checked first.
  std::optional<fxr::timing::TimingConfig> tcfg;
  if (timing.on) {
    tcfg = timing.file.empty() ? fxr::timing::timing_config_from_overrides(timing.sets)
                               : fxr::timing::load_timing_config(timing.file, timing.sets);
  }
  fxr::timing::WorkRecorder recorder;
  fxr::timing::FrameRecording frame_rec;
  // The pipeline composed from what the scene's objects use (docs/effects.md); with --repeat N,
  // N whole renders, the outputs those of the last, which every pass equals (tests/cli). With
  // --timing and N >= 2, N renders without the recorder (host.repeat's figures), then N recorded
  // renders each followed by the model, the trace and the report those of the last: the cost of
  // timing mode compares the fastest of each kind, every one measured after the same warm-up
  // (docs/timing.md, "The cost of timing mode").
  if (passes > 1) steady_allocator();
  std::optional<fxr::EffectsResult> last;
  std::vector<fxr::PassTime> times;
  auto seconds_since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const int plain_passes = tcfg && passes == 1 ? 0 : passes;  // one run: the recorded render
  for (int pass = 0; pass < plain_passes; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    last.emplace(fxr::render_effects(scene, nullptr));
    const fxr::HostTimes& h = last->main.stats.host;
    times.push_back({h.setup + h.raster, seconds_since(t0)});
  }
  std::optional<fxr::timing::TimingReport> trep;
  double timing_host_s = 0, recorded_s = 0;  // the fastest of the timed runs
  for (int pass = 0; tcfg && pass < passes; ++pass) {
    recorder = fxr::timing::WorkRecorder();
    frame_rec = fxr::timing::FrameRecording();
    auto t0 = std::chrono::steady_clock::now();
    last.emplace(fxr::render_effects(scene, &recorder));
    const double rs = seconds_since(t0);
    if (passes == 1) {
      const fxr::HostTimes& h = last->main.stats.host;
      times.push_back({h.setup + h.raster, rs});
    }
    t0 = std::chrono::steady_clock::now();
    trep =
        fxr::timing::run_timing(*tcfg, recorder.trace(), timing.recording() ? &frame_rec : nullptr);
    const double ms = seconds_since(t0);
    recorded_s = pass == 0 ? rs : std::min(recorded_s, rs);
    timing_host_s = pass == 0 ? ms : std::min(timing_host_s, ms);
  }
  const fxr::EffectsResult& er = *last;
  const fxr::RenderResult& r = er.main;
  // The trace files, built and sized before anything is staged (docs/timing.md, "Traces").
  std::optional<fxr::timing::ChromeTrace> chrome;
  std::optional<fxr::timing::Pipeview> pipeview;
  if (trep && (!timing.trace.empty() || !timing.pipeview.empty()) && timing.window_given &&
      timing.window.first >= trep->cycles) {
    throw InputError("--timing-window: the first cycle " + std::to_string(timing.window.first) +
                     " is not inside the frame (cycles 0.." + std::to_string(trep->cycles - 1) +
                     ")");
  }
  auto window_hint = [&](std::uint64_t size, std::uint64_t limit, const char* what) {
    const std::uint64_t w = std::min(timing.window.last, trep->cycles) - timing.window.first;
    const std::uint64_t fit = std::max<std::uint64_t>(1, w / (size / limit + 1));
    return " (" + std::to_string(size) + " " + what + ", at most " + std::to_string(limit) +
           "); give a shorter --timing-window FIRST:LAST, e.g. " +
           std::to_string(timing.window.first) + ":" + std::to_string(timing.window.first + fit);
  };
  if (trep && !timing.trace.empty()) {
    chrome.emplace(*trep, frame_rec, timing.window, scene_path);
    if (chrome->events() > fxr::timing::kMaxTraceEvents) {
      throw InputError("--timing-trace: the trace would be too large" +
                       window_hint(chrome->events(), fxr::timing::kMaxTraceEvents, "events"));
    }
  }
  if (trep && !timing.pipeview.empty()) {
    pipeview.emplace(*trep, frame_rec, timing.window, timing.unit);
    if (pipeview->lines() > fxr::timing::kMaxPipeviewLines) {
      throw InputError("--timing-pipeview: the log would be too large" +
                       window_hint(pipeview->lines(), fxr::timing::kMaxPipeviewLines, "lines"));
    }
  }
  if (trep && !timing.utilization.empty()) {
    const std::uint64_t rows = fxr::timing::utilization_rows(*trep, timing.utilization_window);
    if (rows > fxr::timing::kMaxUtilizationRows) {
      throw InputError("--timing-utilization-window: " + std::to_string(rows) +
                       " rows for the frame's " + std::to_string(trep->cycles) +
                       " cycles, at most " + std::to_string(fxr::timing::kMaxUtilizationRows) +
                       "; give at least " +
                       std::to_string((trep->cycles + fxr::timing::kMaxUtilizationRows - 1) /
                                      fxr::timing::kMaxUtilizationRows) +
                       " cycles a window");
    }
  }
  // Everything is computed before the first file is staged, and the files are one transaction
  // (fxr/io/output_set.hpp): a failure leaves none of them.
  std::optional<fxr::ReferenceImage> ref;
  std::optional<fxr::CompareReport> rep;
  if (compare_reference) {
    ref = fxr::render_reference(er.prepared);  // displaced meshes as the model drew them
    rep = fxr::compare(r.fb, *ref, er.prepared);
  }

  ordered_json stats = run_header("render", scene_path);
  stats["framebuffer"] = {{"width", r.fb.width}, {"height", r.fb.height}};
  stats["precision"] = fxr::precision_to_json(scene.precision);
  stats["budgets"] = fxr::budgets_to_json(r.budgets);
  stats["units"] = er.composition.units();
  stats["passes"] = er.composition.passes();
  stats["stats"] = fxr::stats_to_json(r.stats);
  const ordered_json fx = fxr::effects_stats_to_json(er.composition, er.effects);
  for (auto it = fx.begin(); it != fx.end(); ++it)
    stats["stats"][it.key()] = *it;
  if (rep) {
    stats["reference"] = rep->to_json();
    stats["reference"]["counts"] = fxr::counters_to_json(ref->stats);  // the reference's own
  }
  if (trep) stats["timing"] = fxr::timing::timing_to_json(*trep, *tcfg);
  std::optional<ordered_json> repeat;
  if (passes > 1) {
    repeat = repeat_json(times, r.stats.raster.fragments);
    stats["stats"]["host"]["repeat"] = *repeat;
  }
  stats["stats"]["host"]["peak_rss_bytes"] = peak_rss_bytes();

  fxr::OutputSet out(inputs);
  out.make_directories(out_dir);
  const fxr::Outputs& o = scene.outputs;
  if (o.color_png) fxr::write_color_png(out, paths.color_png, r.fb);
  if (o.depth_png) fxr::write_depth_png(out, paths.depth_png, r.fb);
  if (o.depth_exr) fxr::write_depth_exr(out, paths.depth_exr, r.fb);
  if (o.raw) fxr::write_raw_dumps(out, prefix, r.fb);
  if (ref) {
    fxr::write_png(out, paths.color_diff_png, fxr::color_diff_image(r.fb, *ref));
    fxr::write_png(out, paths.depth_error_png, fxr::depth_error_image(r.fb, *ref, er.prepared));
  }
  if (o.stats_json) fxr::write_json(out, paths.stats_json, stats);
  for (const auto& [option, path] : trace_outputs(timing)) {
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) out.make_directories(parent.string());
    if (option == "--timing-trace") {
      out.stage(path, [&](std::ostream& os) { chrome->write(os); });
    } else if (option == "--timing-pipeview") {
      out.stage(path, [&](std::ostream& os) { pipeview->write(os); });
    } else {
      out.stage(path, [&](std::ostream& os) {
        fxr::timing::write_utilization_csv(os, *trep, frame_rec, timing.utilization_window);
      });
    }
  }
  out.commit();

  std::printf("fxraster render %s: %dx%d, %s, %d subpixel bits\n", scene_path.c_str(), r.fb.width,
              r.fb.height, fxr::name(scene.precision.depth_format), scene.precision.subpixel_bits);
  print_summary(r.stats);
  if (repeat) print_repeat(*repeat);
  if (trep) {
    std::printf("%s", fxr::timing::timing_summary(*trep).c_str());
    std::printf("  timing model: %.3f s host\n", timing_host_s);
    if (passes >= 2) {
      // The cost of timing mode in this run (docs/timing.md, "The cost of timing mode"): the
      // fastest recorded render and the fastest model against the fastest render without the
      // recorder, N of each.
      double plain = times[0].total_s;
      for (const fxr::PassTime& t : times)
        plain = std::min(plain, t.total_s);
      std::printf(
          "  timing mode: recorded render %.4f s + model %.4f s against %.4f s without the "
          "recorder (fastest of %d each): %.2fx\n",
          recorded_s, timing_host_s, plain, passes,
          plain > 0 ? (recorded_s + timing_host_s) / plain : 0.0);
    }
  }
  {
    std::string units;
    for (const std::string& u : er.composition.units())
      units += (units.empty() ? "" : " ") + u;
    const std::size_t env = er.effects.environment_pass_pipeline.size();
    const std::string env_passes = env ? " + " + std::to_string(env) + " environment" : "";
    std::printf("  units: %s; passes: %zu shadow%s + main; fragment programs %llu\n", units.c_str(),
                er.effects.shadow_pass_stats.size(), env_passes.c_str(),
                (unsigned long long)er.effects.programs);
  }
  if (rep) {
    std::printf(
        "  vs float64 reference: coverage mismatches %llu px, fragment-count mismatches "
        "%llu px\n",
        (unsigned long long)rep->coverage_mismatch,
        (unsigned long long)rep->fragment_count_mismatch);
    std::printf("  depth error (%s): median %.3g, p99 %.3g, mean %.3g, max %.3g",
                rep->depth_unit.c_str(), rep->depth_p50, rep->depth_p99, rep->depth_mean,
                rep->depth_max);
    if (rep->eye_available)
      std::printf("; eye space max %.3g (relative %.3g)", rep->eye_max, rep->eye_rel_max);
    const std::string psnr =
        rep->psnr_db ? std::to_string(*rep->psnr_db) + " dB" : std::string("inf (identical)");
    std::printf("\n  colour error: max %.3g, mean %.3g (8-bit units), PSNR %s\n", rep->color_max,
                rep->color_mean, psnr.c_str());
  }
  std::printf("  wrote:");
  for (const std::string& w : out.destinations())
    std::printf(" %s", w.c_str());
  std::printf("\n");
  return 0;
}

struct RenderOptions {
  std::string scene_path, out_dir = "out";
  std::vector<std::string> sets;
  bool compare = false;
  TimingRequest timing;
  std::string repeat = "1";
  std::string window, unit, utilization_window;  // empty: not given
};

// The trace options: each needs the timing model, the window and unit the files they shape.
void resolve_trace_options(RenderOptions& o) {
  TimingRequest& t = o.timing;
  const std::pair<const char*, bool> given[] = {
      {"--timing-trace", !t.trace.empty()},
      {"--timing-pipeview", !t.pipeview.empty()},
      {"--timing-utilization", !t.utilization.empty()},
      {"--timing-window", !o.window.empty()},
      {"--timing-pipeview-unit", !o.unit.empty()},
      {"--timing-utilization-window", !o.utilization_window.empty()}};
  for (const auto& [option, on] : given) {
    if (on && !t.on)
      throw InputError(std::string(option) + ": needs --timing (the timing model's trace)");
  }
  if (!o.window.empty()) {
    if (t.trace.empty() && t.pipeview.empty())
      throw InputError("--timing-window: needs --timing-trace or --timing-pipeview");
    const std::size_t c = o.window.find(':');
    if (c == std::string::npos)
      throw InputError("--timing-window: expected FIRST:LAST cycles, got '" + o.window + "'");
    const std::uint64_t hi = std::uint64_t(1) << 62;
    t.window.first = parse_uint("--timing-window (FIRST)", o.window.substr(0, c), 0, hi);
    t.window.last = parse_uint("--timing-window (LAST)", o.window.substr(c + 1), 1, hi);
    if (t.window.last <= t.window.first) {
      throw InputError("--timing-window: LAST (" + std::to_string(t.window.last) +
                       ") must be above FIRST (" + std::to_string(t.window.first) +
                       "): the window is cycles FIRST..LAST-1");
    }
    t.window_given = true;
  }
  if (!o.unit.empty()) {
    if (t.pipeview.empty()) throw InputError("--timing-pipeview-unit: needs --timing-pipeview");
    if (o.unit == "triangle") {
      t.unit = fxr::timing::PipeviewUnit::Triangle;
    } else if (o.unit == "quad") {
      t.unit = fxr::timing::PipeviewUnit::Quad;
    } else {
      throw InputError("--timing-pipeview-unit: unknown value '" + o.unit +
                       "' (expected one of triangle, quad)");
    }
  }
  if (!o.utilization_window.empty()) {
    if (t.utilization.empty())
      throw InputError("--timing-utilization-window: needs --timing-utilization");
    t.utilization_window =
        parse_uint("--timing-utilization-window", o.utilization_window, 1, 1'000'000'000);
  }
}

}  // namespace

Command add_render(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand("render", "render a scene JSON file into DIR");
  render->add_option("scene", o->scene_path, "scene JSON file")->required();
  render->add_option("-o,--out", o->out_dir, "output directory (default out)");
  render->add_option("--set", o->sets, "override a scene key, e.g. precision.subpixel_bits=4");
  render->add_flag("--compare-reference", o->compare,
                   "also render the float64 reference and report the error");
  render->add_flag("--timing", o->timing.on,
                   "also run the cycle-approximate timing model (docs/timing.md)");
  render->add_option("--timing-config", o->timing.file,
                     "timing configuration FILE.json (implies --timing)");
  render->add_option("--timing-set", o->timing.sets,
                     "override a timing key, e.g. interp.reciprocal_units=4 (implies --timing)");
  render->add_option("--timing-trace", o->timing.trace,
                     "with --timing: write a Chrome trace-event JSON FILE (Perfetto, "
                     "chrome://tracing; 1 us = 1 cycle)");
  render->add_option("--timing-window", o->window,
                     "cycles FIRST:LAST (LAST excluded) of the trace and the pipeview (default the "
                     "frame)");
  render->add_option("--timing-pipeview", o->timing.pipeview,
                     "with --timing: write a Kanata log FILE (Konata)");
  render->add_option("--timing-pipeview-unit", o->unit,
                     "what a pipeview row is: triangle (default) or quad");
  render->add_option(
      "--timing-utilization", o->timing.utilization,
      "with --timing: write the stages' busy/stalled/starved fractions per window as "
      "CSV FILE");
  render->add_option("--timing-utilization-window", o->utilization_window,
                     "cycles a CSV row covers (1..1000000000, default 256)");
  render->add_option("--repeat", o->repeat,
                     "render N times (1..10000), write the outputs of the last, min/median host "
                     "times in stats.json host.repeat");
  return {render,
          [o] {
            o->timing.on = o->timing.on || !o->timing.file.empty() || !o->timing.sets.empty();
            resolve_trace_options(*o);
            const int passes = int(parse_uint("--repeat", o->repeat, 1, 10000));
            return cmd_render(o->scene_path, o->out_dir, o->sets, o->compare, o->timing, passes);
          },
          o};
}

}  // namespace fxr::cli
