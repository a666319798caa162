// fxr/shade/render.hpp — the whole pipeline composed from what a scene calls for
// (docs/effects.md): displacement (front end, per object), one shadow depth pass per
// shadow-casting light (only when some object receives shadows), then the main pass with a
// fragment program per object that needs one (texture, bump / normal map, Phong lighting,
// shadow lookup, environment map, skybox). A unit that no object uses is not constructed:
// textures and cube maps are loaded only for objects that use them, a declared but unused
// material costs nothing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fxr/displace/displace.hpp"
#include "fxr/lighting/lighting.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/scene/effects.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/shadow/cube_pass.hpp"
#include "fxr/shadow/shadow.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {

// Counters of the fragment units; a unit's section appears in stats.json only when it ran.
struct EffectStats {
  LightingStats fragment_lighting;  // Phong evaluations (per live fragment)
  TextureStats texture;             // material textures
  TextureStats bump;                // height-map samples (3 per live fragment)
  std::uint64_t bump_fragments = 0;
  TextureStats normal_map;
  TextureStats environment;  // reflection cube-map samples
  std::uint64_t environment_fragments = 0;
  TextureStats skybox;
  std::uint64_t skybox_fragments = 0;
  ShadowStats shadow;                          // pass-2 lookups
  std::vector<ShadowStats> shadow_pass_stats;  // pass 1 per map (a cube: per face)
  std::vector<PipelineStats> shadow_pass_pipeline;
  // Dynamic environment maps: each colour pass's pipeline stats (six per cube, in pass order);
  // the fragment units' counters above are the main pass's only.
  std::vector<PipelineStats> environment_pass_pipeline;
  DisplaceStats displacement;
  std::uint64_t programs = 0;          // fragment programs constructed (objects)
  std::uint64_t textures_loaded = 0;   // 2D textures built (file or procedural)
  std::uint64_t cube_maps_loaded = 0;  // cube maps built
};

struct EffectsResult {
  RenderResult main;
  EffectStats effects;
  Composition composition;
  Scene prepared;  // the scene after displacement (what the reference must render too)
  // The dynamic environment maps rendered for this frame, in pass order (environment_cube[j]).
  std::vector<std::shared_ptr<const CubeMap>> environment_cubes;
};

// The sampler of a texture description with the scene's texture precision; the incoming
// coordinates are the interpolators' s15.AF (coord_frac_bits is set to attr_frac_bits when
// the scene leaves it at its default and they differ is NOT done: the program shifts instead).
SamplerConfig sampler_for(const TextureDesc& d, const PrecisionConfig& p);
// Build a texture (file through OpenImageIO, or procedural). Throws ConfigError naming the key
// path and file (missing, unreadable, channel count, a mipmapped non-power-of-two image).
Texture build_texture(const TextureDesc& d);
CubeMap build_cube(const CubeDesc& d);

// The scene with every displaced object's mesh subdivided and displaced (DisplaceStats added).
Scene prepare_scene(const Scene& scene, DisplaceStats* stats = nullptr);

// Render the scene through the composed pipeline. Throws ConfigError for a bad texture etc.
// With a recorder, each pass's work is recorded for the timing model (fxr/timing/trace.hpp): one
// pass per shadow map ("shadow_depth[i]", depth only), six per point light's cube shadow map
// ("shadow_cube[j]+x" ... "-z"), then "main"; the output is unchanged.
EffectsResult render_effects(const Scene& scene, timing::WorkRecorder* rec = nullptr);

// One section per unit that ran (fxr/pipeline/stats_json.hpp has the core's), keyed by the
// unit names of Composition::units().
nlohmann::ordered_json effects_stats_to_json(const Composition& c, const EffectStats& s);

}  // namespace fxr
