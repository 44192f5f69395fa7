// `augscope view` end to end under Xvfb: the window opens, keys sent with xdotool step through the
// run (End: the last step, saved with F12 and checked by the screenshot's PNG provenance and
// against `augscope render` of the same view), toggle arrows (the status bar changes), orbit with a
// mouse drag (the camera provenance says so), record a video, and q exits 0. Without a display
// the command fails in one line before any window exists. Skips only when Xvfb, xdotool or
// ImageMagick's import is not installed (scripts/install_deps.sh installs them).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "common/image_difference.h"
#include "common/run_command.h"
#include "common/skip_unless_ci.h"
#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;
using testing_common::CommandResult;
using testing_common::differingFraction;
using testing_common::runAugscope;
using testing_common::slurp;
using testing_common::sourceDir;

using testing_common::testCacheDir;

std::optional<fs::path> findProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

// This process's environment with DISPLAY set to `display` (removed when empty).
std::vector<std::string> environmentWith(const std::string& display) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, "DISPLAY=", 8) != 0) env.emplace_back(*e);
  }
  if (!display.empty()) env.push_back("DISPLAY=" + display);
  return env;
}

// A child process with stdout/stderr in files.
struct Process {
  pid_t pid = -1;
  fs::path out, err;
  std::optional<int> exit_code;

  // The exit code, or nothing if it is still running after `seconds`.
  std::optional<int> wait(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!exit_code && pid > 0) {
      int status = 0;
      const pid_t r = waitpid(pid, &status, WNOHANG);
      if (r == pid) {
        exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() > end) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return exit_code;
  }
  void kill() {
    if (pid > 0 && !exit_code) {
      ::kill(pid, SIGKILL);
      wait(5);
    }
  }
};

