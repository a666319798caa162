// fxr/io/output_set.hpp — the outputs of one run as one transaction (docs/outputs.md, "Atomic
// writing"): every file is written to a temporary beside its destination (stage), and only when
// all of them are complete are they renamed into place (commit); an OutputSet destroyed without a
// commit, or one whose staging or commit failed, removes every temporary and every directory it
// created, so a failed run leaves none of its outputs and keeps every previous file.
//
//   OutputSet out({scene_path});                 // the run's inputs: never a destination
//   out.make_directories("out");
//   out.stage("out/a.json", [&](std::ostream& os) { os << text; });
//   out.stage_by_name("out/a.png", [&](const std::string& tmp) { /* write tmp */ });
//   out.commit();                                // all renamed, or none left (below)
//
// Guarantee of commit(): before the first rename every destination is checked again (not a
// directory or another non-regular file, writable when it exists, in the same directory as its
// temporary, so each rename(2) is atomic and cannot fail with EXDEV), and every destination that
// exists is hard-linked to a hidden backup `.NAME.old-XXXXXX` beside it. If a rename still fails
// (the directory vanished, the temporary was removed by someone else, an I/O error), the
// destinations already renamed in this commit are put back: a replaced file is restored from its
// backup (rename(2), atomic), a new one is removed; then the remaining temporaries and all
// backups are removed and OutputError is thrown naming the destination that failed. On a file
// system without hard links (link(2) refused) a replaced destination cannot be restored: it is
// removed instead, and the error says so. What a crash or a signal during commit can leave: a
// mix of new and previous files, hidden `.NAME.tmp-*` / `.NAME.old-*` files; never a partial
// file under a destination's name.
#pragma once

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fxr {

// An output that cannot be written (exit status 1 in the commands). The message names the
// destination: "cannot write 'PATH': reason".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& why);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// True when `a` and `b` both exist and are the same file (std::filesystem::equivalent: the same
// device and inode, through symbolic links, hard links and any spelling of the path).
bool same_file(const std::string& a, const std::string& b);

// Throws ConfigError (bad input, exit status 2) naming both when some output is one of the
// inputs: "OUTPUT: output 'OUTPUT' is the input 'INPUT' (refusing to overwrite an input)".
void refuse_overwriting_inputs(const std::vector<std::string>& inputs,
                               const std::vector<std::string>& outputs);

class OutputSet {
 public:
  // `inputs`: the files the run reads; staging one of them (same_file) throws ConfigError.
  explicit OutputSet(std::vector<std::string> inputs = {});
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();  // without a successful commit(): abort()

  // Creates `dir` and its missing parents; the ones created here are removed again (when empty)
  // if the set is not committed. Throws OutputError naming the directory.
  void make_directories(const std::string& dir);

  // Writes the contents of `path` to a new temporary `.NAME.tmp-XXXXXX.EXT` beside it (mode
  // 0644; EXT the destination's extension, so that writers choosing a format by extension see
  // it). Refused before anything is written: a destination that is an input (ConfigError), a
  // directory or another non-regular file, an existing file that is not writable, a missing
  // directory (OutputError). Any failure — those, the writer throwing (its exception propagates
  // unchanged), a stream error after flush or close — aborts the whole set first: nothing of it
  // is left. Staging the same destination twice is an InternalError.
  void stage(const std::string& path, const std::function<void(std::ostream&)>& writer);
  // For libraries that write by file name (OpenImageIO, the FST writer): writer(tmp) must write
  // the complete file at `tmp` (it exists, empty, and may be overwritten).
  void stage_by_name(const std::string& path,
                     const std::function<void(const std::string& tmp)>& writer);

  // The checks stage() makes before writing `path`, without staging it (for a command to refuse
  // an output before a long computation): throws ConfigError (an input) or OutputError.
  void check(const std::string& path) const;

  // Renames every temporary over its destination, in staging order (guarantee above). Throws
  // OutputError; afterwards the set is spent either way (staging again is an InternalError).
  void commit();

  // Removes every temporary and the directories make_directories() created (if empty). Called by
  // the destructor; harmless after commit() (it then does nothing).
  void abort() noexcept;

  // The destinations staged so far, in order.
  std::vector<std::string> destinations() const;
  bool committed() const { return state_ == State::Committed; }

 private:
  struct Entry {
    std::string path, tmp;
  };
  enum class State { Open, Committed, Aborted };

  void check_open() const;
  void check_destination(const std::string& path) const;  // the file system checks of check()
  std::string create_temp(const std::string& path);       // registers it; throws OutputError
  void finish_stage(const std::string& path, const std::string& tmp);

  std::vector<std::string> inputs_;
  std::vector<Entry> entries_;
  std::string pending_tmp_;                // the temporary of the stage in progress
  std::vector<std::string> created_dirs_;  // outermost first
  State state_ = State::Open;
};

}  // namespace fxr
