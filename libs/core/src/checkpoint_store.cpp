#include "pursuit/core/checkpoint_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "pursuit/core/atomic_file.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/sha256.hpp"

namespace pursuit::core {

namespace {

namespace fs = std::filesystem;

constexpr const char* kManifestName = "MANIFEST.json";
constexpr const char* kLatestName = "latest";
constexpr const char* kFilePrefix = "ckpt-";
constexpr int kManifestFormat = 1;
constexpr size_t kMaxPartName = 100;
constexpr int kMaxJsonDepth = 32;

std::shared_ptr<spdlog::logger> Log() { return Logger("checkpoint"); }

bool ValidPartName(std::string_view name) {
  if (name.empty() || name.size() > kMaxPartName || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

std::string FileName(uint64_t seq, const std::string& part) {
  std::array<char, 32> digits{};
  std::snprintf(digits.data(), digits.size(), "%06llu", static_cast<unsigned long long>(seq));
  return kFilePrefix + std::string(digits.data()) + "." + part;
}

// "ckpt-000012.learner" -> (12, "learner"); only the canonical spelling FileName writes.
std::optional<std::pair<uint64_t, std::string>> ParseFileName(const std::string& name) {
  const std::string_view prefix(kFilePrefix);
  if (name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  const size_t dot = name.find('.', prefix.size());
  if (dot == std::string::npos) return std::nullopt;
  uint64_t seq = 0;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + dot;
  const auto [end, ec] = std::from_chars(first, last, seq);
  if (ec != std::errc() || end != last || seq == 0) return std::nullopt;
  std::string part = name.substr(dot + 1);
  if (!ValidPartName(part) || FileName(seq, part) != name) return std::nullopt;
  return std::make_pair(seq, std::move(part));
}

bool IsStaleTemporary(const std::string& name) {
  // WriteFileAtomic / ReplaceSymlinkAtomic temporaries: ".<target>.tmp.<pid>.<n>".
  if (name.empty() || name.front() != '.') return false;
  const size_t tmp = name.find(".tmp.");
  if (tmp == std::string::npos) return false;
  const std::string target = name.substr(1, tmp - 1);
  return target == kManifestName || target == kLatestName || ParseFileName(target).has_value();
}

std::string ErrnoText(int err) { return std::strerror(err); }

// Reads a whole regular file; on failure returns false with a reason ("missing", strerror).
bool ReadWholeFile(const fs::path& path, std::string* out, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    *error = errno == ENOENT ? std::string("missing") : "cannot open: " + ErrnoText(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    *error = "cannot stat: " + ErrnoText(errno);
    ::close(fd);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    *error = "not a regular file";
    ::close(fd);
    return false;
  }
  out->resize(static_cast<size_t>(st.st_size));
  size_t done = 0;
  while (done < out->size()) {
    const ssize_t n = ::read(fd, out->data() + done, out->size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = "cannot read: " + ErrnoText(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  out->resize(done);
  ::close(fd);
  return true;
}

int64_t UnixNow() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// ---- Manifest model --------------------------------------------------------------------------

struct PartEntry {
  std::string file;
  uint64_t size = 0;
  std::string sha256;
};

struct Entry {
  uint64_t seq = 0;
  int64_t unix_time = 0;
  std::map<std::string, PartEntry> parts;
};

// ---- Manifest JSON ---------------------------------------------------------------------------

// ordered_json keeps the keys in the order earlier versions wrote them (format, checkpoints; seq,
// unix_time, parts; file, size, sha256) and reports schema problems in document order.
using Json = nlohmann::ordered_json;

std::string ManifestJson(const std::vector<Entry>& entries) {
  Json list = Json::array();
  for (const Entry& e : entries) {
    Json parts = Json::object();
    for (const auto& [name, p] : e.parts) {
      parts[name] = {{"file", p.file}, {"size", p.size}, {"sha256", p.sha256}};
    }
    list.push_back({{"seq", e.seq}, {"unix_time", e.unix_time}, {"parts", std::move(parts)}});
  }
  return Json{{"format", kManifestFormat}, {"checkpoints", std::move(list)}}.dump(2) + "\n";
}

// Keeps the nesting limit of the hand-written parser of earlier versions (kMaxJsonDepth levels)
// and refuses a key given twice in one object: nlohmann would keep the last, the old parser kept
// the first (and the schema refused a part listed twice); no version wrote one.
Json ParseManifest(const std::string& text) {
  std::vector<std::set<std::string>> keys;  // of each open object
  return Json::parse(text, [&keys](int depth, Json::parse_event_t event, Json& parsed) {
    if (depth > kMaxJsonDepth) throw std::runtime_error("nesting too deep");
    if (event == Json::parse_event_t::object_start) keys.emplace_back();
    if (event == Json::parse_event_t::object_end) keys.pop_back();
    if (event == Json::parse_event_t::key &&
        !keys.back().insert(parsed.get<std::string>()).second) {
      throw std::runtime_error("key " + parsed.dump() + " given twice");
    }
    return true;
  });
}

// Integers as earlier versions read them: not 2.0, 2e0, "2", or out of the type's range.
// nlohmann holds a non-negative integer as unsigned, a negative one as signed, others as float.
bool GetUnsigned(const Json& object, const char* key, uint64_t* out) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_unsigned()) return false;
  *out = it->get<uint64_t>();
  return true;
}

bool GetSigned(const Json& object, const char* key, int64_t* out) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer() ||
      (it->is_number_unsigned() &&
       it->get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))) {
    return false;
  }
  *out = it->get<int64_t>();
  return true;
}

const std::string* GetString(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? &it->get_ref<const std::string&>() : nullptr;
}

bool IsLowerHex64(const std::string& s) {
  return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

bool IsPlainFileName(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && s.find('/') == std::string::npos &&
         s.find('\0') == std::string::npos;
}

[[noreturn]] void SchemaError(const std::string& what) { throw std::runtime_error(what); }

PartEntry PartFromJson(const Json& p, const std::string& where) {
  if (!p.is_object()) SchemaError(where + " is not an object");
  PartEntry pe;
  const std::string* file = GetString(p, "file");
  if (file == nullptr || !IsPlainFileName(*file)) SchemaError(where + ".file is not a file name");
  pe.file = *file;
  if (!GetUnsigned(p, "size", &pe.size)) SchemaError(where + ".size is not an integer");
  const std::string* sha = GetString(p, "sha256");
  if (sha == nullptr || !IsLowerHex64(*sha)) {
    SchemaError(where + ".sha256 is not 64 lowercase hex digits");
  }
  pe.sha256 = *sha;
  return pe;
}

Entry EntryFromJson(const Json& c, const std::string& where) {
  if (!c.is_object()) SchemaError(where + " is not an object");
  Entry e;
  if (!GetUnsigned(c, "seq", &e.seq) || e.seq == 0) {
    SchemaError(where + ".seq is not a positive integer");
  }
  if (!GetSigned(c, "unix_time", &e.unix_time)) {
    SchemaError(where + ".unix_time is not an integer");
  }
  const auto parts = c.find("parts");
  if (parts == c.end() || !parts->is_object() || parts->empty()) {
    SchemaError(where + ".parts is not a non-empty object");
  }
  for (const auto& [name, part] : parts->items()) {  // names are distinct (ParseManifest)
    if (!ValidPartName(name)) SchemaError(where + ": bad part name " + Json(name).dump());
    e.parts.emplace(name, PartFromJson(part, where + ".parts." + name));
  }
  return e;
}

// Throws std::runtime_error describing the first problem.
std::vector<Entry> EntriesFromJson(const Json& root) {
  if (!root.is_object()) SchemaError("not a JSON object");
  int64_t format = 0;
  if (!GetSigned(root, "format", &format) || format != kManifestFormat) {
    SchemaError("\"format\" is not " + std::to_string(kManifestFormat));
  }
  const auto list = root.find("checkpoints");
  if (list == root.end() || !list->is_array()) SchemaError("\"checkpoints\" is not an array");
  std::vector<Entry> entries;
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string where = "checkpoints[" + std::to_string(i) + "]";
    Entry e = EntryFromJson((*list)[i], where);
    if (!entries.empty() && e.seq <= entries.back().seq) {
      SchemaError(where + ".seq is not increasing");
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

struct Manifest {
  enum class Status { kMissing, kCorrupt, kOk };
  Status status = Status::kMissing;
  std::string reason;  // for kCorrupt
  std::vector<Entry> entries;
};

Manifest ReadManifest(const fs::path& dir) {
  Manifest m;
  std::string text;
  std::string error;
  if (!ReadWholeFile(dir / kManifestName, &text, &error)) {
    m.status = error == "missing" ? Manifest::Status::kMissing : Manifest::Status::kCorrupt;
    m.reason = error;
    return m;
  }
  const auto corrupt = [&m](const std::exception& e) {
    m.status = Manifest::Status::kCorrupt;
    m.reason = e.what();
    m.entries.clear();
  };
  try {
    m.entries = EntriesFromJson(ParseManifest(text));
    m.status = Manifest::Status::kOk;
  } catch (const std::runtime_error& e) {  // the schema's, and the nesting and duplicate checks'
    corrupt(e);
  } catch (const Json::exception& e) {  // nlohmann's parse_error, and out_of_range for 1e400
    corrupt(e);
  }
  return m;
}

// ---- Directory scan --------------------------------------------------------------------------

struct Listing {
  std::map<uint64_t, std::map<std::string, fs::path>> checkpoints;  // seq -> part -> file
  std::vector<fs::path> stale_temporaries;
};

Listing ScanDirectory(const fs::path& dir) {
  Listing listing;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) return listing;
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    std::error_code type_ec;
    if (IsStaleTemporary(name)) {
      listing.stale_temporaries.push_back(entry.path());
    } else if (auto parsed = ParseFileName(name); parsed && entry.is_regular_file(type_ec)) {
      listing.checkpoints[parsed->first][parsed->second] = entry.path();
    }
  }
  return listing;
}

// Scanned checkpoints, newest first, that have a file for every part name any of them has.
// Skipped ones are reported through `skip(seq, reason)`.
template <typename Skip>
std::vector<uint64_t> CompleteScanned(const Listing& listing, const fs::path& dir, Skip&& skip) {
  std::set<std::string> expected;
  for (const auto& [seq, parts] : listing.checkpoints) {
    for (const auto& [name, path] : parts) expected.insert(name);
  }
  std::vector<uint64_t> out;
  for (auto it = listing.checkpoints.rbegin(); it != listing.checkpoints.rend(); ++it) {
    std::string missing;
    for (const auto& name : expected) {
      if (!it->second.contains(name)) {
        missing = (dir / FileName(it->first, name)).string();
        break;
      }
    }
    if (missing.empty()) {
      out.push_back(it->first);
    } else {
      skip(it->first, missing + ": missing (other checkpoints have this part)");
    }
  }
  return out;
}

std::string ManifestProblem(const Manifest& m, const fs::path& dir) {
  const std::string path = (dir / kManifestName).string();
  return m.status == Manifest::Status::kMissing ? path + " is missing"
                                                : path + " is unparsable (" + m.reason + ")";
}

void ValidateParts(const std::string& directory, const std::vector<CheckpointPart>& parts,
                   const std::string& latest_part) {
  const std::string where = "CheckpointStore::Save " + directory + ": ";
  if (parts.empty()) throw std::invalid_argument(where + "no parts");
  std::set<std::string> names;
  for (const auto& p : parts) {
    if (!ValidPartName(p.name)) {
      throw std::invalid_argument(where + "bad part name \"" + p.name +
                                  "\" (use [A-Za-z0-9._-], not starting with '.')");
    }
    if (!names.insert(p.name).second) {
      throw std::invalid_argument(where + "part \"" + p.name + "\" given twice");
    }
  }
  if (!latest_part.empty() && !names.contains(latest_part)) {
    throw std::invalid_argument(where + "no part \"" + latest_part + "\" for " + directory +
                                "/latest");
  }
}

// With no usable manifest: entries for the newest `max_entries` complete scanned checkpoints,
// oldest first, with checksums of their files as they are now (trusted as LoadNewestValid would).
std::vector<Entry> RelistScanned(const Listing& listing, const fs::path& dir, size_t max_entries) {
  const auto skip = [](uint64_t seq, const std::string& why) {
    Log()->warn("checkpoint {} not re-listed: {}", seq, why);
  };
  std::vector<Entry> entries;
  for (const uint64_t seq : CompleteScanned(listing, dir, skip)) {
    if (entries.size() >= max_entries) break;
    Entry e;
    e.seq = seq;
    bool ok = true;
    for (const auto& [name, path] : listing.checkpoints.at(seq)) {
      std::string bytes;
      std::string error;
      if (!ReadWholeFile(path, &bytes, &error)) {
        skip(seq, path.string() + ": " + error);
        ok = false;
        break;
      }
      struct stat st {};
      if (::stat(path.c_str(), &st) == 0) {
        e.unix_time = std::max<int64_t>(e.unix_time, st.st_mtime);
      }
      e.parts[name] = PartEntry{path.filename().string(), bytes.size(), Sha256Hex(bytes)};
    }
    if (ok) entries.insert(entries.begin(), std::move(e));
  }
  return entries;
}

// Reads every part of `entry` into `parts`, checking size and sha256; returns the first problem
// ("" when all match).
std::string ReadVerified(const Entry& entry, const fs::path& dir,
                         std::map<std::string, std::string>* parts) {
  for (const auto& [name, part] : entry.parts) {
    const fs::path path = dir / part.file;
    std::string bytes;
    std::string error;
    if (!ReadWholeFile(path, &bytes, &error)) return path.string() + ": " + error;
    if (bytes.size() != part.size) {
      return path.string() + ": " + std::to_string(bytes.size()) + " bytes, the manifest says " +
             std::to_string(part.size) + " (truncated?)";
    }
    if (const std::string sha = Sha256Hex(bytes); sha != part.sha256) {
      return path.string() + ": sha256 " + sha + " does not match the manifest's " + part.sha256 +
             " (corrupted)";
    }
    parts->emplace(name, std::move(bytes));
  }
  return "";
}

// Deletes the scanned files of checkpoints not in `kept` and stale temporaries; failures are
// logged (the next Save tries again).
void Prune(const Listing& listing, const std::vector<Entry>& kept) {
  std::set<uint64_t> kept_seqs;
  for (const auto& e : kept) kept_seqs.insert(e.seq);
  std::vector<fs::path> doomed = listing.stale_temporaries;
  for (const auto& [seq, files] : listing.checkpoints) {
    if (kept_seqs.contains(seq)) continue;
    for (const auto& [name, path] : files) doomed.push_back(path);
  }
  for (const auto& path : doomed) {
    std::error_code ec;
    fs::remove(path, ec);
    if (ec) Log()->warn("cannot delete old checkpoint file {}: {}", path.string(), ec.message());
  }
}

}  // namespace

CheckpointStore::CheckpointStore(std::string directory, int keep_last, std::string latest_part)
    : directory_(std::move(directory)),
      keep_last_(keep_last),
      latest_part_(std::move(latest_part)) {
  if (directory_.empty()) throw std::invalid_argument("CheckpointStore: empty directory");
  if (keep_last_ < 1) {
    throw std::invalid_argument("CheckpointStore " + directory_ + ": keep_last " +
                                std::to_string(keep_last_) + " must be at least 1");
  }
  if (!latest_part_.empty() && !ValidPartName(latest_part_)) {
    throw std::invalid_argument("CheckpointStore " + directory_ + ": bad latest part name \"" +
                                latest_part_ + "\"");
  }
}

std::string CheckpointStore::PartPath(uint64_t seq, const std::string& part) const {
  return (std::filesystem::path(directory_) / FileName(seq, part)).string();
}

uint64_t CheckpointStore::Save(const std::vector<CheckpointPart>& parts,
                               const std::function<void(uint64_t seq)>& after_parts) {
  ValidateParts(directory_, parts, latest_part_);
  const fs::path dir(directory_);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create checkpoint directory " + directory_ + ": " +
                             ec.message());
  }

