#include "pursuit/transport/shm_cleanup.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <system_error>

namespace pursuit::transport {

namespace fs = std::filesystem;

bool LockFileHeld(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // gone already
  // flock locks belong to an open file description, so this also sees a lock that this very
  // process holds through another descriptor.
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

ShmCleanup CleanStaleSharedMemory(const std::string& directory, double min_age_s) {
  static const std::regex kSegmentLock("^fastrtps_[0-9a-f]{16}_el$");
  ShmCleanup result;
  std::error_code ec;
  std::vector<fs::path> locks;
  for (const auto& entry : fs::directory_iterator(directory, ec)) {
    if (std::regex_match(entry.path().filename().string(), kSegmentLock)) {
      locks.push_back(entry.path());
    }
  }
  const auto remove = [&](const fs::path& p) {
    std::error_code rm;
    if (fs::remove(p, rm)) result.removed.push_back(p.filename().string());
  };
  for (const auto& lock : locks) {
    const auto written = fs::last_write_time(lock, ec);
    if (ec) continue;
    const std::chrono::duration<double> age = fs::file_time_type::clock::now() - written;
    if (age.count() < min_age_s) continue;
    if (LockFileHeld(lock.string())) {
      ++result.in_use;
      continue;
    }
    ++result.zombies;
    const std::string name = lock.filename().string();
    remove(lock.parent_path() / name.substr(0, name.size() - 3));
    remove(lock);
  }
  return result;
}

namespace {
bool UdpPortFree(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return true;  // cannot tell: let Fast DDS find out
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_ANY);
  address.sin_port = htons(static_cast<uint16_t>(port));
  const bool free = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
  ::close(fd);
  return free;
}

bool PortHasLockFile(const std::string& directory, int port) {
  const std::string base = directory + "/fastrtps_port" + std::to_string(port);
  std::error_code ec;
  return fs::exists(base + "_el", ec) || fs::exists(base + "_sl", ec);
}
}  // namespace

int ChooseParticipantId(int domain, const std::string& directory, int first) {
  constexpr int kIds = 120;
  for (int k = 0; k < kIds; ++k) {
    const int id = (first + k) % kIds;
    const int metatraffic = 7400 + 250 * domain + 10 + 2 * id;
    bool ok = true;
    for (const int port : {metatraffic, metatraffic + 1}) {
      ok = ok && port <= 65535 && !PortHasLockFile(directory, port) && UdpPortFree(port);
    }
    if (ok) return id;
  }
  return -1;
}

}  // namespace pursuit::transport
