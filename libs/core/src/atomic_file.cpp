#include "pursuit/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace pursuit::core {

namespace {

[[noreturn]] void Fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(err));
}

std::filesystem::path DirectoryOf(const std::filesystem::path& target) {
  return target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
}

// ".<name>.tmp.<pid>.<n>" beside the target: unique per process and call, so concurrent writers
// (threads or processes) never share a temporary (O_EXCL plus a retry covers a stale leftover of
// a crashed process with the same pid); the leading dot keeps it out of name scans.
std::string TemporaryName(const std::filesystem::path& target) {
  static std::atomic<unsigned long long> counter{0};
  const auto n = counter.fetch_add(1);
  return (DirectoryOf(target) / ("." + target.filename().string() + ".tmp." +
                                 std::to_string(::getpid()) + "." + std::to_string(n)))
      .string();
}

void SyncDirectory(const std::filesystem::path& dir) {
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) Fail("cannot open directory for fsync", dir.string(), errno);
  if (::fsync(dfd) != 0 && errno != EINVAL) {  // EINVAL: the file system cannot sync directories
    const int err = errno;
    ::close(dfd);
    Fail("cannot fsync directory", dir.string(), err);
  }
  ::close(dfd);
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::filesystem::path target(path);
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 8 && fd < 0; ++attempt) {
    tmp = TemporaryName(target);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) Fail("cannot create", tmp, errno);
  const auto abandon = [&](const std::string& what, const std::string& where, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    Fail(what, where, err);
  };
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("cannot write", tmp, errno);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("cannot fsync", tmp, errno);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) abandon("cannot close", tmp, errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) abandon("cannot rename onto", path, errno);
  SyncDirectory(DirectoryOf(target));
}

void ReplaceSymlinkAtomic(const std::string& link_path, const std::string& target) {
  const std::filesystem::path link(link_path);
  std::string tmp;
  int rc = -1;
  for (int attempt = 0; attempt < 8 && rc != 0; ++attempt) {
    tmp = TemporaryName(link);
    rc = ::symlink(target.c_str(), tmp.c_str());
    if (rc != 0 && errno != EEXIST) break;
  }
  if (rc != 0) Fail("cannot create symbolic link", tmp, errno);
  if (::rename(tmp.c_str(), link_path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    Fail("cannot rename symbolic link onto", link_path, err);
  }
  SyncDirectory(DirectoryOf(link));
}

}  // namespace pursuit::core
