// fxr/study/zfight_vectors.hpp — depth-unit test vectors from the depth-precision study's scenes
// (vectors/zfight/README.md): each vector is one fragment of a fighting plane pair, the far
// plane's fragment against the near plane's stored depth and the reverse, in the `depth` unit
// format of vectors/README.md (format_version 1), written here by the study itself.
#pragma once

#include <string>

#include "fxr/study/zfight.hpp"

namespace fxr::study {

// One file pair per depth set-up, DIR/zfight_<setup>.hex and .hex.json, staged in `out` (DIR
// created through it).
void write_zfight_vectors(OutputSet& out, const ZfightResult& r, const std::string& dir);

}  // namespace fxr::study
