#pragma once

#include <string>

namespace dasr {

/// Writes `text` to `path` through `path`.tmp renamed into place, so that a reader never sees a
/// half-written file; on failure removes the temporary file and throws InputError naming `path`.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace dasr
