#include "pursuit/core/checkpoint_store.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pursuit/core/sha256.hpp"

namespace pursuit::core {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteRaw(const fs::path& p, const std::string& content) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << content;
}

// Learner bytes include NULs and high bytes, so nothing treats them as text.
std::string LearnerBytes(int k) {
  return std::string("\0\x01\xff learner ", 12) + std::to_string(k) + std::string(300, 'w');
}
std::string LedgerBytes(int k) { return "{\"episodes\": " + std::to_string(k * 10) + "}"; }

std::vector<CheckpointPart> Parts(int k) {
  return {{"learner", LearnerBytes(k)}, {"ledger", LedgerBytes(k)}};
}

bool AnyContains(const std::vector<std::string>& lines, const std::string& needle) {
  for (const auto& l : lines) {
    if (l.find(needle) != std::string::npos) return true;
  }
  return false;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

class CheckpointStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("pursuit_ckpt_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }

  std::string Dir() const { return dir_.string(); }

  std::set<std::string> Names() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  void ExpectNoTemporaries() const {
    for (const auto& name : Names()) EXPECT_NE(name.front(), '.') << "left behind: " << name;
  }

  fs::path dir_;
};

TEST_F(CheckpointStoreTest, SaveLoadRoundTrip) {
  CheckpointStore store(Dir());
  EXPECT_FALSE(store.LoadNewestValid().has_value());  // fresh directory
  EXPECT_TRUE(store.Warnings().empty());
  EXPECT_EQ(store.Save(Parts(1)), 1u);
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  EXPECT_EQ(loaded->directory, Dir());
  ASSERT_EQ(loaded->parts.size(), 2u);
  EXPECT_EQ(loaded->parts.at("learner"), LearnerBytes(1));
  EXPECT_EQ(loaded->parts.at("ledger"), LedgerBytes(1));
  EXPECT_TRUE(store.Warnings().empty()) << JoinLines(store.Warnings());
  EXPECT_EQ(store.Kept(), std::vector<uint64_t>{1});
  EXPECT_EQ(Names(), (std::set<std::string>{"MANIFEST.json", "ckpt-000001.learner",
                                            "ckpt-000001.ledger", "latest"}));
}

TEST_F(CheckpointStoreTest, ManifestListsSeqTimeAndPerPartFileSizeSha) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  const auto m = nlohmann::json::parse(Slurp(dir_ / "MANIFEST.json"));  // a real JSON parser
  ASSERT_EQ(m.at("checkpoints").size(), 2u);
  for (int k = 1; k <= 2; ++k) {
    const auto& c = m.at("checkpoints").at(k - 1);  // newest last
    EXPECT_EQ(c.at("seq").get<uint64_t>(), static_cast<uint64_t>(k));
    EXPECT_GT(c.at("unix_time").get<int64_t>(), 1600000000);
    const auto& learner = c.at("parts").at("learner");
    EXPECT_EQ(learner.at("file").get<std::string>(), "ckpt-00000" + std::to_string(k) + ".learner");
    EXPECT_EQ(learner.at("size").get<size_t>(), LearnerBytes(k).size());
    EXPECT_EQ(learner.at("sha256").get<std::string>(), Sha256Hex(LearnerBytes(k)));
    EXPECT_EQ(c.at("parts").at("ledger").at("sha256").get<std::string>(),
              Sha256Hex(LedgerBytes(k)));
  }
}

TEST_F(CheckpointStoreTest, SeqIncrementsAndNewestIsLoaded) {
  CheckpointStore store(Dir());
  EXPECT_EQ(store.Save(Parts(1)), 1u);
  EXPECT_EQ(store.Save(Parts(2)), 2u);
  EXPECT_EQ(store.Save(Parts(3)), 3u);
  EXPECT_EQ(store.Kept(), (std::vector<uint64_t>{1, 2, 3}));
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 3u);
  EXPECT_EQ(loaded->parts.at("learner"), LearnerBytes(3));
}

TEST_F(CheckpointStoreTest, KeepLastTwoKeepsExactlyTwoAndDeletesOlderFiles) {
  CheckpointStore store(Dir(), 2);
  for (int k = 1; k <= 4; ++k) store.Save(Parts(k));
  EXPECT_EQ(store.Kept(), (std::vector<uint64_t>{3, 4}));
  EXPECT_EQ(Names(),
            (std::set<std::string>{"MANIFEST.json", "ckpt-000003.learner", "ckpt-000003.ledger",
                                   "ckpt-000004.learner", "ckpt-000004.ledger", "latest"}));
  EXPECT_EQ(store.LoadNewestValid()->seq, 4u);
}

TEST_F(CheckpointStoreTest, LatestIsARelativeLinkToTheNewestLearnerFile) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  const fs::path latest = dir_ / "latest";
  ASSERT_TRUE(fs::is_symlink(latest));
  EXPECT_EQ(fs::read_symlink(latest), fs::path("ckpt-000002.learner"));
  EXPECT_EQ(Slurp(latest), LearnerBytes(2));
  // Still valid after the directory moves, since the link is relative.
  const fs::path moved = dir_.string() + "_moved";
  fs::remove_all(moved);
  fs::rename(dir_, moved);
  EXPECT_EQ(Slurp(moved / "latest"), LearnerBytes(2));
  fs::rename(moved, dir_);
}

