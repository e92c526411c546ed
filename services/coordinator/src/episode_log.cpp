#include "pursuit/services/episode_log.hpp"

#include <algorithm>

#include "pursuit/core/atomic_file.hpp"
#include "pursuit/services/csv_row.hpp"

namespace pursuit::services {

EpisodeLog::EpisodeLog(coord::RunDirectory& run, std::vector<std::string> figure_names)
    : run_(run), columns_{"episode", "steps", "return"} {
  columns_.insert(columns_.end(), figure_names.begin(), figure_names.end());
}

size_t EpisodeLog::Resume(const std::set<uint64_t>& done) {
  std::ifstream in(run_.File("episodes.csv"));
  std::string line;
  std::string kept;
  std::string moved;
  size_t moved_rows = 0;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (header) {  // the header of this session's columns is written below
      header = false;
      continue;
    }
    std::vector<double> row = ParseCsvRow(line);
    if (row.size() == columns_.size() && done.count(static_cast<uint64_t>(row[0])) != 0) {
      kept += line + "\n";
      rows_.push_back(std::move(row));
    } else {
      moved += line + "\n";
      ++moved_rows;
    }
  }
  in.close();
  if (moved_rows > 0) std::ofstream(run_.File("episodes-discarded.csv"), std::ios::app) << moved;
  core::WriteFileAtomic(run_.File("episodes.csv"), JoinCsvRow(columns_) + "\n" + kept);
  Open(true);
  return moved_rows;
}

void EpisodeLog::Open(bool append) {
  out_.open(run_.File("episodes.csv"), append ? std::ios::out | std::ios::app
                                              : std::ios::out | std::ios::trunc);
  if (!append) out_ << JoinCsvRow(columns_) << "\n";
}

void EpisodeLog::Append(const coord::CompletedEpisode& episode,
                        const std::vector<double>& figures) {
  if (!out_.is_open()) Open(false);
  std::vector<double> row{static_cast<double>(episode.key.episode_id),
                          static_cast<double>(episode.transitions.size()), episode.total_reward};
  row.insert(row.end(), figures.begin(), figures.end());
  row.resize(columns_.size(), 0.0);
  out_ << JoinCsvRow(row) << "\n";
  out_.flush();  // nothing recorded is lost on a crash
  rows_.push_back(std::move(row));
}

nlohmann::json EpisodeLog::Training() const {
  if (rows_.empty()) return nullptr;
  std::vector<std::vector<double>> by_id = rows_;
  std::sort(by_id.begin(), by_id.end(),
            [](const auto& a, const auto& b) { return a[0] < b[0]; });
  const size_t n = by_id.size();
  const size_t bins = std::min<size_t>(kBins, n);
  nlohmann::json out = {{"names", std::vector<std::string>(columns_.begin() + 3, columns_.end())},
                        {"bins", nlohmann::json::array()}};
  for (size_t b = 0; b < bins; ++b) {
    const size_t begin = b * n / bins;
    const size_t end = (b + 1) * n / bins;
    std::vector<double> sum(columns_.size(), 0.0);
    for (size_t i = begin; i < end; ++i) {
      for (size_t c = 1; c < columns_.size(); ++c) sum[c] += by_id[i][c];
    }
    const double count = static_cast<double>(end - begin);
    nlohmann::json bin = {{"first_episode", static_cast<uint64_t>(by_id[begin][0])},
                          {"last_episode", static_cast<uint64_t>(by_id[end - 1][0])},
                          {"episodes", end - begin},
                          {"steps", sum[1]},
                          {"mean_return", sum[2] / count}};
    for (size_t c = 3; c < columns_.size(); ++c) bin[columns_[c]] = sum[c] / count;
    out["bins"].push_back(std::move(bin));
  }
  return out;
}

}  // namespace pursuit::services
