// The fragment program of one object (private to fxr_shade; see program.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <vector>

#include "fxr/shade/render.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr {

struct ProgramSetup {
  ObjectEffects effects;
  AttributeLayout layout;
  PrecisionConfig precision;
  LightingEnv env;
  ShadeMaterial material;  // from the object colour
  bool material_ka_set = false, material_kd_set = false;
  glm::vec4 object_color{1};
  const Texture* texture = nullptr;
  SamplerConfig texture_sampler;
  const Texture* bump = nullptr;
  SamplerConfig bump_sampler;
  float bump_scale = 1;
  const Texture* normal_map = nullptr;
  SamplerConfig normal_sampler;
  const CubeMap* cube = nullptr;
  SamplerConfig cube_sampler;
  float reflectivity = 1;
  std::vector<const ShadowMap*> shadows;  // per light of env (nullptr: casts none); empty: none
  // Per light of env, a point light's cube map (nullptr: none); empty when no light has one.
  std::vector<const CubeShadowMap*> cube_shadows;
  EffectStats* stats = nullptr;
  timing::WorkRecorder* recorder = nullptr;  // set: each quad's FragmentWork is recorded
};

// The program's texel reads as the work trace's taps (only with a recorder; docs/timing.md, "The
// work trace"). A sink serves one 2D texture or one cube map's six faces and registers each as a
// surface of the frame on its first tap (keyed by its texel storage), keeping the id: a tap then
// costs a pointer difference, a compare and an append.
class TextureTaps final : public TexelSink {
 public:
  TextureTaps() = default;
  TextureTaps(timing::WorkRecorder* rec, const Texture* tex);   // "texture 'NAME'"
  TextureTaps(timing::WorkRecorder* rec, const CubeMap* cube);  // "cube 'NAME' +x", ...
  void texel(const Texture& tex, int level, int x, int y) override {
    const auto i = std::size_t(&tex - first_);  // 0, or the cube face
    if (ids_[i] == kUnregistered) ids_[i] = register_surface(i);
    rec_->tap(ids_[i], level, x, y);
  }
  void footprint(const Texture& tex, int level, int x0, int x1, int y0, int y1) override {
    const auto i = std::size_t(&tex - first_);
    if (ids_[i] == kUnregistered) ids_[i] = register_surface(i);
    rec_->footprint(ids_[i], level, x0, x1, y0, y1);
  }

 private:
  static constexpr std::uint32_t kUnregistered = 0xFFFFFFFFu;
  std::uint32_t register_surface(std::size_t i);
  timing::WorkRecorder* rec_ = nullptr;
  const Texture* first_ = nullptr;  // the texture, or the cube's face +x
  const CubeMap* cube_ = nullptr;
  std::array<std::uint32_t, 6> ids_{kUnregistered, kUnregistered, kUnregistered,
                                    kUnregistered, kUnregistered, kUnregistered};
};

// A shadow map's compares as taps of the surface its depth pass registered (the same key: the
// map's storage), "shadow map" should the pass not have been recorded.
class ShadowTaps final : public ShadowTexelSink {
 public:
  explicit ShadowTaps(timing::WorkRecorder* rec) : rec_(rec) {}
  void texel(const ShadowMap& map, int x, int y) override {
    std::size_t i = 0;  // the map: one, or one of a cube's six faces
    while (i < maps_.size() && maps_[i] != &map && maps_[i] != nullptr)
      ++i;
    if (i == maps_.size()) i = maps_.size() - 1;  // unreachable: at most six maps per light
    if (maps_[i] == nullptr) {
      maps_[i] = &map;
      ids_[i] = register_surface(map);
    }
    rec_->tap(ids_[i], 0, x, y);
  }

 private:
  std::uint32_t register_surface(const ShadowMap& map);
  timing::WorkRecorder* rec_ = nullptr;
  std::array<const ShadowMap*, 6> maps_{};
  std::array<std::uint32_t, 6> ids_{};
};

class ObjectProgram final : public FragmentShader {
 public:
  explicit ObjectProgram(const ProgramSetup& s);
  bool needs_quad() const override { return s_.effects.needs_quad(); }
  void shade_quad(const QuadAttributes& attr, std::uint8_t live, QuadColors& out) override;

 private:
  void shade(const QuadAttributes& attr, std::uint8_t live, QuadColors& out);
  void shade_plain_texture(const QuadAttributes& attr, std::uint8_t live, QuadColors& out);
  std::int32_t to_coord(std::int32_t a) const;
  glm::vec3 vec3_at(const std::array<std::int32_t, kMaxAttributes>& a, int slot) const;
  ProgramSetup s_;
  int af_ = 16;
  float inv_scale_ = 1;
  bool use_normals_ = true;     // the program reads N (and T): not a plain skybox
  bool plain_texture_ = false;  // colour = base * texel, nothing else
  std::vector<float> vis_;      // scratch: per-light visibility
  std::vector<std::array<ShadowLookup, 4>> shadow_windows_;  // scratch: per-light quad look-ups
  // The taps' sinks, used only when s_.recorder is set.
  TextureTaps texture_taps_, bump_taps_, normal_taps_, cube_taps_;
  std::vector<ShadowTaps> shadow_taps_;  // per entry of s_.shadows
};

}  // namespace fxr
