#include "pursuit/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "read_file.hpp"

namespace pursuit::core {
namespace {

using testing::Slurp;

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "pursuit_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = dir / "report.json";
  WriteFileAtomic(file.string(), "one");
  WriteFileAtomic(file.string(), "two");
  EXPECT_EQ(Slurp(file), "two");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryThrowsNamingThePath) {
  try {
    WriteFileAtomic("/nonexistent-dir/x.json", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir"), std::string::npos);
  }
}

}  // namespace
}  // namespace pursuit::core
