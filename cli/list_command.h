#pragma once

#include <string>

namespace dasr {

/// What `dasr list` prints: the shipped campaigns, scenarios and robots (the files compiled into the
/// program, each loaded and checked) and the planners, one line each, under how each is used.
std::string FormatShippedList();

}  // namespace dasr
