// Layering: the model's #include graph against the layer order declared in model/layers.txt
// (docs/architecture.md, "Layers"). The first test checks the real tree; the others build small
// trees with one known fault each, so that the checker is shown to catch what it claims to.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "layering/layer_check.hpp"

namespace {

namespace fs = std::filesystem;

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v)
    s += "  " + x + "\n";
  return s;
}

TEST(Layering, ModelIncludesFollowTheDeclaredOrder) {
  const std::vector<std::string> v = layering::check_tree(FXR_SOURCE_DIR);
  EXPECT_TRUE(v.empty()) << v.size() << " include edge(s) against model/layers.txt:\n" << joined(v);
}

TEST(Layering, EveryLinkedBlockIsDeclared) {
  const layering::Layers L = layering::read_layers(fs::path(FXR_SOURCE_DIR) / "model/layers.txt");
  ASSERT_TRUE(L.errors.empty()) << joined(L.errors);
  // The folders that hold code are the declared blocks, no more, no fewer.
  for (const char* base : {"model/include/fxr", "model/src"}) {
    for (const auto& e : fs::directory_iterator(fs::path(FXR_SOURCE_DIR) / base)) {
      if (e.is_directory()) {
        EXPECT_TRUE(L.has(e.path().filename().string()))
            << base << "/" << e.path().filename().string() << " is not in model/layers.txt";
      }
    }
  }
  for (const layering::Block& b : L.blocks) {
    const bool code = fs::is_directory(fs::path(FXR_SOURCE_DIR) / "model/include/fxr" / b.name) ||
                      fs::is_directory(fs::path(FXR_SOURCE_DIR) / "model/src" / b.name);
    EXPECT_TRUE(code) << "model/layers.txt declares '" << b.name << "', which has no code";
  }
}

// A scratch tree: files given as path -> contents.
class Tree {
 public:
  explicit Tree(const std::string& name)
      : root_(fs::temp_directory_path() /
              ("fxr_layering_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(root_);
  }
  ~Tree() { fs::remove_all(root_); }
  void file(const std::string& rel, const std::string& text) {
    const fs::path p = root_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  std::vector<std::string> check() const { return layering::check_tree(root_); }

 private:
  fs::path root_;
};

const char* kLayers =
    "# test order\n"
    "low: | fixedpoint\n"
    "mid: low | glm::glm\n"
    "high: mid\n";

TEST(Layering, CatchesAnEdgeAgainstTheOrder) {
  Tree t("edge");
  t.file("model/layers.txt", kLayers);
  t.file("model/include/fxr/low/low.hpp", "#pragma once\n#include \"fixedpoint/core.hpp\"\n");
  t.file("model/include/fxr/mid/mid.hpp", "#pragma once\n#include \"fxr/low/low.hpp\"\n");
  t.file("model/include/fxr/high/high.hpp",
         "#include \"fxr/mid/mid.hpp\"\n#include \"fxr/low/low.hpp\"\n");
  EXPECT_TRUE(t.check().empty()) << joined(t.check());  // downward and transitive: allowed
  // The edge against the order: low includes high.
  t.file("model/src/low/low.cpp",
         "#include \"fxr/low/low.hpp\"\n\n#include \"fxr/high/high.hpp\"\n");
  const std::vector<std::string> v = t.check();
  ASSERT_EQ(v.size(), 1u) << joined(v);
  EXPECT_EQ(v[0].rfind("model/src/low/low.cpp:3: block 'low' includes \"fxr/high/high.hpp\"", 0),
            0u)
      << v[0];
}

TEST(Layering, CatchesAnUndeclaredLibraryAndAPrivateHeader) {
  Tree t("lib");
  t.file("model/layers.txt", kLayers);
  t.file("model/src/mid/mid.cpp", "#include <glm/glm.hpp>\n#include \"private.hpp\"\n");
  t.file("model/src/mid/private.hpp", "#pragma once\n");
  t.file("model/src/high/high.cpp", "#include <glm/vec3.hpp>\n");  // glm through mid: allowed
  EXPECT_TRUE(t.check().empty()) << joined(t.check());
  t.file("model/src/low/low.cpp", "#include <glm/glm.hpp>\n");
  t.file("model/src/high/uses_private.cpp", "#include \"mid/private.hpp\"\n");
  const std::vector<std::string> v = t.check();
  ASSERT_EQ(v.size(), 2u) << joined(v);
  EXPECT_NE(v[0].find("private header of block 'mid'"), std::string::npos) << v[0];
  EXPECT_NE(v[1].find("of glm::glm, which 'low' does not declare"), std::string::npos) << v[1];
}

TEST(Layering, CatchesADeclarationOutOfOrderAndAnUndeclaredFolder) {
  Tree t("order");
  t.file("model/layers.txt", "low: high\nhigh:\n");
  t.file("model/src/other/x.cpp", "int x;\n");
  const std::vector<std::string> v = t.check();
  ASSERT_EQ(v.size(), 2u) << joined(v);
  EXPECT_NE(v[0].find("model/layers.txt:1: block 'low' uses 'high', which is not declared on an "
                      "earlier line"),
            std::string::npos)
      << v[0];
  EXPECT_NE(v[1].find("model/src/other/x.cpp:1: folder of block 'other'"), std::string::npos)
      << v[1];
}

}  // namespace
