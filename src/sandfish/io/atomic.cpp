#include "sandfish/io/atomic.hpp"

#include <cerrno>
#include <cstring>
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
    out.close();  // the last bytes reach the file here: a full disk fails now
    if (!out) {
      const int e = errno;
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw IoError(tmp + ": write failed: " + std::strerror(e ? e : EIO));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(tmp + ": cannot rename to " + path + ": " + ec.message());
}
}  // namespace sandfish::io
