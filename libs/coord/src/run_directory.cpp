#include "pursuit/coord/run_directory.hpp"

#include <ctime>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "pursuit/core/atomic_file.hpp"
#include "pursuit/core/errors.hpp"

namespace pursuit::coord {

RunDirectory::RunDirectory(std::string path) : RunDirectory(std::move(path), false) {}

RunDirectory::RunDirectory(std::string path, bool resume) : path_(std::move(path)), resume_(resume) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (resume_) {
    if (!fs::is_directory(path_, ec)) {
      throw core::UsageError("--resume " + path_ + ": no such run directory");
    }
    return;
  }
  if (fs::exists(path_) && !fs::is_empty(path_, ec)) {
    throw core::UsageError("--out " + path_ +
                           ": directory exists and is not empty; choose another run directory");
  }
  fs::create_directories(path_, ec);
  if (ec) throw core::UsageError("--out " + path_ + ": cannot create directory: " + ec.message());
}

size_t RunDirectory::TruncateMetrics(size_t rows) {
  std::ifstream in(File("metrics.csv"));
  if (!in) return 0;
  std::string line;
  std::string kept;
  std::string moved;
  size_t n = 0;
  size_t moved_rows = 0;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      kept += line + "\n";
      header = false;
    } else if (n < rows) {
      kept += line + "\n";
      ++n;
    } else if (!line.empty()) {
      moved += line + "\n";
      ++moved_rows;
    }
  }
  in.close();
  if (moved_rows == 0) return 0;
  if (metrics_.is_open()) metrics_.close();
  std::ofstream(File("metrics-discarded.csv"), std::ios::app) << moved;
  core::WriteFileAtomic(File("metrics.csv"), kept);
  return moved_rows;
}

void RunDirectory::WriteConfig(const std::string& yaml_text) {
  core::WriteFileAtomic(File("config.yaml"), yaml_text);
}

void RunDirectory::WriteReport(const nlohmann::json& report) {
  core::WriteFileAtomic(File("report.json"), report.dump(2) + "\n");
}

void RunDirectory::WriteText(const std::string& name, const std::string& content) {
  core::WriteFileAtomic(File(name), content);
}

void RunDirectory::AppendMetrics(const std::vector<std::string>& columns,
                                 const std::vector<double>& values) {
  if (!metrics_.is_open()) {
    std::error_code ec;
    const bool append = resume_ && std::filesystem::file_size(File("metrics.csv"), ec) > 0 && !ec;
    metrics_.open(File("metrics.csv"), append ? std::ios::out | std::ios::app
                                              : std::ios::out | std::ios::trunc);
    if (!append) {
      for (size_t i = 0; i < columns.size(); ++i) metrics_ << (i ? "," : "") << columns[i];
      metrics_ << "\n";
    }
  }
  for (size_t i = 0; i < values.size(); ++i) metrics_ << (i ? "," : "") << values[i];
  metrics_ << "\n";
  metrics_.flush();
}

std::string DefaultRunPath(const std::string& experiment) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::ostringstream os;
  os << "runs/" << experiment << "-" << std::put_time(&tm, "%Y%m%d-%H%M%S");
  return os.str();
}

}  // namespace pursuit::coord
