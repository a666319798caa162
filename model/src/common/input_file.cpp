// The bounded input reader (fxr/common/input_file.hpp). POSIX: the file is opened without
// blocking (a FIFO with no writer would block open() forever) and judged by fstat() on the open
// descriptor, so what is checked is what is read.
#include "fxr/common/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>

#include "fxr/common/errors.hpp"

namespace fxr {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw ConfigError("", path + ": " + why);
}

std::string kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a pipe";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

void check_stat(const std::string& path, const struct stat& st, const InputKind& kind) {
  if (!S_ISREG(st.st_mode)) {
    fail(path, "is " + kind_of(st.st_mode) + ", not a regular file; " + kind.what +
                   " is read from a regular file only");
  }
  if (std::uint64_t(st.st_size) > kind.limit) {
    fail(path, bytes_str(std::uint64_t(st.st_size)) + ", more than the limit for " + kind.what +
                   ", " + bytes_str(kind.limit));
  }
}

struct Fd {
  int fd;
  ~Fd() { ::close(fd); }
};

}  // namespace

std::string bytes_str(std::uint64_t n) {
  std::string s = std::to_string(n) + " bytes";
  char buf[48];
  if (n >= (std::uint64_t(1) << 30)) {
    std::snprintf(buf, sizeof buf, " (%.4g GiB)", double(n) / double(std::uint64_t(1) << 30));
    s += buf;
  } else if (n >= kMiB) {
    std::snprintf(buf, sizeof buf, " (%.4g MiB)", double(n) / double(kMiB));
    s += buf;
  }
  return s;
}

std::string read_input_file(const std::string& path, const InputKind& kind) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) fail(path, std::string("cannot open: ") + std::strerror(errno));
  const Fd guard{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, std::string("cannot open: ") + std::strerror(errno));
  check_stat(path, st, kind);
  std::string text;
  text.reserve(std::size_t(st.st_size));
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, std::string("read error: ") + std::strerror(errno));
    }
    if (n == 0) break;
    if (text.size() + std::size_t(n) > kind.limit) {
      fail(path, "grew past the limit for " + std::string(kind.what) + ", " +
                     bytes_str(kind.limit) + ", while it was read");
    }
    text.append(buf, std::size_t(n));
  }
  return text;
}

void check_input_file(const std::string& path, const InputKind& kind) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    fail(path, std::string("cannot open: ") + std::strerror(errno));
  check_stat(path, st, kind);
}

void rethrow_as_input_error(const std::string& source) {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    throw ConfigError("", source + ": not enough memory to read it");
  } catch (const std::length_error& e) {
    throw ConfigError("", source + ": too large to read (" + printable(e.what(), 200) + ")");
  } catch (const std::invalid_argument& e) {
    throw ConfigError("", source + ": " + printable(e.what(), 400));
  } catch (const std::out_of_range& e) {
    throw ConfigError("", source + ": " + printable(e.what(), 400));
  }
}

std::size_t nul_line(std::string_view text) {
  const std::size_t at = text.find('\0');
  if (at == std::string_view::npos) return 0;
  std::size_t line = 1;
  for (std::size_t i = 0; i < at; ++i)
    line += text[i] == '\n';
  return line;
}

std::string printable(std::string_view s, std::size_t max) {
  std::string out;
  for (const char ch : s) {
    if (out.size() >= max) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\0':
        out += "\\0";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out;
}

}  // namespace fxr
