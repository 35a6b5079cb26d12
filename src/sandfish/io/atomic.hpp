#pragma once
// Write a small text file atomically: to <path>.partial, then rename.
#include <string>

namespace sandfish::io {
void write_text_atomic(const std::string& path, const std::string& text);
}  // namespace sandfish::io
