// fuzz_vectors — libFuzzer target for the golden vector file reader (fxr/vectors/format.hpp,
// fxr/vectors/units.hpp; docs/fuzzing.md). The input is a sidecar and a vector file: the bytes
// up to the first NUL are the sidecar's text (FILE.hex.json), the bytes after it the .hex text;
// without a NUL the .hex file is absent. Both are written to a temporary directory of their own
// (removed afterwards) and read back through the real entry points, load_vector_file()
// (read_vector_file() plus the unit's layout check) and check_vectors() (every vector re-evaluated
// through the model's blocks). VectorFileError and ConfigError are the expected refusals; any other
// exception, a sanitizer report or a broken promise of an accepted file is a crash:
//   - as many vectors as the sidecar's count, each with one value per field of the layout;
//   - every line packs back to itself (pack(unpack(line)) is the line, in lower case);
//   - check_vectors() returns -1 or the index of a vector, whose recomputed outputs fit the
//     layout's fields (pack() accepts them) and differ from the file's.
#include <unistd.h>

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fxr/common/errors.hpp"
#include "fxr/vectors/format.hpp"
#include "fxr/vectors/units.hpp"

namespace {

namespace fs = std::filesystem;

// A fresh directory per input, removed when the input is done (libFuzzer ends the process with
// _Exit, so nothing may be left for an exit handler).
class WorkDir {
 public:
  WorkDir() {
    std::string t = (fs::temp_directory_path() / "fuzz_vectors-XXXXXX").string();
    if (!::mkdtemp(t.data())) std::abort();  // the harness's own failure, not a finding
    dir_ = t;
  }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  ~WorkDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path operator/(const std::string& name) const { return dir_ / name; }

 private:
  fs::path dir_;
};

void put(const fs::path& p, const std::string& text) {
  std::ofstream os(p, std::ios::binary | std::ios::trunc);
  os.write(text.data(), std::streamsize(text.size()));
  if (!os) std::abort();  // the harness's own failure, not a finding
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;
    v.push_back(text.substr(at, nl - at));
    at = nl + 1;
  }
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace vec = fxr::vectors;
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = in.find('\0');
  const WorkDir dir;
  const fs::path hex = dir / "f.hex";
  put(vec::sidecar_path(hex.string()), in.substr(0, nul));
  const bool has_hex = nul != std::string::npos;
  const std::string hex_text = has_hex ? in.substr(nul + 1) : std::string();
  if (has_hex) put(hex, hex_text);
  try {
    const vec::LoadedFile f = vec::load_vector_file(hex.string());
    const vec::Layout& l = f.file.layout;
    if (!has_hex) std::abort();  // read a file that is not there
    if (!f.file.sidecar.contains("count") ||
        f.file.sidecar["count"].get<std::uint64_t>() != f.file.vectors.size())
      std::abort();
    const std::vector<std::string> lines = lines_of(hex_text);
    if (lines.size() != f.file.vectors.size()) std::abort();
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (f.file.vectors[i].size() != l.size()) std::abort();
      std::string lower = lines[i];
      for (char& c : lower)
        c = char(std::tolower(static_cast<unsigned char>(c)));
      if (vec::pack(l, f.file.vectors[i]) != lower) std::abort();
    }
    vec::Values expect;
    const long long bad = vec::check_vectors(f, &expect);
    if (bad < -1 || bad >= static_cast<long long>(f.file.vectors.size())) std::abort();
    if (bad >= 0) {
      if (expect.size() != l.size() || expect == f.file.vectors[std::size_t(bad)]) std::abort();
      (void)vec::pack(l, expect);  // throws std::invalid_argument if an output does not fit
    }
  } catch (const vec::VectorFileError&) {
    // Expected: a malformed sidecar or vector file, or a vector outside the unit's domain.
  } catch (const fxr::ConfigError&) {
    // Expected: a precision block the model refuses.
  }
  return 0;
}
