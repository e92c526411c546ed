#include "pursuit/learn/checkpoint_description.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_codec.hpp"

namespace pursuit::learn {

namespace {
constexpr std::string_view kDescriptionMagic = "pursuit-checkpoint 1\n";
constexpr size_t kMaxDescription = 16U << 20U;  // an experiment file is a few kB
}  // namespace

std::string DescribeCheckpoint(const CheckpointDescription& d, const std::string& learner_bytes) {
  const nlohmann::json j = {{"algorithm", d.algorithm},
                            {"experiment", d.experiment},
                            {"experiment_yaml", d.experiment_yaml},
                            {"trained_scenario", d.trained_scenario},
                            {"observation_size", d.observation_size},
                            {"action_low", d.action_low},
                            {"action_high", d.action_high}};
  const std::string text = j.dump();
  std::string out(kDescriptionMagic);
  out += std::to_string(text.size()) + "\n" + text;
  out += learner_bytes;
  return out;
}

DescribedCheckpoint SplitCheckpoint(std::string_view bytes) {
  if (!bytes.starts_with(kDescriptionMagic)) return {std::nullopt, bytes};
  const size_t digits_at = kDescriptionMagic.size();
  const size_t newline = bytes.find('\n', digits_at);
  if (newline == std::string_view::npos || newline == digits_at || newline - digits_at > 9) {
    throw CheckpointFormatError("checkpoint description: its length is missing");
  }
  size_t length = 0;
  for (size_t i = digits_at; i < newline; ++i) {
    if (bytes[i] < '0' || bytes[i] > '9') {
      throw CheckpointFormatError("checkpoint description: its length is not a number");
    }
    length = length * 10 + static_cast<size_t>(bytes[i] - '0');
  }
  if (length > kMaxDescription || bytes.size() - newline - 1 < length) {
    throw CheckpointFormatError("checkpoint description: cut short (" + std::to_string(length) +
                                " bytes announced)");
  }
  const std::string_view text = bytes.substr(newline + 1, length);
  CheckpointDescription d;
  try {
    const auto j = nlohmann::json::parse(text);
    d.algorithm = j.at("algorithm").get<std::string>();
    d.experiment = j.value("experiment", "");
    d.experiment_yaml = j.value("experiment_yaml", "");
    d.trained_scenario = j.value("trained_scenario", "");
    d.observation_size = j.value("observation_size", 0);
    d.action_low = j.value("action_low", std::vector<double>{});
    d.action_high = j.value("action_high", std::vector<double>{});
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointFormatError(std::string("checkpoint description: ") + e.what());
  }
  return {d, bytes.substr(newline + 1 + length)};
}

std::optional<CheckpointDescription> ReadCheckpointDescription(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::UsageError("checkpoint " + path + ": cannot open");
  // Only the description is read: the learner's bytes after it (a replay buffer among them) can
  // be many megabytes, and whoever acts with the checkpoint reads them anyway.
  std::string head(kDescriptionMagic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (!in || head != kDescriptionMagic) return std::nullopt;
  std::string length_line;
  std::getline(in, length_line);
  size_t length = 0;
  if (length_line.size() <= 9 &&
      length_line.find_first_not_of("0123456789") == std::string::npos && !length_line.empty()) {
    length = std::stoul(length_line);
  }
  std::string text(std::min(length, kMaxDescription), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  try {  // SplitCheckpoint checks the length line and the JSON, and says what is wrong
    return SplitCheckpoint(head + length_line + "\n" + text).description;
  } catch (const CheckpointFormatError& e) {
    throw CheckpointFormatError("checkpoint " + path + ": " + e.what());
  }
}

}  // namespace pursuit::learn
