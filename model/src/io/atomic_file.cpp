// Atomic file writing (fxr/io/atomic_file.hpp): one file as a transaction of its own
// (fxr/io/output_set.hpp).
#include "fxr/io/atomic_file.hpp"

#include "fxr/io/output_set.hpp"

namespace fxr {

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  OutputSet out;
  out.stage(path, writer);
  out.commit();
}

void write_file_atomic_by_name(const std::string& path,
                               const std::function<void(const std::string&)>& writer) {
  OutputSet out;
  out.stage_by_name(path, writer);
  out.commit();
}

}  // namespace fxr