TEST_F(CheckpointStoreTest, LatestPartIsConfigurableAndRequired) {
  CheckpointStore store(Dir(), 3, "ledger");
  store.Save(Parts(1));
  EXPECT_EQ(fs::read_symlink(dir_ / "latest"), fs::path("ckpt-000001.ledger"));
  EXPECT_EQ(Slurp(dir_ / "latest"), LedgerBytes(1));
  EXPECT_THROW(store.Save({{"learner", "x"}}), std::invalid_argument);
  EXPECT_EQ(store.Kept(), std::vector<uint64_t>{1});

  const fs::path other = dir_ / "nolink";
  CheckpointStore unlinked(other.string(), 3, "");
  unlinked.Save({{"learner", "x"}});
  EXPECT_FALSE(fs::exists(fs::symlink_status(other / "latest")));
}

TEST_F(CheckpointStoreTest, CorruptedNewestFallsBackToPreviousWithWarningNamingTheFile) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  const fs::path victim = dir_ / "ckpt-000002.learner";
  std::string bytes = Slurp(victim);
  bytes[bytes.size() / 2] ^= 0x01;  // same size, one bit flipped
  WriteRaw(victim, bytes);
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  EXPECT_EQ(loaded->parts.at("learner"), LearnerBytes(1));
  ASSERT_EQ(store.Warnings().size(), 1u);
  EXPECT_NE(store.Warnings()[0].find(victim.string()), std::string::npos) << store.Warnings()[0];
  EXPECT_NE(store.Warnings()[0].find("sha256"), std::string::npos) << store.Warnings()[0];
}

TEST_F(CheckpointStoreTest, TruncatedPartIsSkipped) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  const fs::path victim = dir_ / "ckpt-000002.learner";
  fs::resize_file(victim, fs::file_size(victim) / 2);
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  ASSERT_EQ(store.Warnings().size(), 1u);
  EXPECT_TRUE(AnyContains(store.Warnings(), victim.string()));
  EXPECT_TRUE(AnyContains(store.Warnings(), "truncated"));
}

TEST_F(CheckpointStoreTest, MissingPartIsSkipped) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  fs::remove(dir_ / "ckpt-000002.ledger");
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  EXPECT_EQ(loaded->parts.at("ledger"), LedgerBytes(1));
  EXPECT_TRUE(AnyContains(store.Warnings(), (dir_ / "ckpt-000002.ledger").string() + ": missing"))
      << JoinLines(store.Warnings());
}

TEST_F(CheckpointStoreTest, NothingValidGivesNulloptAndOneWarningPerCheckpoint) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  fs::remove(dir_ / "ckpt-000001.learner");
  WriteRaw(dir_ / "ckpt-000002.ledger", "{}");
  EXPECT_FALSE(store.LoadNewestValid().has_value());
  EXPECT_EQ(store.Warnings().size(), 2u) << JoinLines(store.Warnings());
  // Warnings describe the last call only.
  store.Save(Parts(3));
  ASSERT_TRUE(store.LoadNewestValid().has_value());
  EXPECT_TRUE(store.Warnings().empty());
}

TEST_F(CheckpointStoreTest, NewStoreOnExistingDirectoryContinuesTheSequence) {
  {
    CheckpointStore first(Dir());
    first.Save(Parts(1));
    first.Save(Parts(2));
  }
  CheckpointStore second(Dir());
  EXPECT_EQ(second.Kept(), (std::vector<uint64_t>{1, 2}));
  EXPECT_EQ(second.LoadNewestValid()->seq, 2u);
  EXPECT_EQ(second.Save(Parts(3)), 3u);
  EXPECT_EQ(second.Kept(), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(second.LoadNewestValid()->parts.at("learner"), LearnerBytes(3));
}

TEST_F(CheckpointStoreTest, MissingManifestFallsBackToScanningAndSaveRelists) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  fs::remove(dir_ / "MANIFEST.json");
  EXPECT_TRUE(store.Kept().empty());
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 2u);
  EXPECT_EQ(loaded->parts.at("learner"), LearnerBytes(2));
  ASSERT_EQ(store.Warnings().size(), 1u);
  EXPECT_NE(store.Warnings()[0].find("MANIFEST.json is missing"), std::string::npos);
  EXPECT_NE(store.Warnings()[0].find("cannot be verified"), std::string::npos);

  EXPECT_EQ(store.Save(Parts(3)), 3u);
  EXPECT_EQ(store.Kept(), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(store.LoadNewestValid()->seq, 3u);
  EXPECT_TRUE(store.Warnings().empty());
}

