#pragma once
// The one place YAML is read. A ConfigNode is a view of one YAML mapping that remembers the file
// and key path it came from; typed getters fall back to the struct's documented default and record
// a problem (file, line, key, what is accepted) instead of throwing, so that all problems of a file
// are reported at once by ConfigProblems::ThrowIfAny().

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <vector>

namespace pursuit::core {

class ConfigProblems {
 public:
  void Add(std::string problem) { problems_.push_back(std::move(problem)); }
  bool Empty() const { return problems_.empty(); }
  const std::vector<std::string>& All() const { return problems_; }
  // Throws ConfigError with every recorded problem.
  void ThrowIfAny() const;

 private:
  std::vector<std::string> problems_;
};

class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string file, std::string path,
             std::shared_ptr<ConfigProblems> problems);

  // Loads a YAML file; a missing or malformed file throws UsageError naming file and line.
  static ConfigNode LoadFile(const std::string& file);
  // Parses YAML text (e.g. scenario overrides carried in a message); `origin` names it in errors.
  static ConfigNode LoadString(const std::string& text, const std::string& origin);

  // Applies "a.b.c=value" overrides (value parsed as YAML). A malformed override throws.
  void ApplyOverride(const std::string& assignment);

  bool Has(const std::string& key) const;
  ConfigNode Child(const std::string& key) const;  // empty node when absent
  std::vector<std::string> Keys() const;
  // The mappings of a YAML sequence under `key` (e.g. a track's segments), each with the path
  // "key[i]"; empty when absent; a problem is recorded when it is not a list of mappings.
  std::vector<ConfigNode> ChildList(const std::string& key) const;

  // Each getter returns `fallback` when the key is absent, and records a problem when present but
  // not convertible (or outside [lo, hi] for the ranged forms).
  double GetDouble(const std::string& key, double fallback) const;
  double GetDouble(const std::string& key, double fallback, double lo, double hi) const;
  int GetInt(const std::string& key, int fallback, int lo, int hi) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;
  std::string GetChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& accepted) const;
  std::vector<double> GetDoubleList(const std::string& key,
                                    const std::vector<double>& fallback) const;
  std::vector<std::string> GetStringList(const std::string& key,
                                         const std::vector<std::string>& fallback) const;

  // Records a problem for keys of this mapping outside `known` (catches typos).
  void RejectUnknownKeys(const std::vector<std::string>& known) const;

  // "file:line: key.path" for messages.
  std::string Where(const std::string& key) const;
  std::string Path(const std::string& key) const;
  ConfigProblems& Problems() const { return *problems_; }
  std::shared_ptr<ConfigProblems> SharedProblems() const { return problems_; }
  const YAML::Node& Raw() const { return node_; }
  const std::string& File() const { return file_; }
  // Serialises this node back to YAML text.
  std::string Dump() const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<ConfigProblems> problems_;
};

}  // namespace pursuit::core
