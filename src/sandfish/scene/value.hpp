#pragma once
// A YAML document as a tree that remembers where every value came from, so
// that errors can name file:line:column even after `base:` merges and
// `--set` overrides. yaml-cpp nodes lose the file name; this keeps it.
#include <string>
#include <utility>
#include <vector>

#include "sandfish/errors.hpp"

namespace sandfish::scene {

struct Value {
  enum class Kind { Null, Scalar, Map, Seq };
  Kind kind = Kind::Null;
  std::string scalar;                              // Kind::Scalar
  std::vector<std::pair<std::string, Value>> map;  // Kind::Map, in file order
  std::vector<SourceMark> key_marks;               // mark of each map key
  std::vector<Value> seq;                          // Kind::Seq
  SourceMark mark;                                 // where this value starts

  bool is_map() const { return kind == Kind::Map; }
  bool is_seq() const { return kind == Kind::Seq; }
  bool is_scalar() const { return kind == Kind::Scalar; }
  bool is_null() const { return kind == Kind::Null; }
  // Child of a map, or nullptr.
  const Value* find(const std::string& key) const;
  Value* find(const std::string& key);
  // Index of a key in a map, or -1.
  int index_of(const std::string& key) const;
  // Insert or replace a map entry, keeping order.
  void set(const std::string& key, Value v, const SourceMark& key_mark);
  void erase(const std::string& key);
  // A value at a dotted path ("time.dt"), or nullptr.
  const Value* at_path(const std::string& dotted) const;
};

// Parse YAML text; `origin` names the file in marks and errors.
Value parse_yaml(const std::string& text, const std::string& origin);
// A scene file's text: a regular file within the scene size limit (throws
// SceneError naming the file otherwise, or if unreadable).
std::string read_yaml_text(const std::string& path);
// Parse a file (throws SceneError naming the file if unreadable).
Value load_yaml_file(const std::string& path);
// What scripts/study_archive.py writes in place of the study folder it
// packed. A scene in an archive reads it as the archive's folder
// (load_scene_tree); a study taking runs from an archive, as that folder.
inline const std::string kStudyToken = "{study}";
// Every `from` in text replaced by `to`, left to right; how many.
std::size_t replace_all(std::string& text, const std::string& from, const std::string& to);
// Load a scene file and resolve its `base:` chain (deep merge, child wins;
// a child value of null removes the parent's entry). Cycles are refused.
Value load_scene_tree(const std::string& path);
// Deep-merge `over` into `base`.
void deep_merge(Value& base, const Value& over);
// Set the value at a dotted path ("time.dt"), creating sections on the way
// (a scalar in the way is replaced by a section); a null value erases the key.
void set_path(Value& root, const std::string& dotted, Value v, const SourceMark& mark);
// Apply one `--set key.path=value` override; the value is parsed as YAML.
void apply_override(Value& root, const std::string& assignment);
// Emit as YAML text (block style, comments dropped).
std::string to_yaml(const Value& v);

}  // namespace sandfish::scene
