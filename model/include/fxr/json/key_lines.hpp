// Key paths of a JSON text and the lines they are on, so that configuration errors (scene,
// timing) can name the line of the offending key. A position scan over text that nlohmann::json has
// already accepted: it records, for every value, the line of its key (object members) or of its
// first character (array elements, the root), and refuses duplicate keys (which nlohmann would
// silently merge).
#pragma once

#include <cstddef>
#include <string>
#include <unordered_map>

namespace fxr::jsonr {

// "a.b" / "a[3]" from a parent path and a key / index ("" is the root).
std::string child_path(const std::string& parent, const std::string& key);
std::string index_path(const std::string& parent, std::size_t index);

class KeyLines {
 public:
  // Throws ConfigError naming the key path and line of a duplicate key.
  static KeyLines scan(const std::string& text, const std::string& source);
  // Line (1-based) of `path`, or of its nearest ancestor that is in the text; 0 when none is.
  int line_of(std::string path) const;
  bool contains(const std::string& path) const { return lines_.count(path) != 0; }

 private:
  std::unordered_map<std::string, int> lines_;
};

// The parent of a key path ("a.b[2]" -> "a.b", "a.b" -> "a", "a" -> ""), for a non-empty path.
std::string parent_path(const std::string& path);

}  // namespace fxr::jsonr
