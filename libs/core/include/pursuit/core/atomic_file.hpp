#pragma once
// Files that are either the old version or the new one, never half written: a temporary file in
// the same directory, fsync, rename over the target, fsync of the directory.

#include <string>

namespace pursuit::core {

// Throws std::runtime_error naming the path on any failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace pursuit::core
