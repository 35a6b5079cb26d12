#include "sandfish/io/atomic.hpp"

#include <filesystem>
#include <fstream>

#include "sandfish/errors.hpp"

namespace sandfish::io {
void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(tmp + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw IoError(tmp + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(tmp + ": cannot rename to " + path + ": " + ec.message());
}
}  // namespace sandfish::io