  const Manifest manifest = ReadManifest(dir);
  const Listing listing = ScanDirectory(dir);
  std::vector<Entry> entries;
  if (manifest.status == Manifest::Status::kOk) {
    entries = manifest.entries;
  } else if (!listing.checkpoints.empty()) {
    Log()->warn("{}; re-listing scanned checkpoints with checksums of their current files",
                ManifestProblem(manifest, dir));
    entries = RelistScanned(listing, dir, static_cast<size_t>(keep_last_ - 1));
  }
  uint64_t newest = entries.empty() ? 0 : entries.back().seq;
  if (!listing.checkpoints.empty()) newest = std::max(newest, listing.checkpoints.rbegin()->first);
  const uint64_t seq = newest + 1;

  // 1. The parts. A failure removes what this Save wrote: regular files named with the new seq,
  // which no file had before (anything else in the way, such as a directory, is left alone).
  std::vector<fs::path> written;
  const auto remove_written = [&] {
    for (const auto& path : written) {
      std::error_code rm_ec;
      if (fs::is_regular_file(fs::symlink_status(path, rm_ec))) fs::remove(path, rm_ec);
    }
  };
  Entry entry;
  entry.seq = seq;
  entry.unix_time = UnixNow();
  for (const auto& p : parts) {
    const std::string file = FileName(seq, p.name);
    written.push_back(dir / file);
    try {
      WriteFileAtomic((dir / file).string(), p.bytes);
    } catch (...) {
      remove_written();
      throw;
    }
    entry.parts[p.name] = PartEntry{file, p.bytes.size(), Sha256Hex(p.bytes)};
  }

