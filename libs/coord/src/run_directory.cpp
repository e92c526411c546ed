#include "pursuit/coord/run_directory.hpp"

#include <ctime>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "pursuit/core/atomic_file.hpp"
#include "pursuit/core/errors.hpp"

namespace pursuit::coord {

RunDirectory::RunDirectory(std::string path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path_) && !fs::is_empty(path_, ec)) {
    throw core::UsageError("--out " + path_ +
                           ": directory exists and is not empty; choose another run directory");
  }
  fs::create_directories(path_, ec);
  if (ec) throw core::UsageError("--out " + path_ + ": cannot create directory: " + ec.message());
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
    metrics_.open(File("metrics.csv"), std::ios::out | std::ios::trunc);
    for (size_t i = 0; i < columns.size(); ++i) metrics_ << (i ? "," : "") << columns[i];
    metrics_ << "\n";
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
