#include "pursuit/core/checkpoint_store.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cctype>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "pursuit/core/sha256.hpp"
#include "read_file.hpp"

namespace pursuit::core {
namespace {

namespace fs = std::filesystem;

using testing::Slurp;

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

// `text` with its first `from` replaced by `to` (which must be there).
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("no " + from + " in " + text);
  return text.replace(at, from.size(), to);
}

// `depth` nested arrays: "[[...]]".
std::string Nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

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

  // Checkpoints 1 and 2, with parts learner and ledger.
  void SaveTwo() const {
    CheckpointStore store(Dir());
    store.Save(Parts(1));
    store.Save(Parts(2));
  }

  // Replaces MANIFEST.json with `text` and loads checkpoint 2 of SaveTwo: "used" when the
  // manifest listed it (verified, no warning), "refused" when the manifest was unparsable and the
  // scan found it; anything else says what happened.
  std::string LoadWith(const std::string& text) const {
    WriteRaw(dir_ / "MANIFEST.json", text);
    CheckpointStore store(Dir());
    const auto loaded = store.LoadNewestValid();
    if (!loaded || loaded->seq != 2 || loaded->parts.at("learner") != LearnerBytes(2)) {
      return "checkpoint 2 not loaded; warnings: " + JoinLines(store.Warnings());
    }
    if (store.Warnings().empty() && store.Kept() == std::vector<uint64_t>{1, 2}) return "used";
    if (store.Warnings().size() == 1 &&
        AnyContains(store.Warnings(), "MANIFEST.json is unparsable") && store.Kept().empty()) {
      return "refused";
    }
    return "warnings: " + JoinLines(store.Warnings());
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

// The bytes the hand-written writer of earlier versions produced: one checkpoint per line.
TEST_F(CheckpointStoreTest, ManifestsEarlierVersionsWroteStillLoad) {
  SaveTwo();
  std::string old = "{\n  \"format\": 1,\n  \"checkpoints\": [";
  for (int k = 1; k <= 2; ++k) {
    const std::string seq = std::to_string(k);
    old += std::string(k == 1 ? "\n" : ",\n") + "    {\"seq\": " + seq +
           ", \"unix_time\": 1700000000, \"parts\": {\"learner\": {\"file\": \"ckpt-00000" + seq +
           ".learner\", \"size\": " + std::to_string(LearnerBytes(k).size()) + ", \"sha256\": \"" +
           Sha256Hex(LearnerBytes(k)) + "\"}, \"ledger\": {\"file\": \"ckpt-00000" + seq +
           ".ledger\", \"size\": " + std::to_string(LedgerBytes(k).size()) + ", \"sha256\": \"" +
           Sha256Hex(LedgerBytes(k)) + "\"}}}";
  }
  old += "\n  ]\n}\n";
  EXPECT_EQ(LoadWith(old), "used");
  CheckpointStore store(Dir());
  EXPECT_EQ(store.Save(Parts(3)), 3u);
  EXPECT_EQ(store.Kept(), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(store.LoadNewestValid()->seq, 3u);

  // An empty list is a valid manifest: nothing to load, nothing to warn about.
  WriteRaw(dir_ / "MANIFEST.json", "{\n  \"format\": 1,\n  \"checkpoints\": []\n}\n");
  EXPECT_FALSE(store.LoadNewestValid().has_value());
  EXPECT_TRUE(store.Warnings().empty()) << JoinLines(store.Warnings());
  EXPECT_TRUE(store.Kept().empty());
}

TEST_F(CheckpointStoreTest, SaveWritesTheManifestKeysInTheirDocumentedOrder) {
  SaveTwo();
  const auto m = nlohmann::ordered_json::parse(Slurp(dir_ / "MANIFEST.json"));
  const auto keys = [](const nlohmann::ordered_json& object) {
    std::vector<std::string> out;
    for (const auto& item : object.items()) out.push_back(item.key());
    return out;
  };
  EXPECT_EQ(keys(m), (std::vector<std::string>{"format", "checkpoints"}));
  const auto& c = m.at("checkpoints").at(1);
  EXPECT_EQ(keys(c), (std::vector<std::string>{"seq", "unix_time", "parts"}));
  EXPECT_EQ(keys(c.at("parts")), (std::vector<std::string>{"learner", "ledger"}));
  EXPECT_EQ(keys(c.at("parts").at("ledger")), (std::vector<std::string>{"file", "size", "sha256"}));
}

TEST_F(CheckpointStoreTest, ManifestSchemaViolationsAreRefusedAndTheDirectoryScanned) {
  SaveTwo();
  const auto valid = nlohmann::json::parse(Slurp(dir_ / "MANIFEST.json"));
  using Json = nlohmann::json;
  const std::vector<std::pair<std::string, std::function<void(Json&)>>> mutations = {
      {"root is an array", [](Json& m) { m = Json::array({m}); }},
      {"root is a string", [](Json& m) { m = "manifest"; }},
      {"no format", [](Json& m) { m.erase("format"); }},
      {"format 2", [](Json& m) { m["format"] = 2; }},
      {"format \"1\"", [](Json& m) { m["format"] = "1"; }},
      {"format 1.0", [](Json& m) { m["format"] = 1.0; }},
      {"format true", [](Json& m) { m["format"] = true; }},
      {"no checkpoints", [](Json& m) { m.erase("checkpoints"); }},
      {"checkpoints an object", [](Json& m) { m["checkpoints"] = Json::object(); }},
      {"checkpoints null", [](Json& m) { m["checkpoints"] = nullptr; }},
      {"entry a number", [](Json& m) { m["checkpoints"][1] = 2; }},
      {"no seq", [](Json& m) { m["checkpoints"][1].erase("seq"); }},
      {"seq 0", [](Json& m) { m["checkpoints"][1]["seq"] = 0; }},
      {"seq -2", [](Json& m) { m["checkpoints"][1]["seq"] = -2; }},
      {"seq 2.5", [](Json& m) { m["checkpoints"][1]["seq"] = 2.5; }},
      {"seq \"2\"", [](Json& m) { m["checkpoints"][1]["seq"] = "2"; }},
      {"seq not increasing", [](Json& m) { m["checkpoints"][1]["seq"] = 1; }},
      {"no unix_time", [](Json& m) { m["checkpoints"][1].erase("unix_time"); }},
      {"unix_time a string", [](Json& m) { m["checkpoints"][1]["unix_time"] = "now"; }},
      {"unix_time 1.5", [](Json& m) { m["checkpoints"][1]["unix_time"] = 1.5; }},
      {"no parts", [](Json& m) { m["checkpoints"][1].erase("parts"); }},
      {"parts empty", [](Json& m) { m["checkpoints"][1]["parts"] = Json::object(); }},
      {"parts an array", [](Json& m) { m["checkpoints"][1]["parts"] = Json::array({1}); }},
      {"part name a/b",
       [](Json& m) {
         m["checkpoints"][1]["parts"]["a/b"] = m["checkpoints"][1]["parts"]["ledger"];
       }},
      {"part name .x",
       [](Json& m) {
         m["checkpoints"][1]["parts"][".x"] = m["checkpoints"][1]["parts"]["ledger"];
       }},
      {"part a string",
       [](Json& m) { m["checkpoints"][1]["parts"]["ledger"] = "ckpt-000002.ledger"; }},
      {"no file", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"].erase("file"); }},
      {"file empty", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["file"] = ""; }},
      {"file ..", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["file"] = ".."; }},
      {"file in a directory",
       [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["file"] = "../ckpt-000002.ledger"; }},
      {"file a number", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["file"] = 7; }},
      {"no size", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"].erase("size"); }},
      {"size -1", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["size"] = -1; }},
      {"size 1.5", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["size"] = 1.5; }},
      {"size a string", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["size"] = "17"; }},
      {"no sha256", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"].erase("sha256"); }},
      {"sha256 uppercase",
       [](Json& m) {
         auto& sha = m["checkpoints"][1]["parts"]["ledger"]["sha256"];
         std::string upper = sha.get<std::string>();
         for (char& ch : upper)
           ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
         sha = upper;
       }},
      {"sha256 short",
       [](Json& m) {
         auto& sha = m["checkpoints"][1]["parts"]["ledger"]["sha256"];
         sha = sha.get<std::string>().substr(1);
       }},
      {"sha256 a number", [](Json& m) { m["checkpoints"][1]["parts"]["ledger"]["sha256"] = 5; }},
  };
  for (const auto& [what, mutate] : mutations) {
    Json m = valid;
    mutate(m);
    EXPECT_EQ(LoadWith(m.dump()), "refused") << what << ": " << m.dump();
  }
  // Spellings a JSON value cannot be mutated into.
  const std::string text = valid.dump();
  const std::string seq2 = "\"seq\":2";
  const std::string size2 = "\"size\":" + std::to_string(LedgerBytes(2).size());
  for (const auto& [what, bad] : std::vector<std::pair<std::string, std::string>>{
           {"seq past uint64", Replaced(text, seq2, "\"seq\":18446744073709551616")},
           {"size -0", Replaced(text, size2, "\"size\":-0")},
           {"unix_time past int64",
            Replaced(text, "\"unix_time\":", "\"unix_time\":9223372036854775808,\"x\":")},
           {"size 17e0", Replaced(text, size2, size2 + "e0")},
           {"nested 33 deep",
            Replaced(text, "{\"checkpoints\"", "{\"x\":" + Nested(33) + ",\"checkpoints\"")},
           {"a part listed twice",
            Replaced(text, "\"parts\":{",
                     "\"parts\":{\"ledger\":" + valid["checkpoints"][0]["parts"]["ledger"].dump() +
                         ",")},
           {"a comment", "/* MANIFEST */" + text},
           {"two documents", text + text},
           {"a control character in a string",
            Replaced(text, "ckpt-000002.ledger", "ckpt-000002\x01.ledger")},
           {"a lone surrogate", Replaced(text, "ckpt-000002.ledger", "ckpt-\\udc00.ledger")},
       }) {
    EXPECT_EQ(LoadWith(bad), "refused") << what << ": " << bad;
  }
}

