// CheckpointStore throughput: Save (sha256 + atomic writes with fsync of each part, the manifest
// and the directory, link, pruning) and LoadNewestValid (read + sha256 of every part) of a
// checkpoint with a learner part of N MiB and a small ledger part. For reference: SHA-256 alone,
// and filling a freshly allocated N MiB buffer (page faults: what any load into new memory pays).
//
//   build/bin/pursuit_checkpoint_store_bench [--mib 8 --mib 64] [--repeats 5] [--dir /tmp/x]
//
// Figures are medians over the repeats. Loads read files the Save just wrote, so they come from
// the page cache: they measure reading + hashing, not the disk.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/sha256.hpp"

namespace {

using namespace pursuit;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string RandomBytes(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::string out(n, '\0');
  for (size_t i = 0; i + 8 <= n; i += 8) {
    const uint64_t r = rng();
    for (int b = 0; b < 8; ++b) out[i + b] = static_cast<char>(r >> (8 * b));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"CheckpointStore Save / LoadNewestValid throughput"};
  std::vector<int> mibs;
  int repeats = 5;
  std::string dir =
      (std::filesystem::temp_directory_path() / "pursuit_checkpoint_store_bench").string();
  app.add_option("--mib", mibs, "size of the learner part in MiB (repeatable; default 8 and 64)")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "timed repetitions per size")->check(CLI::PositiveNumber);
  app.add_option("--dir", dir, "scratch directory (deleted and re-created)");
  CLI11_PARSE(app, argc, argv);
  if (mibs.empty()) mibs = {8, 64};

  std::printf("dir %s, %d repeats, medians\n", dir.c_str(), repeats);
  std::printf("%8s %12s %12s %12s %12s %12s %12s\n", "MiB", "save_ms", "save_MiB/s", "load_ms",
              "load_MiB/s", "sha_MiB/s", "fresh_MiB/s");
  for (const int mib : mibs) {
    std::filesystem::remove_all(dir);
    const std::string learner = RandomBytes(static_cast<size_t>(mib) << 20, 7);
    const std::vector<core::CheckpointPart> parts = {
        {"learner", learner}, {"ledger", "{\"episodes\": 123, \"leases\": []}"}};
    core::CheckpointStore store(dir, 2);
    store.Save(parts);  // warm-up: the directory exists and a checkpoint is there to prune
    std::vector<double> save_s, load_s, sha_s, fresh_s;
    for (int r = 0; r < repeats; ++r) {
      const core::Stopwatch save_watch;
      store.Save(parts);
      save_s.push_back(save_watch.Seconds());

      const core::Stopwatch load_watch;
      const auto loaded = store.LoadNewestValid();
      load_s.push_back(load_watch.Seconds());
      if (!loaded || loaded->parts.at("learner").size() != learner.size()) {
        std::fprintf(stderr, "load failed\n");
        return 1;
      }

      const core::Stopwatch sha_watch;
      const std::string hex = core::Sha256Hex(learner);
      sha_s.push_back(sha_watch.Seconds());
      if (hex.size() != 64) return 1;

      const core::Stopwatch fresh_watch;
      std::string fresh;
      fresh.resize(learner.size());
      fresh_s.push_back(fresh_watch.Seconds());
      if (fresh[fresh.size() / 2] != '\0') return 1;
    }
    const double save = Median(save_s), load = Median(load_s), sha = Median(sha_s);
    const double fresh = Median(fresh_s);
    std::printf("%8d %12.1f %12.1f %12.1f %12.1f %12.1f %12.1f\n", mib, save * 1e3, mib / save,
                load * 1e3, mib / load, mib / sha, mib / fresh);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
