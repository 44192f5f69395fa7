// libaugscope_window.so: render::Window on OpenCV's HighGUI (render/window.h).
#include <opencv2/highgui.hpp>
#include <type_traits>

#include "render/window.h"

namespace render {
namespace {

class HighGuiWindow final : public Window {
 public:
  explicit HighGuiWindow(std::string title) : title_(std::move(title)) {
    cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  }
  ~HighGuiWindow() override {
    cv::destroyAllWindows();
    cv::waitKeyEx(1);  // lets HighGUI process the destruction
  }
  void show(const cv::Mat& image) override { cv::imshow(title_, image); }
  int waitKey(int ms) override { return cv::waitKeyEx(ms); }
  bool closed() const override {
    try {
      return cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) == 0;
    } catch (const cv::Exception&) {
      return true;  // the window is gone
    }
  }
  void onMouse(MouseCallback callback, void* user) override {
    cv::setMouseCallback(title_, callback, user);
  }
  int wheelDelta(int flags) const override { return cv::getMouseWheelDelta(flags); }

 private:
  std::string title_;
};

}  // namespace
}  // namespace render

extern "C" render::Window* augscope_open_window(const std::string& title) {
  static_assert(std::is_same_v<decltype(augscope_open_window), render::OpenWindow>);
  return new render::HighGuiWindow(title);
}
