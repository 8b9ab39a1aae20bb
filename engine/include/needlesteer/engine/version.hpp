#pragma once
#include <string_view>

namespace needlesteer::engine {

// The NeedleSteer version, set by CMake from project(VERSION).
std::string_view version();

}  // namespace needlesteer::engine
