// The outputs of a run as one transaction (fxr/io/output_set.hpp): nothing is in place before
// commit(); a set destroyed without a commit, a failure while staging and a rename failing
// half-way through a commit all leave no file of the run — no destination, no temporary, no
// backup, no directory the set created — and keep every previous file; an output that is an
// input is refused naming both.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "fxr/common/errors.hpp"
#include "fxr/io/atomic_file.hpp"
#include "fxr/io/output_set.hpp"

#include "common/run_cli.hpp"

namespace fxr {
namespace {

namespace fs = std::filesystem;

class OutputSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string t = (fs::temp_directory_path() / "fxr-outset-XXXXXX").string();
    ASSERT_NE(::mkdtemp(t.data()), nullptr);
    dir_ = t;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  void put(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  std::string slurp(const std::string& name) const { return fxr::test::file_bytes(dir_ / name); }
  std::vector<std::string> entries() const { return fxr::test::dir_entries(dir_); }
  std::vector<std::string> hidden() const {
    std::vector<std::string> v;
    for (const std::string& e : entries())
      if (fs::path(e).filename().string().rfind('.', 0) == 0) v.push_back(e);
    return v;
  }
  static std::function<void(std::ostream&)> text(const std::string& s) {
    return [s](std::ostream& os) { os << s; };
  }
  fs::path dir_;
};

using Names = std::vector<std::string>;

TEST_F(OutputSetTest, NothingIsInPlaceBeforeCommitAndEverythingAfter) {
  OutputSet out;
  out.stage(file("a.txt"), text("alpha"));
  out.stage_by_name(file("b.png"), [](const std::string& tmp) {
    EXPECT_EQ(fs::path(tmp).extension(), ".png");  // writers choosing by extension see it
    EXPECT_TRUE(fs::exists(tmp));
    std::ofstream(tmp, std::ios::binary) << "beta";
  });
  EXPECT_FALSE(fs::exists(file("a.txt")));
  EXPECT_FALSE(fs::exists(file("b.png")));
  EXPECT_EQ(hidden().size(), 2u);  // the two temporaries
  EXPECT_EQ(out.destinations(), (Names{file("a.txt"), file("b.png")}));
  out.commit();
  EXPECT_TRUE(out.committed());
  EXPECT_EQ(entries(), (Names{"a.txt", "b.png"}));
  EXPECT_EQ(slurp("a.txt"), "alpha");
  EXPECT_EQ(slurp("b.png"), "beta");
  struct stat st {};
  ASSERT_EQ(::stat(file("a.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST_F(OutputSetTest, CommitReplacesPreviousFilesAndLeavesNoBackup) {
  put("a.txt", "old a");
  put("b.txt", "old b");
  OutputSet out;
  out.stage(file("a.txt"), text("new a"));
  out.stage(file("b.txt"), text("new b"));
  out.commit();
  EXPECT_EQ(entries(), (Names{"a.txt", "b.txt"}));
  EXPECT_EQ(slurp("a.txt"), "new a");
  EXPECT_EQ(slurp("b.txt"), "new b");
}

TEST_F(OutputSetTest, DestroyedWithoutCommitLeavesNothingAndKeepsPreviousFiles) {
  put("a.txt", "previous");
  {
    OutputSet out;
    out.make_directories(file("new/sub"));
    out.stage(file("a.txt"), text("new"));
    out.stage(file("new/sub/b.txt"), text("new"));
    EXPECT_TRUE(fs::is_directory(file("new/sub")));
  }
  EXPECT_EQ(entries(), (Names{"a.txt"}));  // the directories it created are gone too
  EXPECT_EQ(slurp("a.txt"), "previous");
}

TEST_F(OutputSetTest, DirectoriesItCreatedStayAfterCommitAndOthersAreNeverRemoved) {
  fs::create_directories(file("kept"));
  {
    OutputSet out;
    out.make_directories(file("kept/new"));
    out.stage(file("kept/new/x.txt"), text("x"));
  }
  EXPECT_EQ(entries(), (Names{"kept/"}));  // existed before: kept, though empty
  OutputSet out;
  out.make_directories(file("kept/new/"));
  out.stage(file("kept/new/x.txt"), text("x"));
  out.commit();
  EXPECT_EQ(entries(), (Names{"kept/", "kept/new/", "kept/new/x.txt"}));
}

// The destinations a rename cannot replace, refused while staging — before the writer runs —
// with an error naming the destination, and the whole set aborted: the earlier staged file's
// temporary is gone, the previous file kept.
TEST_F(OutputSetTest, UnreplaceableDestinationsAbortTheSetNamingThem) {
  struct Case {
    const char* what;
    std::string name;  // the destination in the test directory
    std::function<void()> prepare;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {"a directory", "d.json", [&] { fs::create_directories(file("d.json")); }, "is a directory"},
      {"a missing directory", "missing/x.json", [] {}, "does not exist"},
      {"a file as directory", "f/x.json", [&] { put("f", "file"); }, "is not a directory"},
      {"a FIFO", "p.raw", [&] { ASSERT_EQ(::mkfifo(file("p.raw").c_str(), 0644), 0); },
       "not a regular file"},
      {"no file name", "d2/", [&] { fs::create_directories(file("d2")); }, "not a file name"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    TearDown();
    SetUp();
    const std::string dest = file(c.name);
    put("first.txt", "previous");
    c.prepare();
    const Names before = entries();
    bool ran = false;
    OutputSet out;
    out.stage(file("first.txt"), text("new"));
    try {
      out.stage(dest, [&](std::ostream& os) {
        ran = true;
        os << "x";
      });
      ADD_FAILURE() << "expected an OutputError";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find(dest), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.reason), std::string::npos) << e.what();
      EXPECT_EQ(e.path(), dest);
    }
    EXPECT_FALSE(ran);
    EXPECT_EQ(entries(), before);  // the first temporary is gone already
    EXPECT_EQ(slurp("first.txt"), "previous");
    EXPECT_THROW(out.stage(file("later.txt"), text("x")), InternalError);  // spent
    EXPECT_THROW(out.commit(), InternalError);
  }
}

TEST_F(OutputSetTest, WriterExceptionPropagatesUnchangedAndAbortsTheSet) {
  struct Boom : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  put("a.txt", "previous");
  OutputSet out;
  out.stage(file("a.txt"), text("new"));
  EXPECT_THROW(out.stage(file("b.txt"),
                         [](std::ostream& os) {
                           os << "half";
                           throw Boom("writer failed");
                         }),
               Boom);
  EXPECT_EQ(entries(), (Names{"a.txt"}));
  EXPECT_EQ(slurp("a.txt"), "previous");
}

// A rename failing half-way through a commit (here: the third temporary removed behind the set's
// back after staging) puts back what the earlier renames replaced and removes what they created.
TEST_F(OutputSetTest, RenameFailingHalfWayRestoresEveryDestination) {
  put("a.txt", "old a");
  put("c.txt", "old c");
  OutputSet out;
  out.stage(file("a.txt"), text("new a"));  // replaces a file
  out.stage(file("b.txt"), text("new b"));  // a new file
  out.stage(file("c.txt"), text("new c"));  // its temporary vanishes
  out.stage(file("d.txt"), text("new d"));
  for (const std::string& h : hidden())
    if (h.rfind(".c.txt.tmp-", 0) == 0) fs::remove(dir_ / h);
  try {
    out.commit();
    FAIL() << "expected an OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), file("c.txt"));
    EXPECT_NE(std::string(e.what()).find("no output of this run was kept"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(entries(), (Names{"a.txt", "c.txt"}));  // no b, d, temporary or backup
  EXPECT_EQ(slurp("a.txt"), "old a");
  EXPECT_EQ(slurp("c.txt"), "old c");
  EXPECT_FALSE(out.committed());
}

// Checked again at commit: a destination that became a directory after staging stops the commit
// before any rename.
TEST_F(OutputSetTest, DestinationThatBecameADirectoryStopsTheCommitBeforeAnyRename) {
  put("a.txt", "old a");
  OutputSet out;
  out.stage(file("a.txt"), text("new a"));
  out.stage(file("b.txt"), text("new b"));
  fs::create_directories(file("b.txt"));
  EXPECT_THROW(out.commit(), OutputError);
  EXPECT_EQ(entries(), (Names{"a.txt", "b.txt/"}));
  EXPECT_EQ(slurp("a.txt"), "old a");
}

TEST_F(OutputSetTest, AnOutputThatIsAnInputIsRefusedNamingBoth) {
  put("in.txt", "input");
  fs::create_symlink(file("in.txt"), file("link.txt"));
  fs::create_hard_link(file("in.txt"), file("hard.txt"));
  const Names before = entries();
  for (const std::string& dest :
       {file("in.txt"), (dir_ / "." / "in.txt").string(), file("link.txt"), file("hard.txt")}) {
    SCOPED_TRACE(dest);
    OutputSet out({file("in.txt")});
    out.stage(file("other.txt"), text("x"));
    try {
      out.stage(dest, text("overwritten"));
      ADD_FAILURE() << "expected a ConfigError";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(dest), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("input '" + file("in.txt") + "'"), std::string::npos)
          << e.what();
    }
    EXPECT_EQ(entries(), before);
    EXPECT_EQ(slurp("in.txt"), "input");
  }
  // A different file of the same name elsewhere is not the input.
  fs::create_directories(file("sub"));
  EXPECT_NO_THROW(refuse_overwriting_inputs({file("in.txt")}, {file("sub/in.txt")}));
  put("sub/in.txt", "another");
  EXPECT_NO_THROW(refuse_overwriting_inputs({file("in.txt")}, {file("sub/in.txt")}));
  EXPECT_THROW(refuse_overwriting_inputs({file("sub/in.txt"), file("in.txt")}, {file("link.txt")}),
               ConfigError);
}

TEST_F(OutputSetTest, StagingOneDestinationTwiceIsABug) {
  OutputSet out;
  out.stage(file("a.txt"), text("1"));
  EXPECT_THROW(out.stage((dir_ / "." / "a.txt").string(), text("2")), InternalError);
  EXPECT_TRUE(entries().empty());
}

TEST_F(OutputSetTest, WriteFileAtomicIsATransactionOfOneFile) {
  fs::create_directories(file("x.json"));
  EXPECT_THROW(write_file_atomic(file("x.json"), text("x")), OutputError);
  write_file_atomic(file("y.json"), text("y"));
  EXPECT_EQ(entries(), (Names{"x.json/", "y.json"}));
}

}  // namespace
}  // namespace fxr