TEST_F(CheckpointStoreTest, ManifestVariationsWithinTheSchemaAreUsed) {
  SaveTwo();
  const auto valid = nlohmann::json::parse(Slurp(dir_ / "MANIFEST.json"));
  EXPECT_EQ(LoadWith(valid.dump()), "used");         // no whitespace, keys sorted
  EXPECT_EQ(LoadWith(valid.dump(4, '\t')), "used");  // tabs
  EXPECT_EQ(LoadWith(" \r\n" + valid.dump() + "\r\n\t "), "used");
  // Fields a later version might add are ignored, at every level.
  nlohmann::json extra = valid;
  extra["written_by"] = {{"version", "9.9"}, {"hosts", {"a", "b"}}};
  extra["checkpoints"][1]["note"] = nullptr;
  extra["checkpoints"][1]["parts"]["ledger"]["compression"] = false;
  extra["checkpoints"][1]["parts"]["ledger"]["ratio"] = 0.5e-3;
  EXPECT_EQ(LoadWith(extra.dump()), "used");
  nlohmann::json before_1970 = valid;
  before_1970["checkpoints"][1]["unix_time"] = -86400;
  EXPECT_EQ(LoadWith(before_1970.dump()), "used");
  const std::string text = valid.dump();
  EXPECT_EQ(
      LoadWith(Replaced(text, "{\"checkpoints\"", "{\"x\":" + Nested(32) + ",\"checkpoints\"")),
      "used");  // as deep as earlier versions read
  EXPECT_EQ(LoadWith(Replaced(text, "\"ledger\":{", "\"\\u006cedger\":{")), "used");  // escaped key
}

