#pragma once
// The run directory of DESIGN.md §5: effective config, metrics.csv (one row per batch of
// episodes, appended and flushed as it goes so nothing recorded is lost on a crash),
// report.json (atomic), and whatever report files the caller adds.

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

namespace pursuit::coord {

class RunDirectory {
 public:
  // Creates `path` (and parents). Throws core::UsageError if it exists and is not empty, so an
  // earlier run is never overwritten.
  explicit RunDirectory(std::string path);
  // Resume mode: `path` must be an existing directory (core::UsageError otherwise); metrics.csv
  // is appended to, its header kept.
  RunDirectory(std::string path, bool resume);

  const std::string& Path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

  void WriteConfig(const std::string& yaml_text);
  void WriteReport(const nlohmann::json& report);
  void WriteText(const std::string& name, const std::string& content);

  // metrics.csv: header on first call, then one row per call.
  void AppendMetrics(const std::vector<std::string>& columns, const std::vector<double>& values);

  // Keeps metrics.csv's header and its first `rows` rows (rewritten atomically); rows beyond
  // them are appended to metrics-discarded.csv, not lost. Returns how many rows moved.
  size_t TruncateMetrics(size_t rows);

 private:
  std::string path_;
  bool resume_ = false;
  std::ofstream metrics_;
};

// "runs/<experiment>-<YYYYmmdd-HHMMSS>"
std::string DefaultRunPath(const std::string& experiment);

}  // namespace pursuit::coord