  if (after_parts) after_parts(seq);

  // 2. The manifest: from here on the new checkpoint exists.
  entries.push_back(std::move(entry));
  while (entries.size() > static_cast<size_t>(keep_last_)) entries.erase(entries.begin());
  try {
    WriteFileAtomic((dir / kManifestName).string(), ManifestJson(entries));
  } catch (...) {
    // The rename may have happened before the failure (directory fsync): keep the files then.
    const Manifest now = ReadManifest(dir);
    if (now.status != Manifest::Status::kOk || now.entries.empty() ||
        now.entries.back().seq != seq) {
      remove_written();
    }
    throw;
  }

  // 3. The link.
  if (!latest_part_.empty()) {
    try {
      ReplaceSymlinkAtomic((dir / kLatestName).string(), FileName(seq, latest_part_));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("checkpoint " + std::to_string(seq) + " was saved in " + directory_ +
                               " but the link was not updated: " + e.what());
    }
  }

  // 4. Files the manifest no longer lists, and temporaries of interrupted writes.
  Prune(listing, entries);
  Log()->debug("saved checkpoint {} in {} ({} parts)", seq, directory_, parts.size());
  return seq;
}

std::optional<LoadedCheckpoint> CheckpointStore::LoadNewestValid() const {
  warnings_.clear();
  const fs::path dir(directory_);
  const auto warn = [this](const std::string& message) {
    warnings_.push_back(message);
    Log()->warn("{}", message);
  };
  const auto skip = [&](uint64_t seq, const std::string& why) {
    warn("checkpoint " + std::to_string(seq) + " skipped: " + why);
  };

  const Manifest manifest = ReadManifest(dir);
  if (manifest.status == Manifest::Status::kOk) {
    for (auto it = manifest.entries.rbegin(); it != manifest.entries.rend(); ++it) {
      LoadedCheckpoint loaded{it->seq, {}, directory_};
      const std::string problem = ReadVerified(*it, dir, &loaded.parts);
      if (problem.empty()) return loaded;
      skip(it->seq, problem);
    }
    return std::nullopt;
  }

  const Listing listing = ScanDirectory(dir);
  if (manifest.status == Manifest::Status::kMissing && listing.checkpoints.empty()) {
    return std::nullopt;  // a fresh directory: nothing to warn about
  }
  warn(ManifestProblem(manifest, dir) +
       "; scanning ckpt-* files instead: parts cannot be verified (no checksums)");
  for (const uint64_t seq : CompleteScanned(listing, dir, skip)) {
    LoadedCheckpoint loaded{seq, {}, directory_};
    std::string problem;
    for (const auto& [name, path] : listing.checkpoints.at(seq)) {
      std::string bytes;
      std::string error;
      if (!ReadWholeFile(path, &bytes, &error)) {
        problem = path.string() + ": " + error;
        break;
      }
      loaded.parts.emplace(name, std::move(bytes));
    }
    if (problem.empty()) return loaded;
    skip(seq, problem);
  }
  return std::nullopt;
}

std::vector<uint64_t> CheckpointStore::Kept() const {
  std::vector<uint64_t> seqs;
  for (const auto& e : ReadManifest(fs::path(directory_)).entries) seqs.push_back(e.seq);
  return seqs;
}

}  // namespace pursuit::core
