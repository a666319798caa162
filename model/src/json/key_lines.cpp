// Position scan of a JSON text: key path -> line (see fxr/json/key_lines.hpp). The text has already
// been accepted by nlohmann::json, so the scan only follows the structure; it decodes keys the way
// nlohmann does for the escapes a key name can reasonably hold.
#include "fxr/json/key_lines.hpp"

#include "fxr/common/input_file.hpp"
#include "fxr/common/precision.hpp"

namespace fxr::jsonr {

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string index_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string parent_path(const std::string& path) {
  const auto cut = path.find_last_of(".[");
  return cut == std::string::npos ? std::string() : path.substr(0, cut);
}

namespace {

constexpr int kMaxDepth = 256;

class Scanner {
 public:
  Scanner(const std::string& text, const std::string& source,
          std::unordered_map<std::string, int>& lines)
      : s_(text), source_(source), lines_(lines) {}

  void run() {
    skip_ws();
    lines_[""] = line_;
    value("", 0);
  }

 private:
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }

  void skip_ws() {
    while (i_ < s_.size() &&
           (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) {
      if (s_[i_] == '\n') ++line_;
      ++i_;
    }
  }

  static int hex(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  }

  std::string string() {  // at the opening quote
    ++i_;
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c != '\\') {
        out += c;
        continue;
      }
      c = peek();
      ++i_;
      switch (c) {
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'u': {
          unsigned cp = 0;
          for (int k = 0; k < 4 && i_ < s_.size(); ++k)
            cp = cp * 16 + unsigned(hex(s_[i_++]));
          if (cp < 0x80) {
            out += char(cp);
          } else if (cp < 0x800) {
            out += char(0xC0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3F));
          } else {  // surrogate pairs are not decoded: such a key's line falls back to its parent
            out += char(0xE0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
          }
          break;
        }
        default:
          out += c;  // \" \\ \/
      }
    }
    ++i_;  // closing quote
    return out;
  }

  void value(const std::string& path, int depth) {
    if (depth > kMaxDepth) {
      throw ConfigError(path, "nesting deeper than " + std::to_string(kMaxDepth) + " levels (" +
                                  source_ + ", line " + std::to_string(line_) + ")");
    }
    skip_ws();
    const char c = peek();
    if (c == '{') {
      ++i_;
      std::unordered_map<std::string, int> seen;
      skip_ws();
      if (peek() == '}') {
        ++i_;
        return;
      }
      while (i_ < s_.size()) {
        skip_ws();
        const int key_line = line_;
        const std::string key = string();
        const std::string p = child_path(path, key);
        if (auto [it, fresh] = seen.emplace(key, key_line); !fresh) {
          throw ConfigError(printable(p, 512), "duplicate key '" + printable(key) +
                                                   "', first given at line " +
                                                   std::to_string(it->second) + " (" + source_ +
                                                   ", line " + std::to_string(key_line) + ")");
        }
        lines_[p] = key_line;
        skip_ws();
        ++i_;  // ':'
        value(p, depth + 1);
        skip_ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        ++i_;  // '}'
        return;
      }
    } else if (c == '[') {
      ++i_;
      skip_ws();
      if (peek() == ']') {
        ++i_;
        return;
      }
      for (std::size_t k = 0; i_ < s_.size(); ++k) {
        skip_ws();
        const std::string p = index_path(path, k);
        lines_[p] = line_;
        value(p, depth + 1);
        skip_ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        ++i_;  // ']'
        return;
      }
    } else if (c == '"') {
      string();
    } else {  // number, true, false, null
      while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != ']' && s_[i_] != '}' && s_[i_] != ' ' &&
             s_[i_] != '\t' && s_[i_] != '\n' && s_[i_] != '\r')
        ++i_;
    }
  }

  const std::string& s_;
  const std::string& source_;
  std::unordered_map<std::string, int>& lines_;
  std::size_t i_ = 0;
  int line_ = 1;
};

}  // namespace

KeyLines KeyLines::scan(const std::string& text, const std::string& source) {
  KeyLines k;
  Scanner(text, source, k.lines_).run();
  return k;
}

int KeyLines::line_of(std::string path) const {
  while (true) {
    if (auto it = lines_.find(path); it != lines_.end()) return it->second;
    if (path.empty()) return 0;
    path = parent_path(path);
  }
}

}  // namespace fxr::jsonr