// Refused since nlohmann_json reads the manifest; earlier versions used the first of duplicate
// keys (but refused a part listed twice), took bytes that are not UTF-8 as they were, and skipped
// unknown fields whatever their numbers. No version wrote any of these.
TEST_F(CheckpointStoreTest, ManifestWithDuplicateKeysBadUtf8OrOverflowingNumbersIsRefused) {
  SaveTwo();
  const std::string text = nlohmann::json::parse(Slurp(dir_ / "MANIFEST.json")).dump();
  EXPECT_EQ(LoadWith(Replaced(text, "\"seq\":2", "\"seq\":2,\"seq\":3")), "refused");
  EXPECT_EQ(LoadWith(Replaced(text, "{\"checkpoints\"", "{\"format\":1,\"checkpoints\"")),
            "refused");
  EXPECT_EQ(LoadWith(Replaced(text, "{\"checkpoints\"", "{\"x\":1e400,\"checkpoints\"")),
            "refused");
  WriteRaw(dir_ / "ckpt-\xff.ledger", LedgerBytes(2));
  EXPECT_EQ(LoadWith(Replaced(text, "ckpt-000002.ledger", "ckpt-\xff.ledger")), "refused");
}

TEST_F(CheckpointStoreTest, ManifestWithEscapedAndUnicodeFileNamesLoadsAndSaveKeepsThem) {
  const std::string learner_file = "we\"ird\\ name \u00fc\u6f22 \U0001F600.learner";
  const std::string ledger_file = "tab\there\x01.ledger";
  WriteRaw(dir_ / learner_file, LearnerBytes(1));
  WriteRaw(dir_ / ledger_file, LedgerBytes(1));
  const auto part = [](const std::string& quoted_file, const std::string& bytes) {
    return R"({"file": )" + quoted_file + R"(, "size": )" + std::to_string(bytes.size()) +
           R"(, "sha256": ")" + Sha256Hex(bytes) + R"("})";
  };
  // \u escapes (one a surrogate pair), literal UTF-8 (漢), and an escaped part name.
  const std::string manifest =
      R"({"format": 1, "checkpoints": [{"seq": 7, "unix_time": 0, "parts": {"\u006cearner": )" +
      part(R"("we\"ird\\ name \u00fc漢 \ud83d\ude00.learner")", LearnerBytes(1)) +
      R"(, "ledger": )" + part(R"("tab\there\u0001.ledger")", LedgerBytes(1)) + "}}]}";
  WriteRaw(dir_ / "MANIFEST.json", manifest);
  CheckpointStore store(Dir(), 2);
  auto loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 7u);
  EXPECT_EQ(loaded->parts.at("learner"), LearnerBytes(1));
  EXPECT_EQ(loaded->parts.at("ledger"), LedgerBytes(1));
  EXPECT_TRUE(store.Warnings().empty()) << JoinLines(store.Warnings());

  // Save writes the names back (escaped its own way); they read back the same.
  EXPECT_EQ(store.Save(Parts(2)), 8u);
  EXPECT_EQ(store.Kept(), (std::vector<uint64_t>{7, 8}));
  const auto m = nlohmann::json::parse(Slurp(dir_ / "MANIFEST.json"));
  EXPECT_EQ(m.at("checkpoints").at(0).at("parts").at("learner").at("file"), learner_file);
  EXPECT_EQ(m.at("checkpoints").at(0).at("parts").at("ledger").at("file"), ledger_file);
  fs::remove(dir_ / "ckpt-000008.learner");
  loaded = store.LoadNewestValid();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->seq, 7u);
  EXPECT_EQ(loaded->parts.at("learner"), LearnerBytes(1));
}

TEST_F(CheckpointStoreTest, EveryTruncationOfTheManifestIsRefused) {
  SaveTwo();
  const std::string text = Slurp(dir_ / "MANIFEST.json");
  const size_t end = text.rfind('}');
  ASSERT_NE(end, std::string::npos);
  for (size_t n = 0; n < end; ++n) {
    ASSERT_EQ(LoadWith(text.substr(0, n)), "refused") << "first " << n << " bytes";
  }
  EXPECT_EQ(LoadWith(text.substr(0, end + 1)), "used");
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
