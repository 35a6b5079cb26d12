#include "sandfish/study/study.hpp"

#include <fmt/format.h>
#include <fnmatch.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/scene/schema.hpp"
#include "sandfish/version.hpp"

namespace sandfish::study {
namespace fs = std::filesystem;
using scene::Field;
using scene::Type;
using scene::Value;

namespace {

Field key(std::string name, Type type, std::string def, std::string doc, bool required = false) {
  Field f;
  f.key = std::move(name);
  f.type = type;
  f.def = std::move(def);
  f.doc = std::move(doc);
  f.required = required;
  return f;
}

Field build_study_schema() {
  Field stage;
  stage.type = Type::MapList;
  stage.key = "stages";
  stage.required = true;
  stage.doc =
      "The stages, run in order; a stage whose `inputs` name an earlier stage starts each run "
      "when the run it reads has finished.";
  stage.fields = {
      key("name", Type::String, "", "The stage's name: its folder in the study folder.", true),
      key("scene", Type::Path, "",
          "The base scene of every run of the stage (relative to the study file).", true),
      key("set", Type::AnyMap, "",
          "Scene keys (dotted, as `--set` takes them) set in every run: `{time.duration: 0.3}`."),
      key("grid", Type::AnyMap, "",
          "Scene keys, each with a list of values: every combination is a point (the first key "
          "varies slowest). `{swimmer.body: [uniform, tapered], swimmer.frequency: [2, 4]}`."),
      key("zip", Type::AnyMap, "",
          "Scene keys with lists of one length, taken together: entry i of every list is one "
          "point (combined with each grid point). `{swimmer.a_over_lambda: [0.16, 0.22], "
          "swimmer.incline_deg: [22, 0]}`."),
      key("inputs", Type::AnyMap, "",
          "Scene keys set to a file of an earlier stage's run, as `stage/file`: `{bed.file: "
          "beds/bed.h5}` gives each run the bed of the same seed (and of the same value of every "
          "key both stages vary). A `grid` or `zip` key `match.<key>` is not set in this stage's "
          "scenes: it picks the input run whose `<key>` has that value (a rod replaying the "
          "`swims` stage's heads: `{match.swimmer.body: [uniform, tapered]}`)."),
      key("per_seed", Type::Bool, "true",
          "One run per seed of `seeds` (the scene's `seed` key); false: one run per point with "
          "the scene's own seed."),
      key("seeds", Type::FloatList, "[]",
          "The seeds of this stage, some of the study's `seeds` (empty: all of them): a costly "
          "sweep in one bed per point beside four-bed ensembles of the same study."),
      key("threads", Type::Int, "0", "Threads per run of this stage (0: the study's `threads`)."),
  };
  stage.fields.back().range(0, 1024);
  Field compare;
  compare.type = Type::MapList;
  compare.key = "compare";
  compare.doc =
      "Differences between points: for every pair of points of `stage` whose `key` is `a` and "
      "`b` and whose other parameters agree, mean(a) - mean(b) of every summary number with its "
      "95 % interval (Welch's, or of the per-seed differences with `paired`).";
  compare.fields = {
      key("stage", Type::String, "", "The stage whose points are compared.", true),
      key("key", Type::String, "", "The varied scene key (`swimmer.body`).", true),
      key("a", Type::String, "", "Its value on the first side (`tapered`).", true),
      key("b", Type::String, "", "Its value on the second side (`uniform`).", true),
      key("paired", Type::Bool, "false",
          "Pair the runs by seed (both sides in the same beds): the interval of the mean "
          "per-seed difference, Student t with n - 1 degrees of freedom, instead of Welch's. "
          "Narrower where the bed explains much of the spread."),
  };
  Field slurm;
  slurm.type = Type::Map;
  slurm.key = "slurm";
  slurm.doc =
      "Options of the Slurm executor (`sandfish study --executor slurm`): one job array per "
      "stage, each run one array task with `threads` CPUs.";
  slurm.fields = {
      key("partition", Type::String, "", "sbatch --partition (default: the cluster's)."),
      key("time_limit", Type::String, "", "sbatch --time per run, e.g. `2:00:00`."),
      key("account", Type::String, "", "sbatch --account."),
      key("mem_per_cpu", Type::String, "", "sbatch --mem-per-cpu, e.g. `2G`."),
      key("extra", Type::String, "", "Further sbatch options, as one line (`--qos=short`)."),
  };
  Field report;
  report.type = Type::Map;
  report.key = "report";
  report.doc = "What report.md and the plots show (every number is in study.h5 and study.csv).";
  report.fields = {key("keys", Type::StringList, "[]",
                       "Summary keys (dotted: `swim.mean_forward_speed_m_s`) in the tables; "
                       "empty: the headline numbers of each stage's kind.")};
  Field root;
  root.type = Type::Map;
  root.fields = {
      key("name", Type::String, "", "The study's name (default: the file's name)."),
      key("output", Type::OutPath, "",
          "The study folder (default `runs/studies/<name>`, relative to the working directory)."),
      key("seeds", Type::FloatList, "[1]",
          "Bed seeds: each point of a `per_seed` stage runs once per seed."),
      key("threads", Type::Int, "1", "Threads per run."),
      key("jobs", Type::Int, "0",
          "Runs at once on this machine (0: the cores divided by `threads`). jobs x threads may "
          "not exceed the cores."),
      stage,
      compare,
      report,
      slurm,
  };
  for (auto& f : root.fields) {
    if (f.key == "threads") f.range(1, 1024);
    if (f.key == "jobs") f.range(0, 1024);
  }
  return root;
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

// One line of YAML for a value ("tapered", "[0.02, 0.035, 0]").
std::string one_line(const Value& v) {
  if (v.is_scalar()) return v.scalar;
  if (v.is_seq()) {
    std::vector<std::string> parts;
    for (const auto& c : v.seq) parts.push_back(one_line(c));
    return "[" + join(parts, ", ") + "]";
  }
  if (v.is_map()) {
    std::vector<std::string> parts;
    for (const auto& [k, c] : v.map) parts.push_back(k + ": " + one_line(c));
    return "{" + join(parts, ", ") + "}";
  }
  return "null";
}

// A parameter value as part of a folder name: letters, digits, '.', '-',
// '_' kept; a list's separators as '_'.
std::string folder_text(const std::string& s) {
  std::string out;
  for (const unsigned char c : s) {
    if ((std::isalnum(c) && c < 128) || c == '.' || c == '-' || c == '_')
      out += static_cast<char>(c);
    else if ((c == ',' || c == ' ') && !out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "x" : out;
}

void set_at(Value& root, const std::string& dotted, Value val, const SourceMark& mark) {
  scene::set_path(root, dotted, std::move(val), mark);
}

Value scalar(const std::string& text, const SourceMark& mark) {
  Value v;
  v.kind = Value::Kind::Scalar;
  v.scalar = text;
  v.mark = mark;
  return v;
}

// A grid or zip key `match.<key>` selects input runs by their <key>.
const std::string kMatch = "match.";

// A scene key named in a study: it must exist in the scene schema.
void check_scene_key(const std::string& k, const SourceMark& mark, const std::string& where,
                     bool section_ok) {
  const Field* f = scene::field_at(scene::scene_schema(), k);
  if (!f) {
    std::vector<std::string> all;
    std::function<void(const Field&, const std::string&)> walk = [&](const Field& g,
                                                                     const std::string& p) {
      for (const auto& c : g.fields) {
        const std::string cp = p.empty() ? c.key : p + "." + c.key;
        all.push_back(cp);
        if (c.type == Type::Map) walk(c, cp);
      }
    };
    walk(scene::scene_schema(), "");
    const std::string near = scene::nearest(k, all);
    throw SceneError(mark, where + "." + k,
                     "not a scene key" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                         " (docs/scene-reference.md lists them)");
  }
  if (f->type == Type::Map && !section_ok)
    throw SceneError(mark, where + "." + k,
                     "names a whole section; vary its keys one by one (" + k + ".<key>)");
}

// Keys of a run's scene that do not change its results: its name, threads
// and where it writes (the study folder may have been moved).
bool ignored_key(const std::string& dotted) {
  return dotted == "name" || dotted == "threads" || dotted == "output" ||
         dotted.rfind("output.", 0) == 0;
}

std::vector<Point> points_of(const Value& grid, const Value& zip, const std::string& where) {
  std::vector<Param> axes_keys;
  std::vector<std::vector<Param>> axes;
  auto list_of = [&](const std::string& sect, const Value& v, size_t i) -> const Value& {
    const Value& vals = v.map[i].second;
    if (!vals.is_seq() || vals.seq.empty())
      throw SceneError(vals.mark, where + "." + sect + "." + v.map[i].first,
                       "expected a list of values ([a, b, ...]); a single value belongs in 'set'");
    return vals;
  };
  if (grid.is_map())
    for (size_t i = 0; i < grid.map.size(); ++i) {
      const Value& vals = list_of("grid", grid, i);
      std::vector<Param> ax;
      for (const auto& x : vals.seq) ax.push_back({grid.map[i].first, x, one_line(x)});
      axes.push_back(ax);
    }
  std::vector<std::vector<Param>> zipped;
  if (zip.is_map() && !zip.map.empty()) {
    size_t len = 0;
    for (size_t i = 0; i < zip.map.size(); ++i) {
      const Value& vals = list_of("zip", zip, i);
      if (i == 0) len = vals.seq.size();
      if (vals.seq.size() != len)
        throw SceneError(vals.mark, where + ".zip." + zip.map[i].first,
                         fmt::format("has {} values where '{}' has {}: zipped lists are taken "
                                     "together and need one length",
                                     vals.seq.size(), zip.map[0].first, len));
    }
    for (size_t r = 0; r < len; ++r) {
      std::vector<Param> row;
      for (const auto& [k, vals] : zip.map) row.push_back({k, vals.seq[r], one_line(vals.seq[r])});
      zipped.push_back(row);
    }
  }
  std::vector<std::vector<Param>> combos{{}};
  for (const auto& ax : axes) {
    std::vector<std::vector<Param>> next;
    for (const auto& c : combos)
      for (const auto& p : ax) {
        auto n = c;
        n.push_back(p);
        next.push_back(n);
      }
    combos = next;
  }
  if (!zipped.empty()) {
    std::vector<std::vector<Param>> next;
    for (const auto& c : combos)
      for (const auto& z : zipped) {
        auto n = c;
        n.insert(n.end(), z.begin(), z.end());
        next.push_back(n);
      }
    combos = next;
  }
  // Folder labels: the last part of each key unless two keys share it.
  std::map<std::string, int> last_count;
  std::vector<std::string> keys;
  if (!combos.empty())
    for (const auto& p : combos.front()) keys.push_back(p.key);
  auto last = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  for (const auto& k : keys) ++last_count[last(k)];
  std::vector<Point> out;
  std::set<std::string> labels;
  for (const auto& c : combos) {
    Point p;
    p.params = c;
    std::vector<std::string> parts;
    for (const auto& q : c)
      parts.push_back((last_count[last(q.key)] > 1 ? q.key : last(q.key)) + "=" +
                      folder_text(q.text));
    p.label = c.empty() ? "base" : join(parts, ",");
    if (!labels.insert(p.label).second)
      throw SceneError(
          grid.is_map() ? grid.mark : zip.mark, where,
          "two points have the same values (" + p.describe() + "); a value is listed twice");
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::string Point::describe() const {
  if (params.empty()) return "the base scene";
  std::vector<std::string> parts;
  for (const auto& p : params) parts.push_back(p.key + " = " + p.text);
  return join(parts, ", ");
}

int Study::stage_index(const std::string& n) const {
  for (size_t i = 0; i < stages.size(); ++i)
    if (stages[i].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<int> Plan::of_stage(int stage) const {
  std::vector<int> out;
  for (size_t i = 0; i < runs.size(); ++i)
    if (runs[i].stage == stage) out.push_back(static_cast<int>(i));
  return out;
}

const Field& study_schema() {
  static const Field f = build_study_schema();
  return f;
}

std::string study_reference_markdown() {
  return scene::schema_markdown(
      study_schema(), "Study file reference",
      "Generated from the schema in `src/sandfish/study/study.cpp` by `sandfish schema --study`; "
      "a test fails when this page and the schema disagree. A study is run by `sandfish study "
      "STUDY.yaml` (docs/studies.md): every stage's points (the `grid` product times the `zip` "
      "rows) times the `seeds`, each a run folder `<output>/<stage>/<point>/seed<k>` holding the "
      "scene it ran (`scene.yaml`, runnable alone with `sandfish run`). Keys under `set`, `grid`, "
      "`zip` and `inputs` are scene keys (docs/scene-reference.md), checked against the scene "
      "schema; their values are checked when each run's scene is built.");
}

namespace {

// A list of bed seeds (the study's `seeds`, a stage's): whole numbers >= 0,
// none twice; errors name `key` at the entry's line.
std::vector<std::uint64_t> seed_list(const Value& list, const std::string& key) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const auto& v : list.seq) {
    const double x = std::stod(v.scalar);
    if (x < 0 || x != std::floor(x) || x > 9.007e15)
      throw SceneError(v.mark, key, "expected whole numbers >= 0, got '" + v.scalar + "'");
    if (!seen.insert(static_cast<std::uint64_t>(x)).second)
      throw SceneError(v.mark, key, "seed " + v.scalar + " is listed twice");
    seeds.push_back(static_cast<std::uint64_t>(x));
  }
  return seeds;
}

Study build_study(const Value& raw, const std::string& file) {
  if (!raw.is_map()) throw SceneError(raw.mark, "", "a study file must be a map of keys");
  const Value r = scene::resolve(study_schema(), raw);
  Study s;
  s.file = file.empty() ? "" : fs::absolute(file).lexically_normal().string();
  s.name = r.find("name") ? r.find("name")->scalar : "";
  if (s.name.empty()) s.name = file.empty() ? "study" : fs::path(file).stem().string();
  s.output = r.find("output") ? r.find("output")->scalar : "";
  if (s.output.empty()) s.output = "runs/studies/" + s.name;
  s.output = fs::absolute(s.output).lexically_normal().string();
  s.threads = std::stoi(r.find("threads")->scalar);
  s.jobs = std::stoi(r.find("jobs")->scalar);
  s.seeds = seed_list(*r.find("seeds"), "seeds");
  if (s.seeds.empty()) throw SceneError(r.mark, "seeds", "needs at least one seed");
  const Value* stages = r.find("stages");
  if (stages->seq.empty()) throw SceneError(stages->mark, "stages", "needs at least one stage");
  for (size_t i = 0; i < stages->seq.size(); ++i) {
    const Value& v = stages->seq[i];
    const std::string where = fmt::format("stages[{}]", i);
    Stage st;
    st.mark = v.mark;
    st.name = v.find("name")->scalar;
    if (st.name.empty() || folder_text(st.name) != st.name)
      throw SceneError(v.find("name")->mark, where + ".name",
                       "'" + st.name +
                           "' cannot be a folder name; use letters, digits, '.', '-', "
                           "'_'");
    if (s.stage_index(st.name) >= 0)
      throw SceneError(v.find("name")->mark, where + ".name",
                       "a stage named '" + st.name +
                           "' comes earlier; stage names are folders and "
                           "must differ");
    st.scene = v.find("scene")->scalar;
    st.per_seed = v.find("per_seed")->scalar == "true";
    st.threads = std::stoi(v.find("threads")->scalar);
    if (const Value* ss = v.find("seeds")) {
      st.seeds = seed_list(*ss, where + ".seeds");
      for (size_t k = 0; k < st.seeds.size(); ++k)
        if (std::find(s.seeds.begin(), s.seeds.end(), st.seeds[k]) == s.seeds.end()) {
          std::string all;
          for (auto q : s.seeds) all += (all.empty() ? "" : ", ") + std::to_string(q);
          throw SceneError(ss->seq[k].mark, where + ".seeds",
                           "seed " + ss->seq[k].scalar + " is not one of the study's seeds (" +
                               all +
                               "); a stage runs some of them, so that its inputs find their "
                               "beds");
        }
      if (!st.seeds.empty() && !st.per_seed)
        throw SceneError(ss->mark, where + ".seeds",
                         "a stage with per_seed: false runs once per point; give it no seeds");
    }
    Value empty;
    empty.kind = Value::Kind::Map;
    const Value* set = v.find("set");
    st.set = set ? *set : empty;
    for (size_t k = 0; k < st.set.map.size(); ++k) {
      check_scene_key(st.set.map[k].first, st.set.key_marks[k], where + ".set", true);
      if (st.set.map[k].first == "seed" && st.per_seed)
        throw SceneError(st.set.key_marks[k], where + ".set.seed",
                         "the seed of a per_seed stage comes from 'seeds'; set per_seed: false to "
                         "give one seed");
    }
    const Value* grid = v.find("grid");
    const Value* zip = v.find("zip");
    std::optional<std::pair<SourceMark, std::string>> match_key;  // the first match.<key>
    for (const Value* g : {grid, zip}) {
      if (!g) continue;
      const std::string sect = g == grid ? ".grid" : ".zip";
      for (size_t k = 0; k < g->map.size(); ++k) {
        const std::string& gk = g->map[k].first;
        // match.<key>: not set in this stage's scenes; it picks the input
        // runs whose <key> has this value (docs/studies.md, 'Inputs').
        if (gk.rfind(kMatch, 0) == 0) {
          check_scene_key(gk.substr(kMatch.size()), g->key_marks[k], where + sect + ".match",
                          false);
          if (!match_key) match_key.emplace(g->key_marks[k], where + sect + "." + gk);
        } else
          check_scene_key(gk, g->key_marks[k], where + sect, false);
        if (gk == "seed")
          throw SceneError(g->key_marks[k], where + sect + ".seed",
                           "seeds are varied by the study's 'seeds' list, not as a parameter");
        if (st.set.find(gk) || (g == zip && grid && grid->find(gk)))
          throw SceneError(g->key_marks[k], where + sect + "." + gk,
                           "is set twice in this stage (also in 'set' or 'grid')");
      }
    }
    st.points = points_of(grid ? *grid : empty, zip ? *zip : empty, where);
    if (const Value* in = v.find("inputs"))
      for (size_t k = 0; k < in->map.size(); ++k) {
        const auto& [ik, iv] = in->map[k];
        check_scene_key(ik, in->key_marks[k], where + ".inputs", false);
        const auto slash = iv.is_scalar() ? iv.scalar.find('/') : std::string::npos;
        if (slash == std::string::npos || slash == 0 || slash + 1 == iv.scalar.size())
          throw SceneError(iv.mark, where + ".inputs." + ik,
                           "expected 'stage/file' (a file of an earlier stage's run, e.g. "
                           "beds/bed.h5), got '" +
                               one_line(iv) + "'");
        Input input{ik, iv.scalar.substr(0, slash), iv.scalar.substr(slash + 1), iv.mark};
        if (s.stage_index(input.stage) < 0) {
          std::vector<std::string> names;
          for (const auto& e : s.stages) names.push_back(e.name);
          throw SceneError(iv.mark, where + ".inputs." + ik,
                           "no earlier stage is named '" + input.stage + "'" +
                               (names.empty() ? " (this is the first stage)"
                                              : " (earlier stages: " + join(names, ", ") + ")"));
        }
        st.inputs.push_back(input);
      }
    if (match_key && st.inputs.empty())
      throw SceneError(match_key->first, match_key->second,
                       "a match key picks the input run of each point, and this stage has no "
                       "'inputs'; vary the scene key itself, or add the input it should pick");
    s.stages.push_back(st);
  }
  if (const Value* cs = r.find("compare"))
    for (size_t i = 0; i < cs->seq.size(); ++i) {
      const Value& c = cs->seq[i];
      const std::string where = fmt::format("compare[{}]", i);
      Compare cmp{c.find("stage")->scalar,
                  c.find("key")->scalar,
                  c.find("a")->scalar,
                  c.find("b")->scalar,
                  c.find("paired")->scalar == "true",
                  c.mark};
      const int si = s.stage_index(cmp.stage);
      if (si < 0)
        throw SceneError(c.find("stage")->mark, where + ".stage",
                         "no stage is named '" + cmp.stage + "'");
      const auto& pts = s.stages[si].points;
      auto has = [&](const std::string& val) {
        for (const auto& p : pts)
          for (const auto& q : p.params)
            if (q.key == cmp.key && (q.text == val || scene::same_number(q.text, val))) return true;
        return false;
      };
      for (const auto* side : {&cmp.a, &cmp.b})
        if (!has(*side))
          throw SceneError(c.find(side == &cmp.a ? "a" : "b")->mark,
                           where + (side == &cmp.a ? ".a" : ".b"),
                           "stage '" + cmp.stage + "' has no point with " + cmp.key + " = " +
                               *side + " (compare two values the stage's grid or zip lists)");
      s.compares.push_back(cmp);
    }
  for (const auto& k : r.find("report")->find("keys")->seq) s.report_keys.push_back(k.scalar);
  const Value* sl = r.find("slurm");
  auto str = [&](const char* k) { return sl->find(k) ? sl->find(k)->scalar : std::string(); };
  s.slurm = {str("partition"), str("time_limit"), str("account"), str("mem_per_cpu"), str("extra")};
  return s;
}

}  // namespace

Study load_study(const std::string& path) { return build_study(scene::load_yaml_file(path), path); }

Study study_from_text(const std::string& text, const std::string& origin) {
  return build_study(scene::parse_yaml(text, origin), origin);
}

RunState run_state(const std::string& dir) {
  const fs::path d(dir);
  if (fs::exists(d / "summary.json") && !fs::exists(d / "run.h5.partial"))
    return RunState::Finished;
  for (const char* f : {"checkpoint.h5", "run.h5.partial", "bed.h5.partial", "run.h5", "log.txt"})
    if (fs::exists(d / f)) return RunState::Partial;
  return RunState::New;
}

const char* state_name(RunState s) {
  switch (s) {
    case RunState::Finished:
      return "finished";
    case RunState::Partial:
      return "partial";
    case RunState::New:
      return "to run";
  }
  return "";
}

// Two scalars that name one existing file (a hard link of it, or one path
// written two ways) are the same input: a run taken from another study whose
// bed is a hard link of this study's bed read the very bytes this one would.
// A copy is another file, and stays a change.
bool same_file(const Value* a, const Value* b) {
  if (!a || !b || !a->is_scalar() || !b->is_scalar() || a->scalar.empty() || a->scalar == b->scalar)
    return false;  // equal text needs no file system; first_difference compares it
  std::error_code ec;
  const fs::path pa(a->scalar), pb(b->scalar);
  if (!fs::is_regular_file(pa, ec) || !fs::is_regular_file(pb, ec)) return false;
  const bool same = fs::equivalent(pa, pb, ec);
  return same && !ec;
}

// Whether `v`, at dotted key `k`, is what the scene schema gives when the key
// is left out: a scalar equal to its default, or a section that is built
// when absent (time, material) whose every key is at its default. An
// optional section (swimmer, bed) is never: leaving it out builds nothing.
bool at_default(const Value& v, const std::string& k) {
  const scene::Field* f = scene::field_at(scene::scene_schema(), k);
  if (!f) return false;
  if (v.is_scalar())
    return !f->def.empty() && (f->def == v.scalar || scene::same_number(f->def, v.scalar));
  if (!v.is_map() || f->type != scene::Type::Map || f->section) return false;
  for (const auto& [key, child] : v.map)
    if (!at_default(child, k + "." + key)) return false;
  return true;
}

// A key one scene leaves out and the other gives at its default is the same
// setting: a run written with `time.steps_per_contact: 50` is the run another
// study wrote without the key (the default as the current schema gives it).
bool default_where_absent(const Value* a, const Value* b, const std::string& dotted) {
  if ((a == nullptr) == (b == nullptr)) return false;
  return at_default(a ? *a : *b, dotted);
}

namespace {

// first_change, where `also(k, va, vb)` may pass a difference at key k too.
std::string first_change_but(
    const Value& a, const Value& b, const std::string& path,
    const std::function<bool(const std::string&, const Value*, const Value*)>& also) {
  // first_difference names keys from the top (path.k); a and b are the trees at path.
  const auto at = [&](const Value& v, const std::string& k) -> const Value* {
    if (path.empty()) return v.at_path(k);
    return k.size() <= path.size() ? &v : v.at_path(k.substr(path.size() + 1));
  };
  return scene::first_difference(
      a, b,
      [&](const std::string& k) {
        const Value* va = at(a, k);
        const Value* vb = at(b, k);
        return (also && also(k, va, vb)) || ignored_key(k) || same_file(va, vb) ||
               default_where_absent(va, vb, k);
      },
      path);
}

// A path in another study's run that names no file any more, where this
// run's names one: the input that run read was removed (its study folder
// lost or moved), so whether it was this run's input cannot be told.
bool gone_file(const Value* other, const Value* ours) {
  if (!other || !ours || !other->is_scalar() || !ours->is_scalar() ||
      other->scalar.rfind('/', 0) != 0)
    return false;
  std::error_code ec;
  return !fs::exists(fs::path(other->scalar), ec) && fs::is_regular_file(ours->scalar, ec);
}

}  // namespace

std::string first_change(const Value& a, const Value& b, const std::string& path) {
  return first_change_but(a, b, path, nullptr);
}

namespace {

// The rough cost model of a run that has not run (docs/studies.md; within
// a factor of two, and scaled by the stage's finished runs once there are
// some): grain steps at 60 ns each on one thread (the small beds' figure) plus
// a per-step cost of the body (0.8 ms per multibody step with the swimmer,
// measured on the golden swim; 0.05 ms for a rod), divided by threads^0.8.
double model_seconds(const scene::Scene& s, double grains, double steps, int threads) {
  // An active region integrates only the grains near the body: about the
  // body's box (length L = 0.12 m x scale / 0.001, width 0.3 L, height
  // 0.15 L) grown by the margin on every side, as a share of the container.
  double margin = s.swimmer && s.kind == "swim" ? s.swimmer->active_margin
                  : s.drag                      ? s.drag->active_margin
                                                : 0.0;
  double active = grains;
  if (margin > 0 && s.swimmer) {
    const double L = 0.12 * s.swimmer->scale / 0.001;
    const double box = (L + 2 * margin) * (0.3 * L + 2 * margin) * (0.15 * L + 2 * margin);
    const double vol = s.container[0] * s.container[1] * s.container[2];
    if (vol > 0) active = grains * std::min(1.0, box / vol);
  }
  // Frozen grains still cost about 10 ns each (the region's bookkeeping and
  // the neighbour grid; measured on the paper swim: 3 ms per step on 2 cores).
  double per_step = active * 60e-9 + (grains - active) * 10e-9;
  if (s.swimmer && s.kind == "swim") per_step += 0.8e-3 / std::max(1, s.swimmer->coupling_substeps);
  if (s.drag) per_step += 0.05e-3;
  if (s.kind == "vacuum") per_step += 0.3e-3;  // the multibody alone (4 s for two cycles)
  if (s.kind == "rft") per_step += 2.5e-3;     // 0.2 s for three cycles of 80 steps
  return steps * per_step / std::pow(std::max(1, threads), 0.8);
}

double simulated_time(const scene::Scene& s) {
  if (s.kind != "bed" || !s.pour) return s.time.duration;
  // A bed settles after about three fall times from the container's top.
  const double g = std::max(1e-9, std::hypot(s.gravity[0], s.gravity[1], s.gravity[2]));
  return std::min(s.pour->settle_time_max,
                  3 * std::sqrt(2 * s.container[2] / g) + s.pour->relax_time);
}

}  // namespace

Plan plan_study(const Study& st) {
  Plan plan;
  plan.study = st;
  std::vector<double> rmin;  // smallest grain radius of each run (for its consumers' dt)
  for (size_t si = 0; si < st.stages.size(); ++si) {
    const Stage& stage = st.stages[si];
    std::vector<std::optional<std::uint64_t>> seeds;
    if (stage.per_seed)
      for (auto k : stage.seeds.empty() ? st.seeds : stage.seeds) seeds.emplace_back(k);
    else
      seeds.emplace_back(std::nullopt);
    const Value base = scene::load_scene_tree(stage.scene);
    for (size_t pi = 0; pi < stage.points.size(); ++pi) {
      const Point& pt = stage.points[pi];
      for (const auto& seed : seeds) {
        PlannedRun r;
        r.stage = static_cast<int>(si);
        r.point = static_cast<int>(pi);
        r.seed = seed;
        r.threads = stage.threads > 0 ? stage.threads : st.threads;
        r.id = stage.name + "/" + pt.label + (seed ? fmt::format("/seed{}", *seed) : "");
        r.dir = (fs::path(st.output) / r.id).string();
        Value tree = base;
        for (size_t k = 0; k < stage.set.map.size(); ++k)
          set_at(tree, stage.set.map[k].first, stage.set.map[k].second, stage.set.key_marks[k]);
        for (const auto& p : pt.params)
          if (p.key.rfind(kMatch, 0) != 0) set_at(tree, p.key, p.value, p.value.mark);
        if (seed) set_at(tree, "seed", scalar(std::to_string(*seed), {st.file, 0, 0}), {});
        const SourceMark here{st.file, 0, 0};
        set_at(tree, "name", scalar(st.name + "/" + r.id, here), here);
        set_at(tree, "output.dir", scalar(r.dir, here), here);
        // Inputs: the run of the named stage with the same seed and the same
        // value of every key both stages vary.
        std::vector<std::pair<std::string, std::string>> stand_ins;
        for (const auto& in : stage.inputs) {
          const int src = st.stage_index(in.stage);
          std::vector<int> match;
          for (int q : plan.of_stage(src)) {
            const PlannedRun& o = plan.runs[q];
            if (o.seed && seed && *o.seed != *seed) continue;
            bool ok = true;
            for (const auto& op : st.stages[src].points[o.point].params)
              for (const auto& p : pt.params)
                if ((op.key == p.key || kMatch + op.key == p.key) && op.text != p.text &&
                    !scene::same_number(op.text, p.text))
                  ok = false;
            if (ok) match.push_back(q);
          }
          if (match.size() != 1)
            throw SceneError(
                in.mark, "stages." + stage.name + ".inputs." + in.key,
                fmt::format("run {} ({}{}) matches {} runs of stage '{}'; a run "
                            "needs exactly one: let '{}' vary only keys that '{}' "
                            "varies too, and give both the same per_seed",
                            r.id, pt.describe(), seed ? fmt::format(", seed {}", *seed) : "",
                            match.size(), in.stage, in.stage, stage.name));
          const PlannedRun& src_run = plan.runs[match[0]];
          r.needs.push_back(match[0]);
          const std::string file = (fs::path(src_run.dir) / in.file).string();
          set_at(tree, in.key, scalar(file, here), here);
          if (!fs::exists(file) || src_run.state != RunState::Finished) {
            r.pending_inputs = true;
            stand_ins.emplace_back(in.key, file);
          }
        }
        tree = scene::absolute_paths(scene::scene_schema(), tree);
        r.scene_yaml =
            fmt::format(
                "# Run {} of study '{}' ({}), written by sandfish study.\n# Run it alone with: "
                "sandfish run {}/scene.yaml\n",
                r.id, st.name, st.file, r.dir) +
            scene::to_yaml(tree);
        // Validate: the scene as the run will build it; an input not yet
        // written is stood in for by the stage's scene file (only its
        // existence is checked before the run reads it).
        Value check = tree;
        for (const auto& [k, f] : stand_ins) set_at(check, k, scalar(stage.scene, here), here);
        scene::Scene sc;
        try {
          sc = scene::build_scene(check, stage.scene);
        } catch (const SceneError& e) {
          throw SceneError(e.mark(), e.key(),
                           e.message() + " (in study stage '" + stage.name + "', run " + r.id +
                               ": " + pt.describe() + ")");
        }
        r.kind = sc.kind;
        double grains = 0, radius = 0;
        if (r.pending_inputs && !r.needs.empty()) {
          grains = plan.runs[r.needs[0]].est_grains;
          radius = rmin[r.needs[0]];
        } else {
          grains = run::expected_grains(sc).n;
          radius = grains > 0 ? run::smallest_radius(sc) : 0;
        }
        r.est_grains = grains;
        const run::TimeStep ts = run::choose_unchecked(sc, radius > 0 ? radius : 1e-3);
        r.est_steps = ts.dt > 0 ? simulated_time(sc) / ts.dt : 0;
        r.est_seconds = model_seconds(sc, grains, r.est_steps, r.threads);
        r.state = run_state(r.dir);
        rmin.push_back(radius);
        plan.runs.push_back(std::move(r));
      }
    }
  }
  // Where a stage has finished runs, scale its model by what they took; a
  // stage with none, by what the study's finished runs of its kind took
  // against the model (the model's error is mostly the kind's: the rod's
  // active region, the multibody's cost on this host).
  std::map<std::string, std::pair<double, double>> by_kind;  // kind -> (measured, model)
  std::vector<std::pair<double, double>> by_stage(st.stages.size(), {0.0, 0.0});
  for (const auto& r : plan.runs) {
    if (r.state != RunState::Finished) continue;
    std::ifstream in(fs::path(r.dir) / "summary.json");
    try {
      const auto j = nlohmann::json::parse(in);
      const double wall = j.at("performance").at("wall_s").get<double>();
      for (auto* sum : {&by_stage[r.stage], &by_kind[r.kind]}) {
        sum->first += wall;
        sum->second += r.est_seconds;
      }
    } catch (const std::exception&) {
    }
  }
  const auto usable = [](const std::pair<double, double>& m) {
    return m.first > 0 && m.second > 0;
  };
  for (auto& r : plan.runs) {
    if (usable(by_stage[r.stage])) {
      r.est_seconds *= by_stage[r.stage].first / by_stage[r.stage].second;
      r.est_measured = true;
    } else if (usable(by_kind[r.kind])) {
      r.est_seconds *= by_kind[r.kind].first / by_kind[r.kind].second;
      r.est_by_kind = true;
    }
  }
  return plan;
}

void check_unchanged(Plan& plan, bool replace) {
  for (auto& r : plan.runs) {
    const fs::path f = fs::path(r.dir) / "scene.yaml";
    if (!fs::exists(f) || r.state == RunState::New) continue;
    Value old;
    try {
      old = scene::load_yaml_file(f.string());
    } catch (const SceneError&) {
      old = Value{};
    }
    const Value now = scene::parse_yaml(r.scene_yaml, "the study's plan");
    const std::string k = first_change(old, now);
    if (k.empty()) continue;
    if (replace) {
      std::error_code ec;
      fs::remove_all(r.dir, ec);
      if (ec) throw IoError(r.dir + ": cannot remove the changed run: " + ec.message());
      r.state = RunState::New;
      continue;
    }
    const Value* a = old.at_path(k);
    const Value* b = now.at_path(k);
    throw SceneError(
        SourceMark{plan.study.file, 0, 0}, "",
        fmt::format("the study changed: run {} in {} holds {} results of a scene with {} = {}, "
                    "and the study now gives {}; results of two scenes are not mixed. Give the "
                    "study another 'output' folder, or run again with --replace-changed to "
                    "discard the changed runs' results",
                    r.id, plan.study.output, r.state == RunState::Finished ? "the" : "partial", k,
                    a ? one_line(*a) : "(absent)", b ? one_line(*b) : "(absent)"));
  }
}

std::vector<std::string> take_finished(Plan& plan, const std::vector<std::string>& from,
                                       std::vector<std::string>* missed) {
  // Every finished run folder (scene.yaml + summary.json) under the other
  // studies' folders, its scene parsed once.
  struct Candidate {
    fs::path dir;
    Value scene;
    std::string text;  // scene.yaml, {study} read as the folder it lies under
    bool token;        // whether it held {study}, which YAML does not read as a path
  };
  std::vector<Candidate> found;
  std::error_code ec;
  for (const std::string& other : from) {
    const fs::path root = fs::absolute(other).lexically_normal();
    if (!fs::is_directory(root, ec))
      throw IoError(other + ": no such study folder to take finished runs from (--take-from)");
    if (fs::equivalent(root, plan.study.output, ec)) continue;
    for (auto it = fs::recursive_directory_iterator(root, ec); it != fs::end(it);
         it.increment(ec)) {
      if (ec) break;
      if (!it->is_directory() || !fs::exists(it->path() / "scene.yaml")) continue;
      if (it->path().extension() == ".taking") continue;  // a taking that failed part way
      if (run_state(it->path().string()) != RunState::Finished) continue;
      try {
        // An archive (scripts/study_archive.py) writes the folder it packed
        // as {study}; its runs now lie under `root`, so a swim's bed.file
        // names the archived bed beside it.
        const std::string file = (it->path() / "scene.yaml").string();
        std::string text = scene::read_yaml_text(file);
        const bool token = scene::replace_all(text, scene::kStudyToken, root.string()) > 0;
        found.push_back({it->path(), scene::parse_yaml(text, file), text, token});
      } catch (const SceneError&) {
        // A folder whose scene does not parse is no run to take.
      }
      it.disable_recursion_pending();  // a run folder holds no runs
    }
  }
  // Where each run was written (its output.dir) and where it lies now: a
  // run taken into a study, then archived, names the folder it ran in, and
  // the runs that read its files name them there.
  std::map<fs::path, fs::path> moved;
  for (const Candidate& c : found)
    if (const Value* d = c.scene.at_path("output.dir"); d && d->is_scalar() && !d->scalar.empty())
      moved[fs::path(d->scalar).lexically_normal()] = c.dir;
  // A path naming a file that is gone, which a run wrote: the same input as
  // this run's where that run's file, where it lies now, is this run's file.
  // Each input path that names this run's file by another path, with this
  // run's path, for the candidate at hand.
  std::vector<std::pair<std::string, std::string>> now_at;
  const auto written_there = [&](const std::string&, const Value* other, const Value* ours) {
    if (same_file(other, ours)) {
      now_at.emplace_back(other->scalar, ours->scalar);
      return true;
    }
    if (!gone_file(other, ours)) return false;
    const fs::path p = fs::path(other->scalar).lexically_normal();
    const auto m = moved.find(p.parent_path());
    if (m == moved.end()) return false;
    std::error_code ec;
    const fs::path there = m->second / p.filename();
    if (!fs::is_regular_file(there, ec) || !fs::equivalent(there, ours->scalar, ec) || ec)
      return false;
    now_at.emplace_back(other->scalar, ours->scalar);
    return true;
  };
  // In plan order: a stage's inputs are taken before the runs that read
  // them, so those runs' inputs are then hard links of the other study's.
  std::vector<std::string> taken;
  for (auto& r : plan.runs) {
    if (r.state != RunState::New) continue;
    const Value now = scene::parse_yaml(r.scene_yaml, "the study's plan");
    for (const Candidate& c : found) {
      now_at.clear();
      if (!first_change_but(c.scene, now, "", written_there).empty()) continue;
      // Linked beside the planned folder (which holds at most the planned
      // scene.yaml) and renamed into place: a failure part way leaves no
      // folder that looks finished.
      const fs::path taking = r.dir + ".taking";
      fs::remove_all(taking, ec);
      fs::create_directories(taking.parent_path(), ec);
      fs::copy(c.dir, taking, fs::copy_options::recursive | fs::copy_options::create_hard_links,
               ec);
      if (!ec) fs::remove_all(r.dir, ec);
      if (!ec) fs::rename(taking, r.dir, ec);
      if (ec) {
        std::error_code ignore;
        fs::remove_all(taking, ignore);
        throw IoError(
            fmt::format("{}: cannot hard-link the finished run {} into it: {} (both "
                        "folders must be on one file system)",
                        r.dir, c.dir.string(), ec.message()));
      }
      // Its scene.yaml names its inputs by this study's paths of the same
      // files, in a new file (not written through the link), so that this
      // study's later calls find the run unchanged; an archive's {study}
      // reads as the archive folder.
      if (c.token || !now_at.empty()) {
        std::string text = c.text;
        for (const auto& [was, is] : now_at) scene::replace_all(text, was, is);
        io::write_text_atomic((fs::path(r.dir) / "scene.yaml").string(), text);
      }
      r.state = run_state(r.dir);
      taken.push_back(r.id + " <- " + c.dir.string());
      break;
    }
    if (r.state != RunState::New || !missed) continue;
    // Not taken: say so where a finished run would be this one but that an
    // input it names is gone, and how to bring it back.
    for (const Candidate& c : found) {
      std::vector<std::string> gone;
      const auto note = [&](const std::string& k, const Value* va, const Value* vb) {
        if (!gone_file(va, vb)) return false;
        gone.push_back(fmt::format("{} names {}, which is gone (this run's is {})", k, va->scalar,
                                   vb->scalar));
        return true;
      };
      if (!first_change_but(c.scene, now, "", note).empty() || gone.empty()) continue;
      std::string what;
      for (const auto& g : gone) what += (what.empty() ? "" : "; ") + g;
      missed->push_back(fmt::format(
          "{} not taken from {}: the same run but that its {}. If that was the same file, "
          "put it back there (restore the study that wrote it: scripts/study_archive.py "
          "restore ARCHIVE FOLDER) and take again",
          r.id, c.dir.string(), what));
      break;
    }
  }
  return taken;
}

std::vector<bool> select_runs(const Plan& plan, const std::vector<std::string>& only) {
  std::vector<bool> on(plan.runs.size(), only.empty());
  if (only.empty()) return on;
  for (const std::string& pat : only) {
    bool any = false;
    for (size_t i = 0; i < plan.runs.size(); ++i)
      if (::fnmatch(pat.c_str(), plan.runs[i].id.c_str(), 0) == 0) on[i] = any = true;
    if (!any)
      throw UsageError(fmt::format(
          "--only '{}' matches no run of study '{}'; run ids are stage/point/seed, e.g. '{}' "
          "(--dry-run lists the stages, plan.json every id); quote the pattern so the shell "
          "leaves its '*' alone",
          pat, plan.study.name,
          plan.runs.empty() ? std::string("beds/base/seed1") : plan.runs.back().id));
  }
  // A run's inputs come from earlier runs (stages read earlier stages), so
  // one pass from the back closes the selection over what it reads.
  for (size_t i = plan.runs.size(); i-- > 0;)
    if (on[i])
      for (int q : plan.runs[i].needs) on[q] = true;
  return on;
}

void write_plan(const Plan& plan) {
  const Study& st = plan.study;
  std::error_code ec;
  fs::create_directories(st.output, ec);
  if (ec) throw IoError(st.output + ": cannot create the study folder: " + ec.message());
  nlohmann::json j;
  j["study"] = st.file;
  j["name"] = st.name;
  j["sandfish_version"] = std::string(kVersion) + " (" + kGitVersion + ")";
  j["seeds"] = st.seeds;
  j["runs"] = nlohmann::json::array();
  for (const auto& r : plan.runs) {
    nlohmann::json jr;
    jr["id"] = r.id;
    jr["stage"] = st.stages[r.stage].name;
    jr["point"] = st.stages[r.stage].points[r.point].label;
    nlohmann::json params = nlohmann::json::object();
    for (const auto& p : st.stages[r.stage].points[r.point].params) params[p.key] = p.text;
    jr["parameters"] = params;
    if (r.seed) jr["seed"] = *r.seed;
    jr["dir"] = r.dir;
    jr["threads"] = r.threads;
    std::vector<std::string> needs;
    for (int q : r.needs) needs.push_back(plan.runs[q].id);
    jr["needs"] = needs;
    jr["estimated_s"] = r.est_seconds;
    j["runs"].push_back(jr);
    if (r.state == RunState::Finished || r.state == RunState::Partial) {
      if (fs::exists(fs::path(r.dir) / "scene.yaml")) continue;  // checked unchanged
    }
    fs::create_directories(r.dir, ec);
    if (ec) throw IoError(r.dir + ": cannot create the run folder: " + ec.message());
    io::write_text_atomic((fs::path(r.dir) / "scene.yaml").string(), r.scene_yaml);
  }
  io::write_text_atomic((fs::path(st.output) / "plan.json").string(), j.dump(2) + "\n");
  if (!st.file.empty() && fs::exists(st.file)) {
    std::ifstream in(st.file);
    std::stringstream ss;
    ss << in.rdbuf();
    io::write_text_atomic((fs::path(st.output) / "study.yaml").string(), ss.str());
  }
}

}  // namespace sandfish::study
