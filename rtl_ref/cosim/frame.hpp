// frame.hpp — frame-level lockstep of the RTL raster pipeline (rtl_ref/rtl/fxr_raster_top.sv)
// against the C++ model, and the timing model against the RTL's cycles (docs/rtl.md, "Frame
// cosimulation"; docs/timing-validation.md).
//
// The C++ model sets the triangles up (fxr::setup_triangle with the raster core's own setup
// configuration and depth bias) and renders them (fxr::RasterCore, recording the work trace);
// the RTL renders the same set-up records into its own depth, colour and coverage-count
// memories; the two framebuffers are compared bit for bit, and the timing model, configured with
// the RTL pipeline's parameters, is run on the trace and compared with the RTL's cycle and
// per-block counters.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fxr::rtl {

// `fxraster-cosim --frame ...`: parses argv itself (argv[0] the program). Exit status: 0 every
// pixel agrees (and, with --max-cycle-error, the timing model is within it); 1 a mismatch, an
// error over the bound, or an output that cannot be written; 2 bad input.
int frame_main(int argc, char** argv);

// One block's counters, RTL or model (cycles of the frame).
struct BlockCounts {
  std::string name;
  std::uint64_t busy = 0, stalled = 0, starved = 0;
};

}  // namespace fxr::rtl
