#include "pursuit/core/config_node.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "pursuit/core/errors.hpp"

namespace pursuit::core {

void ConfigProblems::ThrowIfAny() const {
  if (!problems_.empty()) throw ConfigError(problems_);
}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path,
                       std::shared_ptr<ConfigProblems> problems)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      problems_(std::move(problems)) {}

namespace {
std::string Text(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

ConfigNode Parse(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw UsageError(origin + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " +
                     e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw UsageError(origin + ":" + std::to_string(root.Mark().line + 1) +
                     ": expected a mapping of keys at the top level");
  }
  return {root, origin, "", std::make_shared<ConfigProblems>()};
}
}  // namespace

ConfigNode ConfigNode::LoadFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UsageError(file + ": cannot open experiment file (does it exist?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), file);
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& origin) {
  return Parse(text, origin);
}

void ConfigNode::ApplyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--set " + assignment + ": expected key.path=value");
  }
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw UsageError("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  // Walk (and create) the mapping path. yaml-cpp nodes are handles, so we keep a stack of them.
  std::vector<std::string> parts;
  std::stringstream ks(key);
  for (std::string part; std::getline(ks, part, '.');) {
    if (part.empty()) throw UsageError("--set " + assignment + ": empty key segment");
    parts.push_back(part);
  }
  std::vector<YAML::Node> chain{node_};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    } else if (!next.IsMap()) {
      throw UsageError("--set " + assignment + ": '" + parts[i] + "' is not a mapping");
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

bool ConfigNode::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  YAML::Node child = Has(key) ? node_[key] : YAML::Node(YAML::NodeType::Map);
  if (Has(key) && !child.IsMap()) {
    problems_->Add(Where(key) + ": expected a mapping");
    child = YAML::Node(YAML::NodeType::Map);
  }
  return {child, file_, Path(key), problems_};
}

std::vector<ConfigNode> ConfigNode::ChildList(const std::string& key) const {
  std::vector<ConfigNode> out;
  if (!Has(key)) return out;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) {
    problems_->Add(Where(key) + ": expected a list of mappings");
    return out;
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string path = Path(key) + "[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) {
      const int line = list[i].Mark().line + 1;
      problems_->Add(file_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                     path + ": expected a mapping");
      continue;
    }
    out.emplace_back(list[i], file_, path, problems_);
  }
  return out;
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

std::string ConfigNode::Path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string ConfigNode::Where(const std::string& key) const {
  int line = node_.Mark().line + 1;
  if (node_.IsMap() && node_[key].IsDefined()) line = node_[key].Mark().line + 1;
  if (line <= 0) return file_ + ": " + Path(key);  // created by --set: no line
  return file_ + ":" + std::to_string(line) + ": " + Path(key);
}

double ConfigNode::GetDouble(const std::string& key, double fallback) const {
  if (!Has(key)) return fallback;
  try {
    const double v = node_[key].as<double>();
    if (!std::isfinite(v)) throw YAML::Exception(YAML::Mark(), "not finite");
    return v;
  } catch (const YAML::Exception&) {
    problems_->Add(Where(key) + ": expected a finite number, got '" + Text(node_[key]) + "'");
    return fallback;
  }
}

double ConfigNode::GetDouble(const std::string& key, double fallback, double lo, double hi) const {
  const double v = GetDouble(key, fallback);
  if (Has(key) && (v < lo || v > hi)) {
    std::ostringstream os;
    os << Where(key) << ": " << v << " is out of range; accepted: [" << lo << ", " << hi << "]";
    problems_->Add(os.str());
    return fallback;
  }
  return v;
}

int ConfigNode::GetInt(const std::string& key, int fallback, int lo, int hi) const {
  if (!Has(key)) return fallback;
  int v = fallback;
  try {
    v = node_[key].as<int>();
  } catch (const YAML::Exception&) {
    problems_->Add(Where(key) + ": expected an integer, got '" + Text(node_[key]) + "'");
    return fallback;
  }
  if (v < lo || v > hi) {
    problems_->Add(Where(key) + ": " + std::to_string(v) + " is out of range; accepted: [" +
                   std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return fallback;
  }
  return v;
}

bool ConfigNode::GetBool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    problems_->Add(Where(key) + ": expected true or false, got '" + Text(node_[key]) + "'");
    return fallback;
  }
}

std::string ConfigNode::GetString(const std::string& key, const std::string& fallback) const {
  if (!Has(key)) return fallback;
  if (!node_[key].IsScalar()) {
    problems_->Add(Where(key) + ": expected a string");
    return fallback;
  }
  return node_[key].as<std::string>();
}

std::string ConfigNode::GetChoice(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& accepted) const {
  const std::string v = GetString(key, fallback);
  for (const auto& a : accepted) {
    if (a == v) return v;
  }
  problems_->Add(Where(key) + ": unknown value '" + v + "'; accepted: " + JoinNames(accepted));
  return fallback;
}

std::vector<double> ConfigNode::GetDoubleList(const std::string& key,
                                              const std::vector<double>& fallback) const {
  if (!Has(key)) return fallback;
  try {
    return node_[key].as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    problems_->Add(Where(key) + ": expected a list of numbers, got '" + Text(node_[key]) + "'");
    return fallback;
  }
}

std::vector<std::string> ConfigNode::GetStringList(
    const std::string& key, const std::vector<std::string>& fallback) const {
  if (!Has(key)) return fallback;
  try {
    return node_[key].as<std::vector<std::string>>();
  } catch (const YAML::Exception&) {
    problems_->Add(Where(key) + ": expected a list of strings, got '" + Text(node_[key]) + "'");
    return fallback;
  }
}

void ConfigNode::RejectUnknownKeys(const std::vector<std::string>& known) const {
  for (const auto& k : Keys()) {
    bool ok = false;
    for (const auto& n : known) ok = ok || n == k;
    if (!ok) problems_->Add(Where(k) + ": unknown key; accepted: " + JoinNames(known));
  }
}

std::string ConfigNode::Dump() const {
  YAML::Emitter out;
  out << node_;
  return out.c_str();
}

}  // namespace pursuit::core
