#include "common/builtin_files.h"

#include <filesystem>
#include <mutex>

#include "common/input_error.h"
#include "common/toml_reader.h"

namespace dasr {
namespace {

bool IsBuiltin(std::string_view source) { return source.substr(0, kBuiltinPrefix.size()) == kBuiltinPrefix; }

std::mutex sources_mutex;
std::map<std::string, std::string> provided, read;

}  // namespace

void ProvideSources(const std::map<std::string, std::string>& texts) {
  const std::lock_guard<std::mutex> lock(sources_mutex);
  for (const auto& [source, text] : texts) provided[source] = text;
}

std::map<std::string, std::string> SourcesRead() {
  const std::lock_guard<std::mutex> lock(sources_mutex);
  return read;
}

std::string ReadSource(const std::string& source) {
  if (!IsBuiltin(source)) {
    {
      const std::lock_guard<std::mutex> lock(sources_mutex);
      if (const auto it = provided.find(source); it != provided.end()) return it->second;
    }
    std::string text = TomlReader::ReadFile(source);
    const std::lock_guard<std::mutex> lock(sources_mutex);
    read[source] = text;
    return text;
  }
  const std::string_view path = std::string_view(source).substr(kBuiltinPrefix.size());
  for (const embedded::EmbeddedFile& file : embedded::Files()) {
    if (file.path == path) return std::string(file.text);
  }
  throw InputError(source + ": no such built-in file");
}

std::string ResolveSource(const std::string& base_source, const std::string& relative) {
  if (IsBuiltin(relative) || std::filesystem::path(relative).is_absolute()) return relative;
  if (IsBuiltin(base_source)) {
    const std::filesystem::path base(base_source.substr(kBuiltinPrefix.size()));
    return std::string(kBuiltinPrefix) + (base.parent_path() / relative).lexically_normal().generic_string();
  }
  return (std::filesystem::path(base_source).parent_path() / relative).lexically_normal().string();
}

std::string SourceFor(std::string_view folder, const std::string& path_or_name) {
  const std::string path = std::string(folder) + "/" + path_or_name + ".toml";
  for (const embedded::EmbeddedFile& file : embedded::Files()) {
    if (file.path == path) return std::string(kBuiltinPrefix) + path;
  }
  return path_or_name;
}

}  // namespace dasr
