// Atomic file writing (fxr/io/atomic_file.hpp): temporary beside the destination, rename when
// complete, remove on failure.
#include "fxr/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace fxr {
namespace {

namespace fs = std::filesystem;

std::runtime_error write_error(const std::string& path, const std::string& why) {
  return std::runtime_error("cannot write '" + path + "': " + why);
}

// Creates the empty temporary file (unique name, mode 0644) and returns its name.
std::string create_temp(const std::string& path) {
  const fs::path p(path);
  if (p.filename().empty()) throw write_error(path, "not a file name");
  const std::string ext = p.extension().string();
  const fs::path dir = p.parent_path();
  std::string name(1, '.');  // built by appends: GCC 12 warns falsely on "." + string&&
  name += p.filename().string();
  name += ".tmp-XXXXXX";
  name += ext;
  const std::string templ = (dir.empty() ? fs::path(name) : dir / name).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int fd = ::mkstemps(buf.data(), int(ext.size()));
  if (fd < 0) throw write_error(path, std::strerror(errno));
  ::fchmod(fd, 0644);
  ::close(fd);
  return std::string(buf.data());
}

// Removes the temporary unless commit() renamed it into place.
class TempFile {
 public:
  explicit TempFile(const std::string& path) : path_(path), tmp_(create_temp(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!committed_) {
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  const std::string& name() const { return tmp_; }
  void commit() {
    std::error_code ec;
    fs::rename(tmp_, path_, ec);
    if (ec) throw write_error(path_, "rename from '" + tmp_ + "' failed: " + ec.message());
    committed_ = true;
  }

 private:
  std::string path_, tmp_;
  bool committed_ = false;
};

}  // namespace

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  TempFile tmp(path);
  {
    std::ofstream os(tmp.name(), std::ios::binary | std::ios::trunc);
    if (!os) throw write_error(path, "cannot open '" + tmp.name() + "'");
    writer(os);
    os.flush();
    if (!os) throw write_error(path, "write failed");
    os.close();
    if (!os) throw write_error(path, "close failed");
  }
  tmp.commit();
}

void write_file_atomic_by_name(const std::string& path,
                               const std::function<void(const std::string&)>& writer) {
  TempFile tmp(path);
  writer(tmp.name());
  tmp.commit();
}

}  // namespace fxr
