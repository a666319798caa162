// The outputs of one run as one transaction (fxr/io/output_set.hpp): temporaries beside the
// destinations, all renamed on commit, all removed otherwise; backups by hard link so that a
// commit failing half-way puts back what it had replaced.
#include "fxr/io/output_set.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fxr/common/errors.hpp"

namespace fxr {
namespace {

namespace fs = std::filesystem;

std::string errno_text(int e) {
  return std::strerror(e);
}

// `dir/.NAME<tag>XXXXXX<ext>` created empty with mode 0644 (mkstemps: a unique name); returns
// the name. `ext` is kept at the end so that writers choosing a format by extension see it.
std::string make_unique_file(const fs::path& dest, const std::string& tag, const std::string& ext,
                             int* error) {
  std::string name(1, '.');  // built by appends: GCC 12 warns falsely on "." + string&&
  name += dest.filename().string();
  name += tag;
  name += "XXXXXX";
  name += ext;
  const fs::path dir = dest.parent_path();
  const std::string templ = (dir.empty() ? fs::path(name) : dir / name).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int fd = ::mkstemps(buf.data(), int(ext.size()));
  if (fd < 0) {
    *error = errno;
    return {};
  }
  ::fchmod(fd, 0644);
  ::close(fd);
  return std::string(buf.data());
}

void remove_quietly(const std::string& path) {
  if (!path.empty()) ::unlink(path.c_str());
}

// The same path however it is spelled (for the duplicate check of destinations not yet there).
std::string normal_key(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  return (ec ? fs::path(path) : abs).lexically_normal().string();
}

}  // namespace

OutputError::OutputError(const std::string& path, const std::string& why)
    : std::runtime_error("cannot write '" + path + "': " + why), path_(path) {}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (!fs::exists(a, ec) || !fs::exists(b, ec)) return false;
  const bool same = fs::equivalent(a, b, ec);
  return same && !ec;
}

void refuse_overwriting_inputs(const std::vector<std::string>& inputs,
                               const std::vector<std::string>& outputs) {
  for (const std::string& out : outputs)
    for (const std::string& in : inputs)
      if (same_file(out, in))
        throw ConfigError(out, "the output is the same file as the input '" + in +
                                   "' (refusing to overwrite an input)");
}

OutputSet::OutputSet(std::vector<std::string> inputs) : inputs_(std::move(inputs)) {}

OutputSet::~OutputSet() {
  abort();
}

void OutputSet::check_open() const {
  if (state_ != State::Open)
    throw InternalError(std::string("OutputSet used after ") +
                        (state_ == State::Committed ? "commit()" : "a failure"));
}

void OutputSet::make_directories(const std::string& dir) {
  check_open();
  if (dir.empty()) return;
  try {
    std::vector<std::string> missing;  // innermost first
    std::error_code ec;
    fs::path start = fs::path(dir).lexically_normal();
    if (start.filename().empty()) start = start.parent_path();  // "out/" names "out"
    for (fs::path p = start; !p.empty() && p != p.root_path(); p = p.parent_path()) {
      if (fs::exists(fs::symlink_status(p, ec))) break;
      missing.push_back(p.string());
      if (!p.has_parent_path()) break;
    }
    if (!fs::is_directory(start, ec)) {
      if (fs::exists(fs::symlink_status(start, ec)))
        throw OutputError(dir, "it exists and is not a directory");
      // Recorded first: a creation failing half-way is undone by abort() too.
      for (auto it = missing.rbegin(); it != missing.rend(); ++it)
        created_dirs_.push_back(*it);
      fs::create_directories(start, ec);
      if (ec) throw OutputError(dir, ec.message());
    }
  } catch (...) {
    abort();
    throw;
  }
}

// The destination as a file system object: what can be replaced by a rename.
void OutputSet::check_destination(const std::string& path) const {
  const fs::path p(path);
  if (p.filename().empty() || p.filename() == "." || p.filename() == "..")
    throw OutputError(path, "not a file name");
  std::error_code ec;
  const fs::path dir = p.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw OutputError(path, fs::exists(fs::symlink_status(dir, ec))
                                ? "'" + dir.string() + "' is not a directory"
                                : "the directory '" + dir.string() + "' does not exist");
  const fs::file_status st = fs::status(p, ec);  // through a symbolic link
  if (!fs::exists(st)) return;
  if (fs::is_directory(st)) throw OutputError(path, "it is a directory");
  if (!fs::is_regular_file(st)) throw OutputError(path, "it exists and is not a regular file");
  if (::access(path.c_str(), W_OK) != 0) throw OutputError(path, errno_text(errno));
}

