// The vector file reader on hostile input (docs/fuzzing.md, fuzz_vectors): a sidecar whose
// number does not fit a double is a VectorFileError naming the sidecar (it escaped as
// nlohmann's out_of_range before: exit status 1 instead of 2), and every input of the seed
// corpus fuzz/corpus/vectors/ (a sidecar, a NUL, its .hex) is read the way the fuzz target
// reads it, in the normal build, with no other outcome than success, VectorFileError or
// ConfigError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "fxr/common/errors.hpp"
#include "fxr/vectors/units.hpp"

namespace fxr::vectors {
namespace {

namespace fs = std::filesystem;

class VectorReaderCorpus : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fxr_vec_corpus_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Writes the pair as fuzz_vectors does: up to the first NUL the sidecar, after it the .hex.
  std::string put(const std::string& input) const {
    const std::string hex = (dir_ / "f.hex").string();
    fs::remove(hex);
    const std::size_t nul = input.find('\0');
    std::ofstream(sidecar_path(hex), std::ios::binary) << input.substr(0, nul);
    if (nul != std::string::npos) std::ofstream(hex, std::ios::binary) << input.substr(nul + 1);
    return hex;
  }
  fs::path dir_;
};

TEST_F(VectorReaderCorpus, NumberBeyondDoubleInTheSidecarIsAVectorFileError) {
  for (const char* sidecar :
       {R"({"format": "fxraster-vectors", "format_version": 1, "count": 1e999})",
        R"({"format": "fxraster-vectors", "fields": [{"name": "a", "width": 25e999}]})",
        R"({"count": -1e400})"}) {
    SCOPED_TRACE(sidecar);
    const std::string hex = put(std::string(sidecar) + '\0' + "00\n");
    try {
      (void)load_vector_file(hex);
      ADD_FAILURE() << "accepted";
    } catch (const VectorFileError& e) {
      EXPECT_EQ(e.file(), sidecar_path(hex));
      EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
    }
  }
}

TEST_F(VectorReaderCorpus, SeedCorpusReadsWithOnlyExpectedOutcomes) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(FXR_SOURCE_DIR) / "fuzz/corpus/vectors")) {
    SCOPED_TRACE(e.path().string());
    std::ifstream in(e.path(), std::ios::binary);
    const std::string input((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ++n;
    try {
      const LoadedFile f = load_vector_file(put(input));
      (void)check_vectors(f);
    } catch (const VectorFileError&) {
    } catch (const ConfigError&) {
    }
  }
  EXPECT_GE(n, 4);
}

}  // namespace
}  // namespace fxr::vectors
