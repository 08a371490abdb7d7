// ResolveShared: the checkout's working directory first, then the install's share folder.
#include "common/share.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace occ {
namespace {

// An install's share folder holding config/only_installed.yaml, named by $OCC_SHARE.
class ShareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    share_ = fs::temp_directory_path() / ("occ-share-test-" + std::to_string(getpid()));
    fs::create_directories(share_ / "config");
    std::ofstream(share_ / "config" / "only_installed.yaml") << "x: 1\n";
    std::ofstream(share_ / "config" / "robot.yaml") << "x: 1\n";
  }
  void TearDown() override {
    unsetenv("OCC_SHARE");
    fs::remove_all(share_);
  }
  fs::path share_;
};

TEST_F(ShareTest, TheBuildTreeHasNoShareFolderAndKeepsEveryPath) {
  unsetenv("OCC_SHARE");
  EXPECT_EQ(InstalledShareDir(), "");
  EXPECT_EQ(ResolveShared("config/only_installed.yaml"), "config/only_installed.yaml");
}

TEST_F(ShareTest, AFileOfTheWorkingDirectoryWinsOverTheInstall) {
  setenv("OCC_SHARE", share_.c_str(), 1);
  EXPECT_EQ(ResolveShared("config/robot.yaml"), "config/robot.yaml");  // the checkout's
}

TEST_F(ShareTest, AFileOnlyInTheInstallIsFoundThere) {
  setenv("OCC_SHARE", share_.c_str(), 1);
  EXPECT_EQ(InstalledShareDir(), share_.string());
  EXPECT_EQ(ResolveShared("config/only_installed.yaml"),
            (share_ / "config" / "only_installed.yaml").string());
}

TEST_F(ShareTest, AbsoluteAndMissingPathsAreLeftAsGiven) {
  setenv("OCC_SHARE", share_.c_str(), 1);
  EXPECT_EQ(ResolveShared("/nowhere/robot.yaml"), "/nowhere/robot.yaml");
  EXPECT_EQ(ResolveShared("config/missing.yaml"), "config/missing.yaml");
}

}  // namespace
}  // namespace occ
