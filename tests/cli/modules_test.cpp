// The modules (core/module_loader.h): the binary starts without their heavy libraries, each module
// brings its own (ldd is the oracle), and a missing module is one line naming its file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "common/run_command.h"
#include "core/module_loader.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runProgram;

// ldd's lines: one per shared library in the closure.
std::vector<std::string> sharedLibraries(const fs::path& file) {
  const testing_common::CommandResult r = runProgram("/usr/bin/ldd", {file.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> lines;
  std::string line;
  for (char c : r.out) {
    if (c != '\n') {
      line += c;
    } else {
      lines.push_back(line);
      line.clear();
    }
  }
  return lines;
}

int linesContaining(const std::vector<std::string>& lines, const std::string& name) {
  int n = 0;
  for (const std::string& l : lines) n += l.find(name) != std::string::npos;
  return n;
}

// The libraries each module exists to keep out of every other process.
const std::vector<std::pair<std::string, std::vector<std::string>>> kModuleLibraries = {
    {"augscope_mp4", {"libavcodec.so", "libavformat.so", "libswscale.so"}},
    {"augscope_codecs", {"libopencv_imgcodecs.so", "libgdal.so"}},
    {"augscope_pcd", {"libpcl_io.so", "libvtkCommonCore", "libOpenNI"}},
    {"augscope_cloud", {"libpcl_segmentation.so", "libpcl_features.so", "libpcl_filters.so"}},
    {"augscope_window", {"libopencv_highgui.so", "libQt5Widgets.so"}},
};

TEST(Modules, TheBinaryStartsWithoutTheirLibrariesAndEachModuleBringsItsOwn) {
  const std::vector<std::string> binary = sharedLibraries(testing_common::augscopeBinary());
  ASSERT_GT(binary.size(), 20u) << "ldd listed almost nothing: not a dynamic binary?";
  EXPECT_EQ(linesContaining(binary, "libopencv_core.so"), 1);  // the check can see a library
  int checked = 0;
  for (const auto& [module, libraries] : kModuleLibraries) {
    const fs::path file = core::moduleDirectory() / ("lib" + module + ".so");
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::vector<std::string> own = sharedLibraries(file);
    for (const std::string& library : libraries) {
      EXPECT_EQ(linesContaining(binary, library), 0) << "augscope links " << library;
      EXPECT_GE(linesContaining(own, library), 1) << file << " lacks " << library;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 13);
  EXPECT_EQ(linesContaining(binary, "libQt5"), 0);
  EXPECT_EQ(linesContaining(binary, "libvtk"), 0);
}

class ModuleDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_common::freshDir("modules_test");
    cv::Mat picture(24, 32, CV_8UC3, cv::Scalar(10, 120, 230));
    ASSERT_TRUE(cv::imwrite((dir_ / "a.tiff").string(), picture));
  }
  void TearDown() override {
    unsetenv("AUGSCOPE_MODULE_DIR");
    fs::remove_all(dir_);
  }
  testing_common::CommandResult compareTiffs() {
    return testing_common::runAugscope(
        {"compare", (dir_ / "a.tiff").string(), (dir_ / "a.tiff").string()});
  }
  fs::path dir_;
};

TEST_F(ModuleDirectory, TiffsAreReadThroughTheCodecModule) {
  const auto r = compareTiffs();
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("size: 32x24"), std::string::npos) << r.out;
}

TEST_F(ModuleDirectory, AMissingModuleIsOneLineNamingItsFile) {
  const fs::path empty = dir_ / "no_modules";
  fs::create_directories(empty);
  setenv("AUGSCOPE_MODULE_DIR", empty.c_str(), 1);
  const auto r = compareTiffs();
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_EQ(testing_common::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find((empty / "libaugscope_codecs.so").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("AUGSCOPE_MODULE_DIR"), std::string::npos) << r.err;
}

}  // namespace
