#include "sandfish/scene/value.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace sandfish::scene {
namespace fs = std::filesystem;

const Value* Value::find(const std::string& key) const {
  int i = index_of(key);
  return i < 0 ? nullptr : &map[i].second;
}
Value* Value::find(const std::string& key) {
  int i = index_of(key);
  return i < 0 ? nullptr : &map[i].second;
}
int Value::index_of(const std::string& key) const {
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i].first == key) return static_cast<int>(i);
  return -1;
}
void Value::set(const std::string& key, Value v, const SourceMark& key_mark) {
  kind = Kind::Map;
  int i = index_of(key);
  if (i >= 0) {
    map[i].second = std::move(v);
    key_marks[i] = key_mark;
  } else {
    map.emplace_back(key, std::move(v));
    key_marks.push_back(key_mark);
  }
}
void Value::erase(const std::string& key) {
  int i = index_of(key);
  if (i < 0) return;
  map.erase(map.begin() + i);
  key_marks.erase(key_marks.begin() + i);
}
const Value* Value::at_path(const std::string& dotted) const {
  const Value* v = this;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!v->is_map()) return nullptr;
    v = v->find(part);
    if (!v) return nullptr;
  }
  return v;
}

namespace {

SourceMark mark_of(const YAML::Mark& m, const std::string& origin) {
  return SourceMark{origin, m.line + 1, m.column + 1};
}

// A scene is a few hundred values; a grain list of a test scene a few
// thousand. More than this is a YAML alias bomb (aliases expand into copies)
// or a file that is not a scene.
constexpr std::size_t kMaxValues = 2'000'000;
constexpr std::uintmax_t kMaxSceneBytes = 16u << 20;

Value convert(const YAML::Node& n, const std::string& origin, std::size_t& budget) {
  if (budget == 0)
    throw SceneError(mark_of(n.Mark(), origin), "",
                     "more than 2,000,000 values (YAML aliases that expand into copies?); a "
                     "scene holds settings, and many grains belong in a bed file (bed: {file: "
                     "...})");
  --budget;
  Value v;
  v.mark = mark_of(n.Mark(), origin);
  switch (n.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      v.kind = Value::Kind::Null;
      break;
    case YAML::NodeType::Scalar:
      v.kind = Value::Kind::Scalar;
      v.scalar = n.Scalar();
      break;
    case YAML::NodeType::Sequence:
      v.kind = Value::Kind::Seq;
      for (const auto& item : n) v.seq.push_back(convert(item, origin, budget));
      break;
    case YAML::NodeType::Map:
      v.kind = Value::Kind::Map;
      for (const auto& kv : n) {
        const SourceMark km = mark_of(kv.first.Mark(), origin);
        if (!kv.first.IsScalar()) throw SceneError(km, "", "map keys must be plain names");
        const std::string key = kv.first.Scalar();
        if (key == "<<")
          throw SceneError(km, "<<",
                           "YAML merge keys ('<<') are not supported; put the shared values in "
                           "another scene file and write 'base: that.yaml' instead");
        if (v.index_of(key) >= 0) throw SceneError(km, key, "duplicate key");
        v.map.emplace_back(key, convert(kv.second, origin, budget));
        v.key_marks.push_back(km);
      }
      break;
  }
  return v;
}

}  // namespace

Value parse_yaml(const std::string& text, const std::string& origin) {
  try {
    YAML::Node root = YAML::Load(text);
    std::size_t budget = kMaxValues;
    Value v = convert(root, origin, budget);
    if (v.is_null()) {
      v.kind = Value::Kind::Map;
      v.mark = SourceMark{origin, 1, 1};
    }
    return v;
  } catch (const YAML::Exception& e) {
    throw SceneError(mark_of(e.mark, origin), "", "YAML syntax error: " + e.msg);
  }
}

