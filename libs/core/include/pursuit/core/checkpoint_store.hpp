#pragma once
// A crash-safe directory of numbered checkpoints.
//
//   <dir>/ckpt-000007.learner   one file per named part of checkpoint 7 (written atomically)
//   <dir>/ckpt-000007.ledger
//   <dir>/MANIFEST.json         the kept checkpoints, oldest first: seq, unix time, and per part
//                               its file name, size and sha256 (written atomically)
//   <dir>/latest -> ckpt-000007.learner   relative symbolic link to the newest `latest_part`
//
// Save writes the parts, then the manifest that lists them, then the link, then deletes the files
// of checkpoints the manifest no longer lists. A crash at any point leaves the previous manifest
// or the new one, each listing only complete files; files of an interrupted Save are never
// loaded, never overwritten (the next seq is past every ckpt-* file present) and are deleted by
// the next successful Save. LoadNewestValid verifies every part against the manifest's size and
// sha256, so a torn or corrupted file costs one checkpoint, not the run.
//
// One writer per directory at a time (no locking); readers in other processes are safe.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pursuit::core {

// Part names: 1 to 100 characters of [A-Za-z0-9._-], not starting with '.'.
struct CheckpointPart {
  std::string name;
  std::string bytes;
};

struct LoadedCheckpoint {
  uint64_t seq = 0;
  std::map<std::string, std::string> parts;  // name -> bytes
  std::string directory;                     // the store's directory
};

class CheckpointStore {
 public:
  // keep_last >= 1. latest_part names the part <dir>/latest links to; empty: no link. Throws
  // std::invalid_argument on a bad argument. Does no I/O (Save creates the directory).
  explicit CheckpointStore(std::string directory, int keep_last = 3,
                           std::string latest_part = "learner");

  // Writes a new checkpoint with seq = newest + 1 (1 for the first; past any ckpt-* file present)
  // and returns its seq. `parts` must be non-empty, with distinct valid names, and include
  // latest_part when that is set (else std::invalid_argument before any I/O). Throws
  // std::runtime_error naming the path on any I/O failure, leaving the previous checkpoints
  // intact. Failing to delete an old checkpoint's files only logs a warning (the next Save
  // retries). If MANIFEST.json is missing or unparsable, the checkpoints found by scanning are
  // re-listed in the new manifest with checksums of their files as they are now.
  // `after_parts` runs once every part is on disk and before the manifest lists them: the fault
  // tests pause there, so that a process killed in the middle of a Save is a test, not a hope.
  uint64_t Save(const std::vector<CheckpointPart>& parts,
                const std::function<void(uint64_t seq)>& after_parts = {});

  // The newest checkpoint whose every part exists and matches the manifest's size and sha256;
  // corrupt or missing ones are skipped with a logged warning, the reason recorded in Warnings().
  // If MANIFEST.json is missing or unparsable, falls back to scanning ckpt-* files: a checkpoint
  // is then valid if it has a readable file for every part name that any scanned checkpoint has,
  // and cannot be verified against checksums (a warning says so). nullopt when none is valid.
  std::optional<LoadedCheckpoint> LoadNewestValid() const;

  // Seqs listed in the manifest, oldest first; empty when it is missing or unparsable.
  std::vector<uint64_t> Kept() const;

  // Reasons recorded by the last LoadNewestValid (empty when everything it looked at was valid).
  const std::vector<std::string>& Warnings() const { return warnings_; }

  const std::string& Directory() const { return directory_; }

  // "<dir>/ckpt-000007.learner": the file of `part` of checkpoint `seq`.
  std::string PartPath(uint64_t seq, const std::string& part) const;

 private:
  std::string directory_;
  int keep_last_;
  std::string latest_part_;
  mutable std::vector<std::string> warnings_;
};

}  // namespace pursuit::core
