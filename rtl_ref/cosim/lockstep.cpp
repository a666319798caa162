// describe() of lockstep.hpp.
#include "lockstep.hpp"

#include <sstream>

namespace fxr::rtl {

std::string describe(const LockstepResult& r) {
  std::ostringstream o;
  o << "sent " << r.sent << ", received " << r.received << ", mismatches " << r.mismatches << ", "
    << r.cycles << " cycles";
  if (r.received > 0) o << ", latency " << r.latency_min << ".." << r.latency_max;
  if (r.hang) o << ", HANG (no handshake for too long)";
  if (r.first) {
    o << "\nfirst mismatch: transaction " << r.first->index << " at cycle " << r.first->cycle
      << "\n  inputs:   " << r.first->input << "\n  expected: " << r.first->expected
      << "\n  actual:   " << r.first->actual;
  }
  if (!r.trace_written.empty()) o << "\nwaveform: " << r.trace_written;
  return o.str();
}

}  // namespace fxr::rtl
