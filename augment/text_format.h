// printf-style formatting into a std::string, for the reasons and messages the method writes.
#pragma once

#include <cstdio>
#include <string>

namespace augment {

template <class... Args>
std::string format(const char* fmt, Args... args) {
  const int size = std::snprintf(nullptr, 0, fmt, args...);
  std::string text(size > 0 ? size : 0, '\0');
  std::snprintf(text.data(), text.size() + 1, fmt, args...);
  return text;
}

}  // namespace augment