Process spawn(const fs::path& program, const std::vector<std::string>& args,
              const std::vector<std::string>& env, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv_s{program.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv, envp;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = env;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  Process p;
  p.out = out;
  p.err = err;
  if (posix_spawn(&p.pid, program.c_str(), &actions, nullptr, argv.data(), envp.data()) != 0) {
    p.pid = -1;
  }
  posix_spawn_file_actions_destroy(&actions);
  return p;
}

// Runs to completion (killed after `timeout` seconds: exit code -1).
CommandResult run(const fs::path& program, const std::vector<std::string>& args,
                  const std::vector<std::string>& env, const fs::path& dir, double timeout = 60) {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  Process p =
      spawn(program, args, env, dir / ("run_" + tag + ".out"), dir / ("run_" + tag + ".err"));
  CommandResult r;
  const std::optional<int> code = p.wait(timeout);
  if (!code) p.kill();
  r.exit_code = code.value_or(-1);
  r.out = slurp(p.out);
  r.err = slurp(p.err);
  return r;
}

bool waitForFile(const fs::path& path, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    // Written through a temporary name and a rename: once it exists it is complete.
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// A run of the draped-over-engine recording shared by the tests: 2 augmentations with traces.
class ViewCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = testing_common::freshDir("view_cli");
    const auto r = runAugscope(
        {"augment", (sourceDir() / "assets/examples/draped_engine.json").string(), "-n", "2",
         "--seed", "3", "--cache", testCacheDir(), "--out", (root_ / "run").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const augment::AugmentationRun run =
        augment::loadAugmentations(root_ / "run/augmentations.json");
    last_step_ = static_cast<int>(run.augmentations.at(1).trace.steps.size()) - 1;
    example_ = run.example_name;
    states_ = static_cast<int>(
        augment::loadExample(sourceDir() / "assets/examples/draped_engine.json").states.size());
  }
  static void TearDownTestSuite() {
    if (!getenv("AUGSCOPE_KEEP_TEST_OUTPUT")) fs::remove_all(root_);
  }
  static std::vector<std::string> viewArgs(std::vector<std::string> extra) {
    std::vector<std::string> args{"view", (root_ / "run").string(), "--cache", testCacheDir()};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  static fs::path root_;
  static int last_step_;
  static std::string example_;
  static int states_;
};
fs::path ViewCommand::root_;
int ViewCommand::last_step_ = 0;
std::string ViewCommand::example_;
int ViewCommand::states_ = 0;

// A virtual X server on a free display number, stopped on destruction.
class Xvfb {
 public:
  Xvfb(const fs::path& program, const fs::path& dir) {
    for (int n = 90 + ::getpid() % 50; n < 400; ++n) {
      // (Appends, not "literal" + std::string&&: GCC 12's -Wrestrict false positive.)
      const std::string number = std::to_string(n);
      const fs::path lock = std::string("/tmp/.X").append(number).append("-lock");
      const fs::path socket = std::string("/tmp/.X11-unix/X").append(number);
      if (fs::exists(lock) || fs::exists(socket)) continue;
      display_ = std::string(":").append(number);
      process_ = spawn(program, {display_, "-screen", "0", "1600x1000x24", "-nolisten", "tcp"},
                       environmentWith(""), dir / "xvfb.out", dir / "xvfb.err");
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(15);
      while (std::chrono::steady_clock::now() < end && !process_.wait(0)) {
        if (fs::exists(socket)) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      process_.kill();  // lost a race for this number or failed: try the next
    }
    display_.clear();
  }
  ~Xvfb() {
    if (process_.pid > 0 && !process_.exit_code) {
      ::kill(process_.pid, SIGTERM);
      if (!process_.wait(5)) process_.kill();
    }
  }
  const std::string& display() const { return display_; }

 private:
  std::string display_;
  Process process_;
};

TEST_F(ViewCommand, NoDisplayIsOneLineAndExitTwo) {
  for (const std::string display : {"", ":4321"}) {
    const auto r =
        run(testing_common::augscopeBinary(), viewArgs({}), environmentWith(display), root_);
    EXPECT_EQ(r.exit_code, 2) << "DISPLAY=" << display << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("augscope: error: no display for 'view' ("), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("augscope render"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(display.empty() ? "DISPLAY is not set" : "cannot open display ':4321'"),
              std::string::npos)
        << r.err;
  }
}

class ViewUnderXvfb : public ViewCommand {
 protected:
  void SetUp() override {
    for (const char* name : {"Xvfb", "xdotool", "import", "timeout"}) {
      const std::optional<fs::path> p = findProgram(name);
      if (!p) {
        AUGSCOPE_SKIP_UNLESS_CI(name << " is not installed (scripts/install_deps.sh installs it)");
      }
      tools_[name] = *p;
    }
    dir_ = testing_common::freshDir("view_xvfb");
    xvfb_ = std::make_unique<Xvfb>(tools_["Xvfb"], dir_);
    ASSERT_FALSE(xvfb_->display().empty()) << slurp(dir_ / "xvfb.err");
    env_ = environmentWith(xvfb_->display());
  }
  void TearDown() override {
    if (viewer_) viewer_->kill();
    xvfb_.reset();
    if (!dir_.empty() && !getenv("AUGSCOPE_KEEP_TEST_OUTPUT")) fs::remove_all(dir_);
  }
  CommandResult tool(const std::string& name, const std::vector<std::string>& args) {
    return run(tools_[name], args, env_, dir_, 30);
  }
  // Sends one key; the viewer counts it in its --log-frames lines.
  void key(const std::string& window, const std::string& name) {
    const auto r = tool("xdotool", {"key", "--window", window, name});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ++keys_sent_;
  }
  struct Frame {
    int keys = -1, recorded = -1;
  };
  // The first --log-frames line on screen after every key sent so far, with at least `recorded`
  // video frames (keys = -1 if none within the safety net).
  Frame frameAfterKeys(int recorded = 0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < end) {
      std::istringstream lines(slurp(dir_ / "view.out"));
      for (std::string line; std::getline(lines, line);) {
        Frame f;
        int number = 0;
        if (std::sscanf(line.c_str(), "frame %d key %d recorded %d", &number, &f.keys,
                        &f.recorded) == 3 &&
            f.keys >= keys_sent_ && f.recorded >= recorded) {
          return f;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return {};
  }
  cv::Mat screenshot(const std::string& window, const std::string& name) {
    const fs::path p = dir_ / name;
    const auto r = tool("import", {"-window", window, "png:" + p.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return cv::imread(p.string(), cv::IMREAD_COLOR);
  }

  std::map<std::string, fs::path> tools_;
  fs::path dir_;
  std::unique_ptr<Xvfb> xvfb_;
  std::vector<std::string> env_;
  std::optional<Process> viewer_;
  int keys_sent_ = 0;
};

TEST_F(ViewUnderXvfb, KeysStepToggleSaveRecordAndQuit) {
  const fs::path shots = dir_ / "shots";
  fs::create_directories(shots);
  viewer_ = spawn(testing_common::augscopeBinary(),
                  viewArgs({"--aug", "1", "--step", "first", "--size", "640x360", "--samples", "1",
                            "--shots", shots.string(), "--log-frames"}),
                  env_, dir_ / "view.out", dir_ / "view.err");
  ASSERT_GT(viewer_->pid, 0);

  // The window, by its title.
  const auto search = tool("timeout", {"30", tools_["xdotool"].string(), "search", "--sync",
                                       "--onlyvisible", "--name", "augscope view"});
  ASSERT_EQ(search.exit_code, 0) << search.err << slurp(dir_ / "view.err");
  const std::string window = search.out.substr(0, search.out.find('\n'));
  ASSERT_FALSE(window.empty());

  // F12 saves the figure: its provenance names the first step; this also waits for the first frame.
  const auto shotPath = [&](int step) {
    return shots / ("view_" + example_ + "_aug1_step" + std::to_string(step) + ".png");
  };
  key(window, "F12");
  ASSERT_TRUE(waitForFile(shotPath(0), 30)) << slurp(dir_ / "view.err");
  EXPECT_EQ(render::readPngText(shotPath(0)).at("step"), "0");
  EXPECT_EQ(render::readPngText(shotPath(0)).at("augmentation"), "1");
  ASSERT_GE(frameAfterKeys().keys, 0) << "no redraw with the note";
  const cv::Mat first = screenshot(window, "first.png");
  ASSERT_FALSE(first.empty());
  // The window is the figure plus the status and help band below it.
  EXPECT_EQ(first.cols, 640);
  EXPECT_GT(first.rows, 360 + 4 * 18);

  // End: the last step.
  key(window, "End");
  key(window, "F12");
  ASSERT_TRUE(waitForFile(shotPath(last_step_), 30)) << slurp(dir_ / "view.err");
  const render::Provenance p = render::readPngText(shotPath(last_step_));
  EXPECT_EQ(p.at("step"), std::to_string(last_step_));
  EXPECT_EQ(p.at("layout"), "step");
  EXPECT_EQ(p.at("example"), example_);
  ASSERT_GE(frameAfterKeys().keys, 0);
  const cv::Mat last = screenshot(window, "last.png");
  ASSERT_EQ(last.size(), first.size());
  // The rope moved and the status changed.
  EXPECT_GT(differingFraction(first, last), 0.001);

  // The saved figure is what `augscope render` draws for that step and view.
  const fs::path rendered = dir_ / "render_last.png";
  const auto r = runAugscope({"render", (root_ / "run").string(), "--cache", testCacheDir(),
                              "--aug", "1", "--step", "last", "--size", "640x360", "--samples", "1",
                              "--out", rendered.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat expected = cv::imread(rendered.string(), cv::IMREAD_COLOR);
  const cv::Mat saved = cv::imread(shotPath(last_step_).string(), cv::IMREAD_COLOR);
  ASSERT_EQ(expected.size(), saved.size());
  EXPECT_LT(differingFraction(expected, saved), 0.002);
  // ... and it is the top of the window (the window adds only the band below).
  EXPECT_LT(differingFraction(expected, last(cv::Rect(0, 0, 640, 360))), 0.002);

  // 4: occupancy arrows off. The status bar's cost line shows the group in parentheses.
  key(window, "4");
  ASSERT_GE(frameAfterKeys().keys, 0);
  const cv::Mat toggled = screenshot(window, "toggled.png");
  ASSERT_EQ(toggled.size(), last.size());
  const cv::Rect band(0, 360, 640, last.rows - 360);
  EXPECT_GT(differingFraction(last(band), toggled(band)), 0.001);

  // [: the robot shows the previous recording state; a left drag orbits the camera. The next
  // screenshot records both (the drag's events reach the viewer before the key that follows).
  key(window, "bracketleft");
  const auto drag =
      tool("xdotool", {"mousemove", "--window", window, "200", "180", "mousedown", "1", "mousemove",
                       "--window", window, "260", "190", "mousemove", "--window", window, "320",
                       "200", "mouseup", "1"});
  ASSERT_EQ(drag.exit_code, 0) << drag.err;
  fs::remove(shotPath(last_step_));
  key(window, "F12");
  ASSERT_TRUE(waitForFile(shotPath(last_step_), 30));
  const render::Provenance moved = render::readPngText(shotPath(last_step_));
  EXPECT_NE(moved.at("camera").find("moved"), std::string::npos) << moved.at("camera");
  EXPECT_EQ(moved.at("robot_state"), std::to_string(states_ - 2));
  const cv::Mat orbited = cv::imread(shotPath(last_step_).string(), cv::IMREAD_COLOR);
  EXPECT_GT(differingFraction(saved, orbited), 0.01);

  // v records what is shown until v again: here until 12 frames are in (wall-clock frames at 10
  // fps: the video plays at the pace it was watched).
  key(window, "v");
  ASSERT_GE(frameAfterKeys(12).keys, 0) << slurp(dir_ / "view.out");
  key(window, "v");
  // Done when the viewer names the file (it is written under a temporary name until then).
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::string out;
  while (std::chrono::steady_clock::now() < end) {
    out = slurp(dir_ / "view.out");
    if (out.find(".mp4: ") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const size_t mp4 = out.find(".mp4: ");
  ASSERT_NE(mp4, std::string::npos) << out << slurp(dir_ / "view.err");
  const size_t at = out.rfind("wrote ", mp4);
  ASSERT_NE(at, std::string::npos) << out;
  const fs::path video = out.substr(at + 6, mp4 + 4 - (at + 6));
  ASSERT_TRUE(fs::exists(video)) << video;
  // It holds the frames it says, each the figure shown (the last F12's orbited view).
  const int frames = std::stoi(out.substr(mp4 + 6));
  EXPECT_GE(frames, 12);
  cv::VideoCapture capture(video.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened()) << video;
  int decoded = 0;
  for (cv::Mat frame; capture.read(frame); ++decoded) {
    ASSERT_EQ(frame.size(), orbited.size());
    EXPECT_LT(differingFraction(frame, orbited, 48), 0.02) << "frame " << decoded;
  }
  EXPECT_EQ(decoded, frames);

  // q quits with 0.
  key(window, "q");
  const std::optional<int> code = viewer_->wait(20);
  ASSERT_TRUE(code) << "still running after q";
  EXPECT_EQ(*code, 0) << slurp(dir_ / "view.err");
  out = slurp(dir_ / "view.out");
  EXPECT_NE(out.find("wrote " + shotPath(0).string()), std::string::npos) << out;
}

TEST_F(ViewUnderXvfb, BadInputsExitTwoWithOneLineNamingThem) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {viewArgs({"--step", "100000"}), "step 100000 is out of range"},
      {viewArgs({"--aug", "17"}), "augmentations.json: has no augmentation 17"},
      {viewArgs({"--camera", "drone"}), "engine_bay.json: has no camera 'drone'"},
      {viewArgs({"--objectives", "friction"}), "--objectives names 'friction'"},
      {viewArgs({"--shots", (dir_ / "missing").string()}), "missing: --shots is not a folder"},
      {{"view", (dir_ / "nothing").string()}, "nothing: does not exist"}};
  for (const auto& [args, message] : cases) {
    const auto r = run(testing_common::augscopeBinary(), args, env_, dir_);
    EXPECT_EQ(r.exit_code, 2) << message << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("augscope: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

}  // namespace
