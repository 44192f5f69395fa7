// A desktop window: OpenCV's HighGUI (Qt), in the window module libaugscope_window.so
// (render/modules/window_module.cpp), so only a process that opens a window loads Qt.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace render {

class Window {
 public:
  // Mouse events as HighGUI reports them (cv::EVENT_*, cv::EVENT_FLAG_*).
  using MouseCallback = void (*)(int event, int x, int y, int flags, void* user);

  virtual ~Window() = default;  // closes the window
  virtual void show(const cv::Mat& image) = 0;
  // Paints what show() queued and waits up to `ms` for a key: cv::waitKeyEx's code, or -1.
  virtual int waitKey(int ms) = 0;
  // The user closed the window.
  virtual bool closed() const = 0;
  virtual void onMouse(MouseCallback callback, void* user) = 0;
  // The wheel's delta (multiples of 120) in a wheel event's flags.
  virtual int wheelDelta(int flags) const = 0;
};

// A window titled `title`, sized to the images shown.
std::unique_ptr<Window> openWindow(const std::string& title);

using OpenWindow = Window*(const std::string& title);
inline constexpr const char* kWindowModule = "augscope_window";
inline constexpr const char* kOpenWindow = "augscope_open_window";

}  // namespace render
