#include "render/window.h"

#include "core/module_loader.h"

namespace render {

std::unique_ptr<Window> openWindow(const std::string& title) {
  return std::unique_ptr<Window>(
      core::moduleFunction<OpenWindow>(kWindowModule, kOpenWindow)(title));
}

}  // namespace render
