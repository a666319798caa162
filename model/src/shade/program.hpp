// The fragment program of one object (private to fxr_shade; see program.cpp).
#pragma once

#include <algorithm>
#include <climits>
#include <vector>

#include "fxr/shade/render.hpp"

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
  EffectStats* stats = nullptr;
  timing::WorkRecorder* recorder = nullptr;  // set: each quad's FragmentWork is recorded
};

class ObjectProgram final : public FragmentShader {
 public:
  explicit ObjectProgram(const ProgramSetup& s);
  bool needs_quad() const override { return s_.effects.needs_quad(); }
  void shade_quad(const QuadAttributes& attr, std::uint8_t live, QuadColors& out) override;

 private:
  void shade(const QuadAttributes& attr, std::uint8_t live, QuadColors& out);
  std::int32_t to_coord(std::int32_t a) const;
  glm::vec3 vec3_at(const std::array<std::int32_t, kMaxAttributes>& a, int slot) const;
  ProgramSetup s_;
  int af_ = 16;
  float inv_scale_ = 1;
  std::vector<float> vis_;  // scratch: per-light visibility
};

}  // namespace fxr
