#include "common/write_file.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "common/input_error.h"

namespace dasr {

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::error_code ignored;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) {
      out << text;
      out.flush();
    }
    if (!out) {
      std::filesystem::remove(tmp, ignored);
      throw InputError(path + ": cannot write file");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ignored);
    throw InputError(path + ": cannot write file (" + ec.message() + ")");
  }
}

}  // namespace dasr
