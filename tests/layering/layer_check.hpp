// The layering checker: reads model/layers.txt (the blocks in layer order, what each uses) and
// every #include of the model's blocks, and lists each edge the declaration does not allow.
// Used by layering_test.cpp on the real tree and on small synthetic trees (so that the checker
// itself is shown to catch an edge against the order).
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace layering {

namespace fs = std::filesystem;

struct Block {
  std::string name;
  std::vector<std::string> uses;  // blocks
  std::vector<std::string> libs;  // other libraries (CMake target names)
  int line = 0;
};

struct Layers {
  std::vector<Block> blocks;                             // in file order
  std::map<std::string, std::set<std::string>> reach;    // block -> itself and all it uses
  std::map<std::string, std::set<std::string>> libs_of;  // block -> libraries, transitively
  std::vector<std::string> errors;                       // malformed declaration
  bool has(const std::string& b) const { return reach.count(b) != 0; }
};

inline std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;)
    out.push_back(w);
  return out;
}

// Parses the declaration; every use must name a block declared on an earlier line.
inline Layers read_layers(const fs::path& file) {
  Layers L;
  std::ifstream in(file);
  if (!in) {
    L.errors.push_back(file.string() + ": cannot open");
    return L;
  }
  std::string line;
  int n = 0;
  const std::regex decl(R"(^([a-z_]+):([^|]*)(\|(.*))?$)");
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::smatch m;
    const std::string where = "model/layers.txt:" + std::to_string(n) + ": ";
    if (!std::regex_match(line, m, decl)) {
      L.errors.push_back(where + "expected 'BLOCK: BLOCKS | LIBRARIES', got '" + line + "'");
      continue;
    }
    Block b{m[1], words(m[2]), words(m[4]), n};
    if (L.has(b.name)) {
      L.errors.push_back(where + "block '" + b.name + "' declared twice");
      continue;
    }
    std::set<std::string> reach{b.name};
    std::set<std::string> libs(b.libs.begin(), b.libs.end());
    for (const std::string& u : b.uses) {
      if (!L.has(u)) {
        L.errors.push_back(where + "block '" + b.name + "' uses '" + u +
                           "', which is not declared on an earlier line (the file is the layer "
                           "order)");
        continue;
      }
      reach.insert(L.reach[u].begin(), L.reach[u].end());
      libs.insert(L.libs_of[u].begin(), L.libs_of[u].end());
    }
    L.reach[b.name] = reach;
    L.libs_of[b.name] = libs;
    L.blocks.push_back(b);
  }
  return L;
}

// The library an include belongs to (by its path), or "" for none of the tracked ones.
inline std::string library_of(const std::string& inc) {
  static const std::vector<std::pair<std::string, std::string>> prefixes = {
      {"glm/", "glm::glm"},
      {"nlohmann/", "nlohmann_json::nlohmann_json"},
      {"OpenImageIO/", "OpenImageIO::OpenImageIO"},
      {"tiny_obj_loader.h", "tinyobjloader::tinyobjloader"},
      {"CLI/", "CLI11::CLI11"},
      {"fixedpoint/", "fixedpoint"},
  };
  for (const auto& [prefix, lib] : prefixes)
    if (inc.rfind(prefix, 0) == 0) return lib;
  return "";
}

// Every violation in the tree under `root` (which holds model/layers.txt, model/include/fxr/,
// model/src/), as "FILE:LINE: reason" with FILE relative to root.
inline std::vector<std::string> check_tree(const fs::path& root) {
  const Layers L = read_layers(root / "model/layers.txt");
  std::vector<std::string> out = L.errors;
  const fs::path inc_root = root / "model/include/fxr", src_root = root / "model/src";
  std::set<std::string> src_blocks;
  if (fs::is_directory(src_root))
    for (const auto& e : fs::directory_iterator(src_root))
      if (e.is_directory()) src_blocks.insert(e.path().filename().string());

  const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^">]+)[">])");
  auto scan_block_dir = [&](const std::string& block, const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      const std::string rel = fs::relative(f, root).generic_string();
      if (!L.has(block)) {
        out.push_back(rel + ":1: folder of block '" + block +
                      "', which model/layers.txt does not declare");
        continue;
      }
      const std::set<std::string>& reach = L.reach.at(block);
      const std::set<std::string>& libs = L.libs_of.at(block);
      std::ifstream in(f);
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        std::smatch m;
        if (!std::regex_search(line, m, include_re)) continue;
        const bool angle = m[1] == "<";
        const std::string inc = m[2];
        const std::string at = rel + ":" + std::to_string(n) + ": ";
        if (!angle && inc.rfind("fxr/", 0) == 0) {
          const std::string::size_type slash = inc.find('/', 4);
          const std::string target = inc.substr(4, slash == std::string::npos ? 0 : slash - 4);
          if (target.empty()) continue;
          if (!reach.count(target)) {
            out.push_back(at + "block '" + block + "' includes \"" + inc + "\", but '" + block +
                          "' does not use '" + target + "' (model/layers.txt)");
          }
          continue;
        }
        const std::string lib = library_of(inc);
        if (!lib.empty()) {
          if (!libs.count(lib)) {
            out.push_back(at + "block '" + block + "' includes " + (angle ? "<" : "\"") + inc +
                          (angle ? ">" : "\"") + " of " + lib + ", which '" + block +
                          "' does not declare (model/layers.txt)");
          }
          continue;
        }
        // "OTHER/x.hpp" with OTHER a block's source folder: another block's private header.
        if (!angle) {
          const std::string::size_type slash = inc.find('/');
          if (slash != std::string::npos) {
            const std::string dir0 = inc.substr(0, slash);
            if (src_blocks.count(dir0) && dir0 != block) {
              out.push_back(at + "block '" + block + "' includes \"" + inc +
                            "\", a private header of block '" + dir0 +
                            "' (move what is shared to a public header)");
            }
          }
        }
      }
    }
  };
  for (const fs::path& base : {inc_root, src_root}) {
    if (!fs::is_directory(base)) continue;
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(base))
      if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& d : dirs)
      scan_block_dir(d.filename().string(), d);
  }
  return out;
}

}  // namespace layering
