#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace dasr {
namespace embedded {
struct EmbeddedFile {
  std::string_view path;  ///< relative to the source tree, e.g. "campaigns/robots/paper.toml"
  std::string_view text;
};
/// The files compiled into the program (engine/CMakeLists.txt lists them).
const std::vector<EmbeddedFile>& Files();
}  // namespace embedded

/// Sources name either a file on disk or a built-in file: "builtin:campaigns/scenarios/S1.toml".
inline constexpr std::string_view kBuiltinPrefix = "builtin:";

/// The text of `source`; throws InputError naming it if it cannot be read.
std::string ReadSource(const std::string& source);

/// Texts that stand in for files on disk (a process on another machine loading what a first one
/// read): ReadSource returns them before looking at the disk.
void ProvideSources(const std::map<std::string, std::string>& texts);
/// Every file on disk ReadSource has read so far, by source, to pass on to such a process.
std::map<std::string, std::string> SourcesRead();

/// `relative` resolved against the folder of `base_source` (disk or built-in); an absolute path or
/// a "builtin:" source is returned as it is.
std::string ResolveSource(const std::string& base_source, const std::string& relative);

/// The source a command-line argument names: "builtin:<folder>/<name>.toml" if that built-in file
/// exists (a shipped name such as S1 or default), else the argument itself as a path.
std::string SourceFor(std::string_view folder, const std::string& path_or_name);

}  // namespace dasr
