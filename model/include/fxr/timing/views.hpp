// fxr/timing/views.hpp — files people open to look at a frame's timing (docs/timing.md, "Traces"),
// built from a FrameRecording (run_timing(cfg, trace, &rec)):
//   - ChromeTrace: Chrome trace-event JSON (Perfetto, chrome://tracing): one track per stage with
//     a slice per maximal run of busy / stalled / starved / memory cycles, a counter per FIFO's
//     occupancy, with a memory system a counter per cache's hit rate and one of the memory's
//     bandwidth use (each over kMemoryCounterBins bins of the window), a track of the passes;
//     1 us of trace time = 1 cycle;
//   - Pipeview: a Kanata log (Konata): each triangle (or quad) as an instruction moving through
//     the stages, stalls on lane 1;
//   - utilization_csv: per window of N cycles, per stage the fractions busy / stalled / starved
//     (and stalled on memory), and the memory's bandwidth use, with a memory system.
// Everything is integers and fixed formatting: the same recording gives the same bytes.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "fxr/timing/timing.hpp"

namespace fxr::timing {

// Cycles [first, last) of the frame.
struct CycleWindow {
  std::uint64_t first = 0, last = UINT64_MAX;
};

// Refused above these (the CLI names the option and suggests a window): about 80 bytes an event,
// 20 bytes a Kanata line, 100 bytes a CSV row per stage.
inline constexpr std::uint64_t kMaxTraceEvents = 4'000'000;
inline constexpr std::uint64_t kMaxPipeviewLines = 20'000'000;
inline constexpr std::uint64_t kMaxUtilizationRows = 1'000'000;
inline constexpr std::uint64_t kMemoryCounterBins = 256;

// One stage over the whole frame (the passes back to back; a pass without the stage: idle, its
// FIFO empty).
struct StageTimeline {
  std::string name;
  int fifo_depth = 0;            // the deepest of the passes (0: no FIFO in any pass)
  std::vector<StateRun> runs;    // maximal runs covering [0, frame cycles)
  std::vector<FifoSample> fifo;  // from cycle 0, one sample per change (empty: no FIFO)
};
std::vector<StageTimeline> frame_timelines(const TimingReport& rep, const FrameRecording& rec);

class ChromeTrace {
 public:
  // `title` names the process (e.g. the scene's path). The window is clipped to the frame.
  ChromeTrace(const TimingReport& rep, const FrameRecording& rec, CycleWindow window,
              const std::string& title);
  std::uint64_t events() const;  // every event the file holds, metadata included
  void write(std::ostream& os) const;

 private:
  struct Event {
    std::uint64_t ts, dur_or_value;
    std::uint32_t track;  // X: 0 passes, 1 + stage; C: the stage
    char ph;              // 'X' or 'C'
    std::uint8_t state;   // X: StageState or the pass index
  };
  std::string title_;
  CycleWindow window_;
  double clock_mhz_ = 0;
  std::vector<std::string> stages_, passes_, counters_, counter_arg_;
  std::vector<Event> events_;
  void memory_counters(const TimingReport& rep, const FrameRecording& rec);
};

enum class PipeviewUnit { Triangle, Quad };

class Pipeview {
 public:
  // Instructions whose lifetime meets the window, each written whole.
  Pipeview(const TimingReport& rep, const FrameRecording& rec, CycleWindow window,
           PipeviewUnit unit);
  std::uint64_t instructions() const { return instructions_; }
  std::uint64_t lines() const;  // the file's, header and cycle commands included
  void write(std::ostream& os) const;

 private:
  struct Line {
    std::uint64_t cycle;
    std::uint32_t order;  // within a cycle: I, L, E, S, R; then the instruction
    std::uint64_t id;
    std::string text;  // without the trailing newline
  };
  std::uint64_t instructions_ = 0;
  std::vector<Line> lines_;
};

// "first_cycle,cycles,STAGE.busy,STAGE.stalled,STAGE.starved,..." then one row per window of
// `window` cycles (the last may be shorter): the fractions of its cycles, 6 decimals. With a
// memory system also STAGE.memory per stage and a last column memory.bandwidth: the bytes whose
// transfer ended in the window over bytes_per_cycle * its cycles.
std::uint64_t utilization_rows(const TimingReport& rep, std::uint64_t window);
void write_utilization_csv(std::ostream& os, const TimingReport& rep, const FrameRecording& rec,
                           std::uint64_t window);

}  // namespace fxr::timing
