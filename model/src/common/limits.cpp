// The allocation bounds (fxr/common/limits.hpp).
#include "fxr/common/limits.hpp"

#include "fxr/common/input_file.hpp"

namespace fxr {

std::string buffer_excess(std::uint64_t bytes) {
  if (bytes <= kMaxBufferBytes) return "";
  return "needs " + bytes_str(bytes) + " of buffers, more than the limit of " +
         bytes_str(kMaxBufferBytes);
}

}  // namespace fxr
