// The work trace from the blocks' returned facts (private to fxr_pipeline): the raster core and
// the drivers hand the recorder (fxr/timing/trace.hpp) what setup, clipping, the walk and the
// back end returned; these are the few conversions between the blocks' records and the trace's.
#pragma once

#include <cstddef>

#include "fxr/raster/raster.hpp"
#include "fxr/timing/trace.hpp"

namespace fxr {

// One tile group of the trace: the walk's tile counts of the first `levels` levels (tests and
// trivial accepts per level, partial tiles of the last level) and the quads that came with them.
timing::TileGroupWork tile_group_work(const TileCounts& tiles, std::size_t levels,
                                      std::size_t quads);

}  // namespace fxr