TEST_F(CheckpointStoreTest, CorruptManifestFallsBackToScanning) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  for (const std::string garbage : {"{\"format\": 1, \"checkpoints\": [{\"seq\": 1,", "",
                                    "{\"format\": 1, \"checkpoints\": [{\"seq\": \"one\"}]}",
                                    "{\"format\": 1, \"checkpoints\": []} trailing"}) {
    WriteRaw(dir_ / "MANIFEST.json", garbage);
    const auto loaded = store.LoadNewestValid();
    ASSERT_TRUE(loaded.has_value()) << garbage;
    EXPECT_EQ(loaded->seq, 2u);
    EXPECT_EQ(loaded->parts.at("ledger"), LedgerBytes(2));
    EXPECT_TRUE(AnyContains(store.Warnings(), "MANIFEST.json is unparsable")) << garbage;
    EXPECT_TRUE(store.Kept().empty());
  }
}

TEST_F(CheckpointStoreTest, ScanSkipsACheckpointLackingAPartOthersHave) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  store.Save(Parts(2));
  fs::remove(dir_ / "MANIFEST.json");
  fs::remove(dir_ / "ckpt-000002.ledger");
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  EXPECT_TRUE(AnyContains(store.Warnings(), (dir_ / "ckpt-000002.ledger").string()))
      << JoinLines(store.Warnings());
}

TEST_F(CheckpointStoreTest, LeftoversOfAnInterruptedSaveAreIgnoredNotReusedAndCleanedUp) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  // A crash after writing part files of checkpoint 2 but before its manifest, and a temporary.
  WriteRaw(dir_ / "ckpt-000002.learner", "half a save");
  WriteRaw(dir_ / ".ckpt-000002.ledger.tmp.99999.0", "torn");
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  EXPECT_TRUE(store.Warnings().empty());
  EXPECT_EQ(store.Save(Parts(3)), 3u);  // past the leftover, never overwriting it
  EXPECT_EQ(store.Kept(), (std::vector<uint64_t>{1, 3}));
  EXPECT_FALSE(fs::exists(dir_ / "ckpt-000002.learner"));
  ExpectNoTemporaries();
}

TEST_F(CheckpointStoreTest, NoTemporaryFilesAfterSaves) {
  CheckpointStore store(Dir(), 2);
  for (int k = 1; k <= 5; ++k) {
    store.Save(Parts(k));
    ExpectNoTemporaries();
  }
}

TEST_F(CheckpointStoreTest, UnwritableDirectoryThrowsWithPathAndKeepsEarlierCheckpoints) {
  if (::geteuid() == 0) {
    GTEST_SKIP() << "root ignores directory permissions; see WriteFailureMidSave... instead";
  }
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  try {
    store.Save(Parts(2));
    ADD_FAILURE() << "Save into a read-only directory did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(Dir()), std::string::npos) << e.what();
  }
  fs::permissions(dir_, fs::perms::owner_all);
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  EXPECT_EQ(store.Kept(), std::vector<uint64_t>{1});
  ExpectNoTemporaries();
}

// Works as root too: the file size limit makes write() fail with EFBIG, like a full disk.
TEST_F(CheckpointStoreTest, WriteFailureMidSaveThrowsWithPathAndLeavesNoTrace) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  const auto before = Names();
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    // The small ledger is written first, then the learner write fails.
    store.Save({{"ledger", LedgerBytes(2)}, {"learner", std::string(64 * 1024, 'x')}});
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(message.find(Dir()), std::string::npos) << "no exception naming the path: " << message;
  EXPECT_EQ(Names(), before);  // no temporary, no part of checkpoint 2
  const auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 1u);
  EXPECT_EQ(fs::read_symlink(dir_ / "latest"), fs::path("ckpt-000001.learner"));
}

TEST_F(CheckpointStoreTest, ObstructedPartFileThrowsAndLeavesEarlierCheckpoints) {
  CheckpointStore store(Dir());
  store.Save(Parts(1));
  fs::create_directory(dir_ / "ckpt-000002.ledger");  // rename of the ledger onto it fails
  try {
    store.Save(Parts(2));
    ADD_FAILURE() << "Save did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "ckpt-000002.ledger").string()), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_directory(dir_ / "ckpt-000002.ledger"));  // not ours: left alone
  EXPECT_FALSE(fs::exists(dir_ / "ckpt-000002.learner"));      // ours: removed
  ExpectNoTemporaries();
  EXPECT_EQ(store.Kept(), std::vector<uint64_t>{1});
  EXPECT_EQ(store.LoadNewestValid()->seq, 1u);
}

TEST_F(CheckpointStoreTest, BadArgumentsAreRejectedBeforeAnyIo) {
  EXPECT_THROW(CheckpointStore(Dir(), 0), std::invalid_argument);
  EXPECT_THROW(CheckpointStore(""), std::invalid_argument);
  EXPECT_THROW(CheckpointStore(Dir(), 3, "../x"), std::invalid_argument);
  CheckpointStore store(Dir());
  EXPECT_THROW(store.Save({}), std::invalid_argument);
  EXPECT_THROW(store.Save({{"learner", "a"}, {"learner", "b"}}), std::invalid_argument);
  EXPECT_THROW(store.Save({{"learner", "a"}, {"a/b", "b"}}), std::invalid_argument);
  EXPECT_THROW(store.Save({{"learner", "a"}, {".hidden", "b"}}), std::invalid_argument);
  EXPECT_TRUE(Names().empty());
}

}  // namespace
}  // namespace pursuit::core
