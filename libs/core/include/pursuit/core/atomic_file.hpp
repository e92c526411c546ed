#pragma once
// Files that are either the old version or the new one, never half written: a temporary file in
// the same directory (unique name starting with '.', created exclusively), write, fsync, rename
// over the target, fsync of the directory. On failure the temporary is removed and the target is
// left as it was.

#include <string>

namespace pursuit::core {

// Throws std::runtime_error naming the path on any failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Makes `link_path` a symbolic link to `target` (stored as given, so a relative target resolves
// against the link's directory), replacing any existing link or file atomically: a temporary link
// in the same directory renamed over `link_path`, then fsync of the directory. Throws
// std::runtime_error naming the path on any failure.
void ReplaceSymlinkAtomic(const std::string& link_path, const std::string& target);

}  // namespace pursuit::core
