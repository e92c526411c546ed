// Zombie Fast DDS shared-memory files (transport/shm_cleanup.hpp) in a scratch directory laid
// out like /dev/shm: a participant segment whose old lock file nobody holds goes; held or fresh
// ones stay, and so do ports and every file that is not Fast DDS's. The participant id chooser
// skips ports with lock files and UDP ports in use.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "pursuit/transport/shm_cleanup.hpp"

namespace pursuit::transport {
namespace {

namespace fs = std::filesystem;

class ShmCleanupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pursuit-shm-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Creates `name`, dated `age_s` seconds back.
  void Touch(const std::string& name, double age_s = 60.0) {
    std::ofstream(dir_ / name) << "x";
    const auto when = fs::file_time_type::clock::now() -
                      std::chrono::duration_cast<fs::file_time_type::duration>(
                          std::chrono::duration<double>(age_s));
    fs::last_write_time(dir_ / name, when);
  }
  bool Has(const std::string& name) const { return fs::exists(dir_ / name); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(ShmCleanupTest, UnlockedSegmentOfADeadProcessIsRemovedAndItsPortsKept) {
  Touch("fastrtps_4b7c946524304ed6");
  Touch("fastrtps_4b7c946524304ed6_el");
  Touch("fastrtps_port32160");
  Touch("fastrtps_port32160_el");
  Touch("sem.fastrtps_port32160_mutex");
  Touch("unrelated_file");
  const ShmCleanup r = CleanStaleSharedMemory(dir_.string());
  EXPECT_EQ(r.zombies, 1);
  EXPECT_EQ(r.in_use, 0);
  EXPECT_EQ(r.removed.size(), 2U);
  EXPECT_FALSE(Has("fastrtps_4b7c946524304ed6"));
  EXPECT_FALSE(Has("fastrtps_4b7c946524304ed6_el"));
  // A zombie port stays: removing it is what lets a newcomer take it (see the header).
  EXPECT_TRUE(Has("fastrtps_port32160"));
  EXPECT_TRUE(Has("fastrtps_port32160_el"));
  EXPECT_TRUE(Has("unrelated_file"));
}

TEST_F(ShmCleanupTest, HeldLocksKeepTheirFiles) {
  Touch("fastrtps_00000000000000aa");
  Touch("fastrtps_00000000000000aa_el");
  const int segment = ::open(Path("fastrtps_00000000000000aa_el").c_str(), O_RDONLY);
  ASSERT_GE(segment, 0);
  ASSERT_EQ(::flock(segment, LOCK_EX), 0);
  EXPECT_TRUE(LockFileHeld(Path("fastrtps_00000000000000aa_el")));
  const ShmCleanup r = CleanStaleSharedMemory(dir_.string());
  EXPECT_EQ(r.zombies, 0);
  EXPECT_EQ(r.in_use, 1);
  EXPECT_TRUE(r.removed.empty());
  EXPECT_TRUE(Has("fastrtps_00000000000000aa"));
  // Once the owner is gone, the next cleanup takes it.
  ::close(segment);
  EXPECT_FALSE(LockFileHeld(Path("fastrtps_00000000000000aa_el")));
  EXPECT_EQ(CleanStaleSharedMemory(dir_.string()).zombies, 1);
  EXPECT_FALSE(Has("fastrtps_00000000000000aa"));
}

TEST_F(ShmCleanupTest, FreshLockFilesAreLeftToTheProcessThatIsStarting) {
  Touch("fastrtps_00000000000000bb", 0.0);
  Touch("fastrtps_00000000000000bb_el", 0.0);
  EXPECT_EQ(CleanStaleSharedMemory(dir_.string(), 5.0).zombies, 0);
  EXPECT_TRUE(Has("fastrtps_00000000000000bb"));
  EXPECT_EQ(CleanStaleSharedMemory(dir_.string(), 0.0).zombies, 1);
  EXPECT_FALSE(Has("fastrtps_00000000000000bb"));
}

TEST_F(ShmCleanupTest, MissingDirectoryIsNothingToClean) {
  const ShmCleanup r = CleanStaleSharedMemory((dir_ / "absent").string());
  EXPECT_EQ(r.zombies, 0);
  EXPECT_EQ(r.in_use, 0);
}

// Domain 87's ports: 7400 + 250 * 87 + 10 = 29160 + 2 id (an unused domain in the tests).
TEST_F(ShmCleanupTest, ParticipantIdSkipsPortsWithLockFilesLiveOrZombie) {
  EXPECT_EQ(ChooseParticipantId(87, dir_.string()), 0);
  Touch("fastrtps_port29160_el");  // id 0: a zombie (or live) metatraffic port
  Touch("fastrtps_port29163_sl");  // id 1: its user-data port
  Touch("fastrtps_port29164");     // id 2: a segment without a lock file is no obstacle
  EXPECT_EQ(ChooseParticipantId(87, dir_.string()), 2);
  EXPECT_EQ(ChooseParticipantId(87, dir_.string(), 1), 2);
  EXPECT_EQ(ChooseParticipantId(87, dir_.string(), 119), 119);
}

TEST_F(ShmCleanupTest, ParticipantIdSkipsUdpPortsInUse) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(29161);  // domain 87, id 0's user-data port
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0);
  EXPECT_EQ(ChooseParticipantId(87, dir_.string()), 1);
  ::close(fd);
  EXPECT_EQ(ChooseParticipantId(87, dir_.string()), 0);
}

TEST_F(ShmCleanupTest, ParticipantIdKeepsPortsInRange) {
  // Domain 232: 7400 + 58000 + 10 + 2 id must stay <= 65535, so ids above 62 are never chosen.
  EXPECT_EQ(ChooseParticipantId(232, dir_.string(), 100), 0);
}

}  // namespace
}  // namespace pursuit::transport
