// The data directory (data_dir.hpp): an installed prefix's share/tandem first, the source tree
// second, and a clear error naming both when neither holds the topic table.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>

#include "data_dir.hpp"

namespace {

using tandem::app::locate_data_dir;
namespace fs = std::filesystem;

class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir[] = "/tmp/tandem-data-dir.XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    root_ = dir;
    fs::create_directories(root_ / "prefix" / "bin");
    fs::create_directories(root_ / "src");
  }
  void TearDown() override { fs::remove_all(root_); }

  /// Makes `dir` a data directory (it holds idl/topics.json).
  static void make_data(const fs::path& dir) {
    fs::create_directories(dir / "idl");
    std::ofstream(dir / "idl" / "topics.json") << "{}";
  }

  fs::path root_;
};

TEST_F(DataDirTest, InstalledPrefixComesFirst) {
  make_data(root_ / "prefix" / "share" / "tandem");
  make_data(root_ / "src");
  const auto d = locate_data_dir(root_ / "prefix" / "bin" / "tandem", root_ / "src");
  EXPECT_EQ(d.root, root_ / "prefix" / "share" / "tandem");
  EXPECT_EQ(d.report, root_ / "prefix" / "share" / "tandem" / "report");
}

TEST_F(DataDirTest, BuildTreeFallsBackToTheSourceTree) {
  make_data(root_ / "src");
  const auto d = locate_data_dir(root_ / "build" / "components" / "app" / "tandem", root_ / "src");
  EXPECT_EQ(d.root, root_ / "src");
  EXPECT_EQ(d.report, root_ / "src" / "components" / "report");
}

TEST_F(DataDirTest, AShareDirectoryWithoutTheTopicTableIsNotOne) {
  fs::create_directories(root_ / "prefix" / "share" / "tandem" / "scenarios");
  make_data(root_ / "src");
  EXPECT_EQ(locate_data_dir(root_ / "prefix" / "bin" / "tandem", root_ / "src").root, root_ / "src");
}

TEST_F(DataDirTest, NeitherIsAnErrorNamingBoth) {
  try {
    locate_data_dir(root_ / "prefix" / "bin" / "tandem", root_ / "src");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((root_ / "prefix" / "share" / "tandem").string()), std::string::npos) << what;
    EXPECT_NE(what.find((root_ / "src").string()), std::string::npos) << what;
  }
}

TEST_F(DataDirTest, TheCurrentDirectoryIsNeverLookedAt) {
  make_data(root_ / "cwd");
  const fs::path before = fs::current_path();
  fs::current_path(root_ / "cwd");
  EXPECT_THROW(locate_data_dir(root_ / "prefix" / "bin" / "tandem", root_ / "src"), std::runtime_error);
  fs::current_path(before);
}

}  // namespace
