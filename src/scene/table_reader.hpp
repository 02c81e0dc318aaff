#pragma once
// Typed, checked access to a TOML scene. Every key read is remembered, so that
// any key left over is reported as unknown; every default used is written back
// into the table, so the table becomes the fully resolved scene.
// Errors are one line: "<file or --set key>: <key path>: <what is wrong>".
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}
}  // namespace toml

namespace millsim {

struct SceneContext {
  std::string source;                   // the scene file name, for messages
  std::set<std::string> overridden;     // key paths set with --set
  std::set<std::string> used;           // key paths read
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
};

class TableReader {
 public:
  TableReader(toml::table* t, std::string prefix, SceneContext* ctx) : t_(t), prefix_(std::move(prefix)), ctx_(ctx) {}

  bool has(const std::string& key) const;
  double number(const std::string& key, std::optional<double> fallback = std::nullopt) const;
  double positive(const std::string& key, std::optional<double> fallback = std::nullopt) const;
  double in_range(const std::string& key, double lo, double hi, std::optional<double> fallback = std::nullopt) const;
  std::int64_t integer(const std::string& key, std::optional<std::int64_t> fallback = std::nullopt) const;
  // The same for keys held as int (counts, pixels): refused, not wrapped, outside int's range.
  int int32(const std::string& key, std::optional<int> fallback = std::nullopt) const;
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) const;
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt) const;  // true/false (or 1/0)
  Vec3 vec3(const std::string& key, std::optional<Vec3> fallback = std::nullopt) const;
  Mat3 mat3(const std::string& key) const;  // [[a,b,c],[d,e,f],[g,h,i]], no default
  std::vector<std::string> strings(const std::string& key) const;

  // The node itself (marked read), for callers with their own value shapes; null if absent.
  const toml::node* raw(const std::string& key) const;
  TableReader table(const std::string& key) const;               // created empty if absent
  std::vector<TableReader> tables(const std::string& key) const; // an array of tables, may be empty

  std::string path(const std::string& key) const { return prefix_ + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const { ctx_->fail(path(key), what); }
  SceneContext& context() const { return *ctx_; }

 private:
  toml::table* t_;
  std::string prefix_;
  SceneContext* ctx_;
};

// Parses and applies "key=value" overrides (dotted path, array index as a number:
// "interactions.0.kn=2e4"); the value is read as TOML, or as a string if it is not.
void apply_override(toml::table& root, const std::string& assignment, SceneContext& ctx);

// Parses TOML text into `out`; a syntax error becomes InputError "SOURCE:LINE: what".
void parse_toml(const std::string& text, const std::string& source, toml::table& out);
// The same from a file; "PATH: cannot read" when it cannot be opened.
void parse_toml_file(const std::string& path, toml::table& out);

// Reports the first key of the table that was never read.
void reject_unknown_keys(const toml::table& root, const SceneContext& ctx);

}  // namespace millsim