std::string read_yaml_text(const std::string& path) {
  // Only a regular file of sensible size: a directory, FIFO or device would
  // block or never end (/dev/zero).
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw SceneError(SourceMark{path, 0, 0}, "", "cannot open scene file (no such file)");
  if (!fs::is_regular_file(st))
    throw SceneError(SourceMark{path, 0, 0}, "",
                     std::string("not a regular file (") +
                         (fs::is_directory(st) ? "a directory" : "a FIFO, socket or device") +
                         "); a scene is a YAML file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxSceneBytes)
    throw SceneError(SourceMark{path, 0, 0}, "",
                     "the file is " + std::to_string(size >> 20) +
                         " MiB, more than a scene's 16 MiB limit; many grains belong in a bed "
                         "file (bed: {file: ...})");
  std::ifstream in(path);
  if (!in) throw SceneError(SourceMark{path, 0, 0}, "", "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Value load_yaml_file(const std::string& path) { return parse_yaml(read_yaml_text(path), path); }

std::size_t replace_all(std::string& text, const std::string& from, const std::string& to) {
  std::size_t n = 0;
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()), ++n)
    text.replace(at, from.size(), to);
  return n;
}

void deep_merge(Value& base, const Value& over) {
  if (!base.is_map() || !over.is_map()) {
    base = over;
    return;
  }
  for (size_t i = 0; i < over.map.size(); ++i) {
    const auto& [key, val] = over.map[i];
    if (val.is_null()) {
      base.erase(key);
      continue;
    }
    Value* existing = base.find(key);
    if (existing && existing->is_map() && val.is_map()) {
      deep_merge(*existing, val);
    } else {
      base.set(key, val, over.key_marks[i]);
    }
  }
  base.mark = over.mark;
}

namespace {

// An archived study run's scene (scripts/study_archive.py) writes the study
// folder it was packed from as {study}, which YAML does not read unquoted.
// There it stands for the archive's own folder: the nearest folder above the
// scene that holds the archive's index.json, where the run's ARCHIVED.json
// lies beside the scene (as a study reads an archive it takes runs from,
// study.cpp). So an archived swim's bed.file names the archived bed.
std::string archive_folder(const std::string& path) {
  std::error_code ec;
  const fs::path dir = fs::absolute(fs::path(path), ec).lexically_normal().parent_path();
  if (ec || !fs::is_regular_file(dir / "ARCHIVED.json", ec)) return "";
  for (fs::path d = dir.parent_path(); !d.empty(); d = d.parent_path()) {
    if (fs::is_regular_file(d / "index.json", ec)) return d.string();
    if (d == d.root_path()) break;
  }
  return "";
}

// The first scalar, in document order, that holds `what`; its dotted key.
const Value* holding(const Value& v, const std::string& what, const std::string& key,
                     std::string& at) {
  if (v.is_scalar() && v.scalar.find(what) != std::string::npos) {
    at = key;
    return &v;
  }
  for (const auto& [k, c] : v.map)
    if (const Value* h = holding(c, what, key.empty() ? k : key + "." + k, at)) return h;
  for (std::size_t i = 0; i < v.seq.size(); ++i)
    if (const Value* h = holding(v.seq[i], what, key + "[" + std::to_string(i) + "]", at)) return h;
  return nullptr;
}

Value load_scene_file(const std::string& path) {
  std::string text = read_yaml_text(path);
  if (text.find(kStudyToken) == std::string::npos) return parse_yaml(text, path);
  const std::string root = archive_folder(path);
  // Outside an archive the token is refused at the first value that holds
  // it (a comment may hold it). A plain word in its place, to parse.
  const std::string with = root.empty() ? "sandfish-study-folder" : root;
  replace_all(text, kStudyToken, with);
  Value v = parse_yaml(text, path);
  std::string key;
  if (const Value* h = root.empty() ? holding(v, with, "", key) : nullptr)
    throw SceneError(
        h->mark, key,
        "'{study}' stands for the folder of the study this run was archived from "
        "(scripts/study_archive.py writes it so), and this scene lies in no study archive (no "
        "ARCHIVED.json beside it with an index.json in a folder above). Write the path in its "
        "place, or restore the archive into a study folder (/usr/bin/python3 "
        "scripts/study_archive.py restore ARCHIVE FOLDER) and run the scene there");
  return v;
}

Value load_chain(const std::string& path, std::set<std::string>& seen) {
  const std::string canon = fs::weakly_canonical(fs::path(path)).string();
  Value v = load_scene_file(path);
  if (!v.is_map()) throw SceneError(v.mark, "", "a scene file must be a map of keys");
  const Value* base = v.find("base");
  if (!base) return v;
  const SourceMark bm = base->mark;
  if (!base->is_scalar() || base->scalar.empty())
    throw SceneError(bm, "base", "expected the path of a parent scene file");
  fs::path parent = fs::path(base->scalar);
  if (parent.is_relative()) parent = fs::path(path).parent_path() / parent;
  if (!fs::exists(parent))
    throw SceneError(
        bm, "base",
        "parent scene '" + base->scalar + "' not found (looked for " + parent.string() + ")");
  if (!fs::is_regular_file(parent))
    throw SceneError(bm, "base",
                     "parent scene '" + base->scalar + "' is not a regular file (" +
                         (fs::is_directory(parent) ? "a directory" : "a FIFO, socket or device") +
                         "); name a YAML scene file");
  seen.insert(canon);
  if (seen.count(fs::weakly_canonical(parent).string()))
    throw SceneError(bm, "base", "'base:' chain loops back to " + parent.string());
  Value merged = load_chain(parent.string(), seen);
  v.erase("base");
  deep_merge(merged, v);
  return merged;
}
}  // namespace

Value load_scene_tree(const std::string& path) {
  std::set<std::string> seen;
  return load_chain(path, seen);
}

void apply_override(Value& root, const std::string& assignment) {
  const SourceMark mark{"--set " + assignment, 0, 0};
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(mark, "", "expected --set key.path=value");
  const std::string path = assignment.substr(0, eq);
  Value val = parse_yaml(assignment.substr(eq + 1), mark.file);
  // parse_yaml turns an empty document into an empty map; an empty value means null.
  if (assignment.size() == eq + 1) val = Value{};
  std::function<void(Value&)> relabel = [&](Value& x) {
    x.mark = mark;
    for (auto& m : x.key_marks) m = mark;
    for (auto& [k, c] : x.map) relabel(c);
    for (auto& c : x.seq) relabel(c);
  };
  relabel(val);
  set_path(root, path, std::move(val), mark);
}

void set_path(Value& root, const std::string& dotted, Value val, const SourceMark& mark) {
  Value* node = &root;
  std::stringstream ss(dotted);
  std::string part;
  std::vector<std::string> parts;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    Value* child = node->find(parts[i]);
    if (!child || !child->is_map()) {
      Value fresh;
      fresh.kind = Value::Kind::Map;
      fresh.mark = mark;
      node->set(parts[i], fresh, mark);
      child = node->find(parts[i]);
    }
    node = child;
  }
  if (val.is_null())
    node->erase(parts.back());
  else
    node->set(parts.back(), std::move(val), mark);
}

namespace {
void emit(YAML::Emitter& out, const Value& v) {
  switch (v.kind) {
    case Value::Kind::Null:
      out << YAML::Null;
      break;
    case Value::Kind::Scalar:
      out << v.scalar;
      break;
    case Value::Kind::Seq: {
      bool flat = true;
      for (const auto& c : v.seq) flat = flat && c.is_scalar();
      if (flat) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& c : v.seq) emit(out, c);
      out << YAML::EndSeq;
      break;
    }
    case Value::Kind::Map:
      out << YAML::BeginMap;
      for (const auto& [k, c] : v.map) {
        out << YAML::Key << k << YAML::Value;
        emit(out, c);
      }
      out << YAML::EndMap;
      break;
  }
}
}  // namespace

std::string to_yaml(const Value& v) {
  YAML::Emitter out;
  emit(out, v);
  return std::string(out.c_str()) + "\n";
}

}  // namespace sandfish::scene
