#pragma once
// The scene schema: one table that drives validation, defaults, `sandfish
// check` and the reference page docs/scene-reference.md (a test keeps the
// page in step with this table).
#include <limits>
#include <string>
#include <vector>

#include "sandfish/scene/value.hpp"

namespace sandfish::scene {

enum class Type {
  Map,          // a section of keys
  Float,        // a real number
  Int,          // an integer
  Bool,         // true / false
  String,       // free text
  Enum,         // one of `choices`
  Path,         // a file that must exist; resolved relative to the file that names it
  OutPath,      // a file or folder to write; resolved relative to the working directory
  Vec3,         // [x, y, z]
  FloatList,    // [a, b, ...]
  Vec3List,     // [[x, y, z], ...]
  FloatOrAuto,  // a real number or the word 'auto'
  MapList,      // a list of sections, each with the keys in `fields` (study stages)
  AnyMap,       // a section of free keys (scene keys in a study), checked by its user
  StringList,   // [a, b, ...] of words
};

struct Field {
  std::string key;
  Type type = Type::Float;
  std::string def;   // default as YAML text; empty: no default
  std::string unit;  // SI unit, "" for dimensionless
  std::string doc;
  bool required = false;  // must be given (no default)
  bool section = false;   // optional section: absent means "not built"
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::string why;                   // the reason for the range (docs and refusals)
  std::vector<std::string> choices;  // Enum
  std::vector<Field> fields;         // Map

  // Chainable builders.
  Field& range(double lo, double hi, bool lo_exclusive = false) {
    min = lo;
    max = hi;
    min_exclusive = lo_exclusive;
    return *this;
  }
  Field& positive() { return range(0, std::numeric_limits<double>::infinity(), true); }
  Field& nonnegative() { return range(0, std::numeric_limits<double>::infinity(), false); }
  Field& because(std::string reason) {
    why = std::move(reason);
    return *this;
  }
};

// The root schema of a scene file.
const Field& scene_schema();

// Validate `in` against `schema` and return a tree with every default filled
// in and every Path made absolute. Throws SceneError at the first problem.
Value resolve(const Field& schema, const Value& in);

// The reference page (Markdown) generated from the schema.
std::string schema_markdown(const Field& schema);
// The same for another file's schema (the study file), under its own title
// and opening paragraph.
std::string schema_markdown(const Field& schema, const std::string& title,
                            const std::string& intro);

// `tree` with every relative Path value made absolute (relative to the file
// that set it, as resolve() does) without requiring the file to exist yet.
Value absolute_paths(const Field& schema, Value tree);

// The field a dotted key ("swimmer.body") names in `schema`, or nullptr.
const Field* field_at(const Field& schema, const std::string& dotted);

// Nearest of `candidates` to `word` by edit distance, or "" if none is close.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace sandfish::scene