void OutputSet::check(const std::string& path) const {
  refuse_overwriting_inputs(inputs_, {path});
  check_destination(path);
}

std::string OutputSet::create_temp(const std::string& path) {
  const fs::path p(path);
  int err = 0;
  pending_tmp_ = make_unique_file(p, ".tmp-", p.extension().string(), &err);
  if (pending_tmp_.empty()) throw OutputError(path, errno_text(err));
  return pending_tmp_;
}

void OutputSet::finish_stage(const std::string& path, const std::string& tmp) {
  entries_.push_back({path, tmp});
  pending_tmp_.clear();
}

void OutputSet::stage(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  stage_by_name(path, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    if (!os) throw OutputError(path, "cannot open '" + tmp + "'");
    writer(os);
    os.flush();
    if (!os) throw OutputError(path, "write failed");
    os.close();
    if (!os) throw OutputError(path, "close failed");
  });
}

void OutputSet::stage_by_name(const std::string& path,
                              const std::function<void(const std::string&)>& writer) {
  check_open();
  try {
    const std::string key = normal_key(path);
    for (const Entry& e : entries_)
      if (normal_key(e.path) == key)
        throw InternalError("OutputSet: '" + path + "' staged twice (as '" + e.path + "')");
    check(path);
    const std::string tmp = create_temp(path);
    writer(tmp);
    finish_stage(path, tmp);
  } catch (...) {
    abort();
    throw;
  }
}

void OutputSet::commit() {
  check_open();
  struct Step {
    bool existed = false;
    std::string backup;  // empty: none (the destination was new, or link(2) was refused)
  };
  std::vector<Step> steps(entries_.size());
  auto drop_backups = [&] {
    for (Step& s : steps) {
      remove_quietly(s.backup);
      s.backup.clear();
    }
  };
  try {
    // 1. Every destination is still replaceable, beside its temporary.
    for (const Entry& e : entries_) {
      if (fs::path(e.tmp).parent_path() != fs::path(e.path).parent_path())
        throw InternalError("OutputSet: temporary '" + e.tmp + "' is not beside '" + e.path + "'");
      check_destination(e.path);
    }
    // 2. A hard link to each destination that exists, to put it back if a later rename fails.
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      std::error_code ec;
      steps[i].existed = fs::exists(fs::symlink_status(entries_[i].path, ec));
      if (!steps[i].existed) continue;
      for (int attempt = 0; attempt < 8 && steps[i].backup.empty(); ++attempt) {
        int err = 0;
        std::string name = make_unique_file(entries_[i].path, ".old-", "", &err);
        if (name.empty()) break;
        ::unlink(name.c_str());  // the name is reserved; the link takes it
        if (::link(entries_[i].path.c_str(), name.c_str()) == 0) {
          steps[i].backup = name;
        } else if (errno != EEXIST) {
          break;  // no hard links here: this destination cannot be restored
        }
      }
    }
  } catch (...) {
    drop_backups();
    abort();
    throw;
  }
  // 3. The renames, in staging order.
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (::rename(entries_[i].tmp.c_str(), entries_[i].path.c_str()) == 0) continue;
    const int err = errno;
    std::string notes;
    for (std::size_t j = i; j-- > 0;) {
      const Entry& e = entries_[j];
      if (!steps[j].backup.empty()) {
        if (::rename(steps[j].backup.c_str(), e.path.c_str()) == 0) {
          steps[j].backup.clear();
        } else {
          notes += "; '" + e.path + "' could not be restored (its previous version is '" +
                   steps[j].backup + "')";
          steps[j].backup.clear();  // keep it: it is the only copy
        }
      } else {
        ::unlink(e.path.c_str());
        if (steps[j].existed)
          notes += "; '" + e.path + "' was removed (its previous version could not be kept)";
      }
      entries_[j].tmp.clear();  // renamed: nothing left under that name
    }
    drop_backups();
    abort();
    throw OutputError(entries_[i].path, "rename from '" + entries_[i].tmp +
                                            "' failed: " + errno_text(err) +
                                            "; no output of this run was kept" + notes);
  }
  drop_backups();
  state_ = State::Committed;
}

void OutputSet::abort() noexcept {
  if (state_ != State::Open) return;
  state_ = State::Aborted;
  remove_quietly(pending_tmp_);
  pending_tmp_.clear();
  for (const Entry& e : entries_)
    remove_quietly(e.tmp);
  for (auto it = created_dirs_.rbegin(); it != created_dirs_.rend(); ++it)
    ::rmdir(it->c_str());  // only when empty
}

std::vector<std::string> OutputSet::destinations() const {
  std::vector<std::string> v;
  for (const Entry& e : entries_)
    v.push_back(e.path);
  return v;
}

}  // namespace fxr
