// The depth vectors the study emitted into vectors/zfight/ (vectors/zfight/README.md) are
// re-evaluated through the vector library's depth unit (model/src/vectors), which is written
// independently of the study's own writer and itself checked against an exact oracle in
// tests/vectors: every file must load with its sidecar's layout and agree vector for vector.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "fxr/vectors/units.hpp"

namespace fs = std::filesystem;

TEST(ZfightVectors, EveryFileAgreesWithTheDepthUnit) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(FXR_SOURCE_DIR "/vectors/zfight")) {
    if (e.path().extension() != ".hex") continue;
    SCOPED_TRACE(e.path().string());
    const fxr::vectors::LoadedFile f = fxr::vectors::load_vector_file(e.path().string());
    EXPECT_EQ(f.file.unit, "depth");
    EXPECT_GT(f.file.vectors.size(), 0u);
    EXPECT_EQ(fxr::vectors::check_vectors(f), -1);
    ++files;
  }
  EXPECT_GE(files, 5);  // D16, D24, D24 reversed, D32F, D32F reversed at least
}
