// The work trace from the blocks' returned facts (work_trace.hpp, fxr/pipeline/pipeline.hpp).
#include "work_trace.hpp"

#include <algorithm>

#include "fxr/pipeline/pipeline.hpp"

namespace fxr {

timing::TileGroupWork tile_group_work(const TileCounts& tiles, std::size_t levels,
                                      std::size_t quads) {
  timing::TileGroupWork g;
  levels = std::min<std::size_t>(levels, timing::kMaxTileLevels);
  for (std::size_t l = 0; l < levels; ++l) {
    g.tested[l] = std::uint32_t(tiles.tested[l]);
    g.accepted[l] = std::uint32_t(tiles.accepted[l]);
  }
  if (levels > 0) g.partial_last = std::uint32_t(tiles.partial[levels - 1]);
  g.quads = std::uint32_t(quads);
  return g;
}

void record_front_end(timing::WorkRecorder& rec, const Scene& scene, const VertexStats& stats) {
  std::vector<timing::ObjectWork> objects;
  objects.reserve(scene.objects.size());
  for (const Object& o : scene.objects)
    objects.push_back({o.mesh.positions.size(), o.mesh.triangles.size()});
  rec.front_end(std::move(objects), stats.lighting.evaluations);
}

}  // namespace fxr
