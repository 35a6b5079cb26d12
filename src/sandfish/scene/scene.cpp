#include "sandfish/scene/scene.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>

#include "sandfish/defaults.hpp"
#include "sandfish/scene/schema.hpp"

namespace sandfish::scene {

namespace {

const Value& need(const Value& v, const std::string& path) {
  const Value* x = v.at_path(path);
  if (!x) throw SceneError(v.mark, path, "internal: resolved scene lacks this key");
  return *x;
}
double num(const Value& v, const std::string& path) { return std::stod(need(v, path).scalar); }
Vec3 vec3(const Value& v) {
  return {std::stod(v.seq[0].scalar), std::stod(v.seq[1].scalar), std::stod(v.seq[2].scalar)};
}
std::vector<double> floats(const Value& v) {
  std::vector<double> out;
  for (const auto& c : v.seq) out.push_back(std::stod(c.scalar));
  return out;
}
std::vector<Vec3> vec3s(const Value& v) {
  std::vector<Vec3> out;
  for (const auto& c : v.seq) out.push_back(vec3(c));
  return out;
}
// A section's `mesh` if given, else the shipped asset file of that name.
std::string mesh_or_asset(const Value& section, const std::string& asset_file) {
  return section.find("mesh") ? need(section, "mesh").scalar
                              : std::string(SANDFISH_ASSET_DIR) + "/" + asset_file;
}
// A run name as one safe folder name: letters, digits, '.', '-' and '_'
// kept, anything else (a '/', a space, bytes that are not ASCII) as '_';
// never "", "." or "..". (`name: ../../x` wrote outside runs/.)
std::string folder_name(const std::string& name) {
  std::string out;
  for (const unsigned char c : name)
    out += (std::isalnum(c) && c < 128) || c == '.' || c == '-' || c == '_' ? static_cast<char>(c)
                                                                            : '_';
  if (out.empty() || out == "." || out == "..") out = "scene";
  return out;
}

std::optional<double> auto_or(const Value& v) {
  if (v.scalar == "auto") return std::nullopt;
  return std::stod(v.scalar);
}

}  // namespace

Scene build_scene(const Value& merged, const std::string& source) {
  Scene s;
  s.source = source;
  s.resolved = resolve(scene_schema(), merged);
  s.resolved_yaml = to_yaml(s.resolved);
  const Value& r = s.resolved;
  s.kind = need(r, "kind").scalar;
  s.name = need(r, "name").scalar;
  if (s.name.empty())
    s.name = source.empty() ? "scene" : std::filesystem::path(source).stem().string();
  s.seed = static_cast<std::uint64_t>(std::stoll(need(r, "seed").scalar));
  s.threads = std::stoi(need(r, "threads").scalar);

  s.time.duration = num(r, "time.duration");
  s.time.dt = auto_or(need(r, "time.dt"));
  s.time.dt_mark = need(r, "time.dt").mark;
  s.time.steps_per_contact = num(r, "time.steps_per_contact");
  s.time.min_steps_per_contact = num(r, "time.min_steps_per_contact");
  s.time.impact_speed = num(r, "time.impact_speed");
  s.time.neighbour_skin = num(r, "time.neighbour_skin");

  auto& m = s.material;
  m.density = num(r, "material.density");
  m.k = num(r, "material.k");
  m.G_n = num(r, "material.G_n");
  m.mu_pp = num(r, "material.mu_pp");
  m.mu_pw = num(r, "material.mu_pw");
  m.mu_bp = num(r, "material.mu_bp");
  m.slip_kappa = num(r, "material.slip_kappa");
  m.contact_law = need(r, "material.contact_law").scalar;
  m.poisson_ratio = num(r, "material.poisson_ratio");
  m.rolling_friction = num(r, "material.rolling_friction");
  if (m.rolling_friction > 0 && m.contact_law == "paper")
    throw SceneError(need(r, "material.rolling_friction").mark, "material.rolling_friction",
                     "rolling resistance is part of the hertz_mindlin law; set "
                     "material.contact_law: hertz_mindlin, or rolling_friction: 0");
  s.gravity = vec3(need(r, "gravity"));
  s.container = vec3(need(r, "container.size"));
  for (int d = 0; d < 3; ++d)
    if (!(s.container[d] > 0))
      throw SceneError(need(r, "container.size").mark, "container.size", "every side must be > 0");

  if (const Value* g = r.find("grains")) {
    GrainsCfg c;
    c.diameter = floats(need(*g, "diameter"));
    c.positions = vec3s(need(*g, "positions"));
    c.velocities = vec3s(need(*g, "velocities"));
    c.angular_velocities = vec3s(need(*g, "angular_velocities"));
    const size_t n = c.positions.size();
    auto count_ok = [&](size_t k, const char* key) {
      if (k != 0 && k != n)
        throw SceneError(need(*g, key).mark, std::string("grains.") + key,
                         "expected " + std::to_string(n) +
                             " entries (one per grain) or none, got " + std::to_string(k));
    };
    if (c.diameter.size() != 1 && c.diameter.size() != n)
      throw SceneError(need(*g, "diameter").mark, "grains.diameter",
                       "expected one diameter or one per grain (" + std::to_string(n) + ")");
    for (double d : c.diameter)
      if (!(d > 0)) throw SceneError(need(*g, "diameter").mark, "grains.diameter", "must be > 0");
    count_ok(c.velocities.size(), "velocities");
    count_ok(c.angular_velocities.size(), "angular_velocities");
    s.grains = c;
  }
  if (const Value* p = r.find("pour")) {
    PourCfg c;
    c.diameters = floats(need(*p, "diameters"));
    c.fractions = floats(need(*p, "fractions"));
    c.count = std::stoll(need(*p, "count").scalar);
    c.volume_fraction = num(*p, "volume_fraction");
    c.spacing = num(*p, "spacing");
    c.jitter = num(*p, "jitter");
    c.drop_speed = num(*p, "drop_speed");
    c.target_height = auto_or(need(*p, "target_height"));
    c.preparation_friction = auto_or(need(*p, "preparation_friction"));
    c.target_volume_fraction = auto_or(need(*p, "target_volume_fraction"));
    c.target_tolerance = num(*p, "target_tolerance");
    c.anneal_rate = num(*p, "anneal_rate");
    c.settle_speed = num(*p, "settle_speed");
    c.settle_quantile = num(*p, "settle_quantile");
    c.settle_time_max = num(*p, "settle_time_max");
    c.relax_time = num(*p, "relax_time");
    if (c.diameters.empty() || c.diameters.size() != c.fractions.size())
      throw SceneError(
          need(*p, "fractions").mark, "pour.fractions",
          "expected one fraction per diameter (" + std::to_string(c.diameters.size()) + ")");
    double sum = 0;
    for (double f : c.fractions) sum += f;
    if (std::abs(sum - 1.0) > 1e-9)
      throw SceneError(need(*p, "fractions").mark, "pour.fractions",
                       fmt::format("fractions must sum to 1, they sum to {:g}", sum));
    for (double d : c.diameters)
      if (!(d > 0)) throw SceneError(need(*p, "diameters").mark, "pour.diameters", "must be > 0");
    // Below random loose packing for the working friction no bed holds still
    // (docs/physics.md, 'Preparing a bed at a chosen packing', measured).
    if (c.target_volume_fraction && m.mu_pp <= defaults::loose_limit_friction &&
        m.rolling_friction == 0 && *c.target_volume_fraction < defaults::loose_limit_phi)
      throw SceneError(
          need(*p, "target_volume_fraction").mark, "pour.target_volume_fraction",
          fmt::format(
              "an interior volume fraction of {:g} is looser than any bed with mu_pp = {:g} and "
              "no rolling resistance holds: beds deposited at 0.60 collapse to {:g} "
              "(hertz_mindlin) or creep to 0.62-0.63 (the paper law) within 0.3 s of taking the "
              "working law (docs/physics.md, 'Preparing a bed at a chosen packing'). Choose a "
              "target from {:g} (hertz_mindlin; the paper law holds from its natural pour, "
              "about 0.628) up to about 0.64; the paper's own 0.60 is the container measure "
              "(pour.volume_fraction), which the natural pour meets",
              *c.target_volume_fraction, m.mu_pp, defaults::loose_limit_phi,
              defaults::loose_limit_phi));
    s.pour = c;
  }
  if (const Value* b = r.find("bed")) {
    BedCfg c;
    c.file = need(*b, "file").scalar;
    c.format = need(*b, "format").scalar;
    c.length_unit = num(*b, "length_unit");
    if (c.format == "auto") {
      const std::string ext = std::filesystem::path(c.file).extension().string();
      c.format = ext == ".data" || ext == ".lmp"         ? "lammps-data"
                 : ext == ".csv"                         ? "csv"
                 : ext == ".dump" || ext == ".lammpstrj" ? "lammps-dump"
                                                         : "sandfish";
    }
    s.bed = c;
  }
  if (const Value* w = r.find("swimmer")) {
    SwimmerCfg c;
    c.body = need(*w, "body").scalar;
    c.mesh = mesh_or_asset(*w, c.body + "_body.obj");
    c.scale = num(*w, "scale");
    c.segments = std::stoi(need(*w, "segments").scalar);
    c.mass = num(*w, "mass");
    c.a_over_lambda = num(*w, "a_over_lambda");
    c.frequency = num(*w, "frequency");
    c.periods = num(*w, "periods");
    c.incline_deg = num(*w, "incline_deg");
    c.heading_deg = num(*w, "heading_deg");
    c.position = vec3(need(*w, "position"));
    c.actuation_start = num(*w, "actuation_start");
    c.solver = need(*w, "solver").scalar;
    c.solver_iterations = std::stoi(need(*w, "solver_iterations").scalar);
    c.steps_per_cycle = std::stoi(need(*w, "steps_per_cycle").scalar);
    c.max_tracking_error = num(*w, "max_tracking_error");
    c.depth = auto_or(need(*w, "depth"));
    c.coupling_substeps = std::stoi(need(*w, "coupling_substeps").scalar);
    c.active_margin = num(*w, "active_margin");
    s.swimmer = c;
  }

  s.output.dir = r.at_path("output.dir") ? need(r, "output.dir").scalar : "";
  if (s.output.dir.empty()) s.output.dir = "runs/" + folder_name(s.name);
  s.output.thermo_interval = num(r, "output.thermo_interval");
  s.output.observables_interval = num(r, "output.observables_interval");
  s.output.snapshot_interval = num(r, "output.snapshot_interval");
  for (const auto& w : need(r, "output.snapshot_fields").seq)
    s.output.snapshot_fields.push_back(w.scalar);
  s.output.checkpoint_interval = num(r, "output.checkpoint_interval");

  // What each kind needs.
  const SourceMark kind_mark = need(r, "kind").mark;
  const int sources = (s.grains ? 1 : 0) + (s.pour ? 1 : 0) + (s.bed ? 1 : 0);
  if (s.kind == "grains" && sources != 1)
    throw SceneError(kind_mark, "kind",
                     "a 'grains' scene needs exactly one grain source: a 'grains', 'pour' or "
                     "'bed' section (this scene has " +
                         std::to_string(sources) + ")");
  if (const Value* f = r.find("rft")) {
    RftCfg c;
    c.model = need(*f, "model").scalar;
    c.depth = num(*f, "depth");
    c.cycles = std::stoi(need(*f, "cycles").scalar);
    c.steps_per_cycle = std::stoi(need(*f, "steps_per_cycle").scalar);
    if (f->find("kinematics")) c.kinematics = need(*f, "kinematics").scalar;
    for (int law = 0; law < 2; ++law) {
      const std::string key = law ? "head_law" : "body_law";
      auto& dst = law ? c.head_law : c.body_law;
      dst = {.C_S = num(*f, key + ".C_S"),
             .C_F = num(*f, key + ".C_F"),
             .C_L = num(*f, key + ".C_L"),
             .gamma = num(*f, key + ".gamma"),
             .rate = num(*f, key + ".rate")};
    }
    c.law_speed = num(*f, "law_speed");
    s.rft = c;
  }
  if (const Value* d = r.find("drag")) {
    DragCfg c;
    c.rod = need(*d, "rod").scalar;
    c.mesh = mesh_or_asset(*d, "rod_" + c.rod + ".obj");
    c.scale = num(*d, "scale");
    c.depth = num(*d, "depth");
    c.position = vec3(need(*d, "position"));
    c.motion = need(*d, "motion").scalar;
    c.speed = num(*d, "speed");
    c.angle_deg = num(*d, "angle_deg");
    c.heading_deg = num(*d, "heading_deg");
    c.amplitude = num(*d, "amplitude");
    c.frequency = num(*d, "frequency");
    c.start_time = num(*d, "start_time");
    c.average_from = num(*d, "average_from");
    c.active_margin = num(*d, "active_margin");
    if (d->find("kinematics")) c.kinematics = need(*d, "kinematics").scalar;
    c.first_link = static_cast<int>(num(*d, "first_link"));
    c.last_link = static_cast<int>(num(*d, "last_link"));
    c.replay_from = num(*d, "replay_from");
    if (c.motion == "replay" && c.kinematics.empty())
      throw SceneError(need(*d, "motion").mark, "drag.motion",
                       "`replay` follows a recorded swim: set drag.kinematics to a swim run's "
                       "run.h5");
    s.drag = c;
  }
  if (s.kind == "drag" && (!s.drag || !s.bed || s.grains || s.pour || s.swimmer))
    throw SceneError(kind_mark, "kind",
                     "a 'drag' scene needs a 'drag' section and a 'bed' section (a bed file "
                     "written by a 'bed' scene), and no 'swimmer'");
  if (s.kind == "rft" && (!s.swimmer || !s.rft || sources != 0))
    throw SceneError(kind_mark, "kind",
                     "an 'rft' scene needs 'swimmer' and 'rft' sections and no grains");
  if (s.kind == "swim" && (!s.swimmer || !s.bed || s.grains || s.pour))
    throw SceneError(kind_mark, "kind",
                     "a 'swim' scene needs a 'swimmer' section and a 'bed' section (a bed file "
                     "written by a 'bed' scene)");
  if (s.kind == "vacuum" && (!s.swimmer || sources != 0))
    throw SceneError(kind_mark, "kind",
                     "a 'vacuum' scene needs a 'swimmer' section and no grains ('grains', "
                     "'pour' or 'bed')");
  if (s.kind == "bed" && (!s.pour || s.grains || s.bed))
    throw SceneError(kind_mark, "kind",
                     "a 'bed' scene needs a 'pour' section and no 'grains' or 'bed' section");
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  Value tree = load_scene_tree(path);
  for (const auto& o : overrides) apply_override(tree, o);
  return build_scene(tree, path);
}

Scene scene_from_text(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides) {
  Value tree = parse_yaml(text, origin);
  for (const auto& o : overrides) apply_override(tree, o);
  return build_scene(tree, "");
}

bool may_change_on_resume(const std::string& dotted) {
  static const char* const keys[] = {
      "time.duration",        "pour.settle_speed", "pour.settle_quantile",
      "pour.settle_time_max", "threads",           "name"};
  for (const char* k : keys)
    if (dotted == k) return true;
  return dotted == "output" || dotted.rfind("output.", 0) == 0;
}

bool same_number(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  const auto ra = std::from_chars(a.data(), a.data() + a.size(), x);
  const auto rb = std::from_chars(b.data(), b.data() + b.size(), y);
  return ra.ec == std::errc{} && ra.ptr == a.data() + a.size() && rb.ec == std::errc{} &&
         rb.ptr == b.data() + b.size() && x == y;
}

std::string first_difference(const Value& a, const Value& b,
                             const std::function<bool(const std::string&)>& ignored,
                             const std::string& path) {
  if (!path.empty() && ignored(path)) return {};
  const std::string here = path.empty() ? "(the whole scene)" : path;
  if (a.kind != b.kind) return here;
  switch (a.kind) {
    case Value::Kind::Null:
      return {};
    case Value::Kind::Scalar:
      // The same number written differently (0.10 and 0.1: versions print
      // defaults differently) is the same value.
      return a.scalar == b.scalar || same_number(a.scalar, b.scalar) ? std::string{} : here;
    case Value::Kind::Seq:
      if (a.seq.size() != b.seq.size()) return here;
      for (std::size_t i = 0; i < a.seq.size(); ++i)
        if (first_difference(a.seq[i], b.seq[i], ignored, "") != "") return here;
      return {};
    case Value::Kind::Map: {
      for (const auto& [k, va] : a.map) {
        const std::string sub = path.empty() ? k : path + "." + k;
        const Value* vb = b.find(k);
        if (!vb) {
          if (!ignored(sub)) return sub;
          continue;
        }
        std::string d = first_difference(va, *vb, ignored, sub);
        if (!d.empty()) return d;
      }
      for (const auto& [k, vb] : b.map) {
        const std::string sub = path.empty() ? k : path + "." + k;
        if (!a.find(k) && !ignored(sub)) return sub;
      }
      return {};
    }
  }
  return {};
}

std::string resume_conflict(const std::string& old_yaml, const Scene& now) {
  return first_difference(parse_yaml(old_yaml, "checkpoint scene"), now.resolved,
                          may_change_on_resume);
}

}  // namespace sandfish::scene
