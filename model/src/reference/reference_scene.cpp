// The reference renderer's matrices from the scene: the camera's view matrix and the projection
// (fxr/scene/scene.hpp), evaluated in double exactly as the scene defines them. Kept apart from
// reference.cpp so that rendering with explicit matrices does not need the scene library.
#include "fxr/reference/reference.hpp"

namespace fxr {

ReferenceMatrices reference_matrices(const Scene& scene) {
  ReferenceMatrices m;
  m.view = view_matrix(scene.camera);
  const double aspect = scene.viewport.height() > 0
                            ? double(scene.viewport.width()) / double(scene.viewport.height())
                            : 1.0;
  m.projection = projection_matrix(scene.projection, aspect, scene.clip_depth);
  return m;
}

ReferenceImage render_reference(const Scene& scene) {
  return render_reference(scene, reference_matrices(scene));
}

}  // namespace fxr
