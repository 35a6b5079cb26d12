#include "sandfish/study/aggregate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/version.hpp"

namespace sandfish::study {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void walk(const json& j, const std::string& path, std::map<std::string, double>& scalars,
          std::map<std::string, std::vector<double>>& lists) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (path.empty() && (it.key() == "scene" || it.key() == "sandfish_version")) continue;
      walk(it.value(), path.empty() ? it.key() : path + "." + it.key(), scalars, lists);
    }
  } else if (j.is_number()) {
    scalars[path] = j.get<double>();
  } else if (j.is_array() && !j.empty()) {
    std::vector<double> v;
    for (const auto& e : j) {
      if (!e.is_number()) return;  // a list of words or of lists: not aggregated
      v.push_back(e.get<double>());
    }
    lists[path] = v;
  }
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The headline numbers of each kind, for report.md when report.keys is empty.
std::vector<std::string> headline(const std::string& kind) {
  if (kind == "swim")
    return {
        "swim.mean_forward_speed_m_s",          "swim.wave_efficiency",  "swim.mean_head_drag_n",
        "swim.mean_actuator_power_w",           "swim.head_power_share", "swim.max_yaw_deg",
        "swim.cost_of_transport_dimensionless", "performance.wall_s"};
  if (kind == "bed")
    return {"bed.volume_fraction_interior",
            "bed.coordination",
            "bed.coordination_nonrattler",
            "bed.surface_height_m",
            "bed.settle_time_s",
            "grains",
            "performance.wall_s"};
  if (kind == "drag")
    return {"drag.drag_n", "drag.drag_std_n", "drag.steady_lateral_force_n",
            "drag.mean_rise_fraction", "performance.wall_s"};
  if (kind == "rft") return {"rft.speed_m_s", "rft.wave_efficiency"};
  return {"performance.wall_s"};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string num(double x) {
  if (std::isnan(x)) return "";
  return fmt::format("{:.10g}", x);
}

// "0.2013 ± 0.0061" with the interval's half width to two significant digits.
std::string pm(const Estimate& e) {
  if (e.n == 0) return "—";
  if (e.n < 2) return fmt::format("{:.4g} (n = 1)", e.mean);
  const double h = e.half_width();
  if (!(h > 0)) return fmt::format("{:.4g} ± 0", e.mean);
  const int digits = std::max(0, 1 - static_cast<int>(std::floor(std::log10(h))));
  if (std::abs(e.mean) >= 1e5 || (std::abs(e.mean) < 1e-3 && e.mean != 0))
    return fmt::format("{:.3e} ± {:.2e}", e.mean, h);
  return fmt::format("{:.{}f} ± {:.{}f}", e.mean, digits, h, digits);
}

}  // namespace

void flatten(const std::string& text, std::map<std::string, double>& scalars,
             std::map<std::string, std::vector<double>>& lists) {
  walk(json::parse(text), "", scalars, lists);
}

std::string unit_of(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> table = {
      {"_j_per_kg_m", "J kg-1 m-1"},
      {"_m_s2", "m s-2"},
      {"_m2_s2", "m+2 s-2"},
      {"_per_s", "s-1"},
      {"_m_s", "m s-1"},
      {"_n_m", "N m"},
      {"_pa", "Pa"},
      {"_kg", "kg"},
      {"_deg", "deg"},
      {"_rad", "rad"},
      {"_hz", "Hz"},
      {"_n", "N"},
      {"_w", "W"},
      {"_j", "J"},
      {"_J", "J"},
      {"_s", "s"},
      {"_m", "m"},
  };
  for (const auto& [suffix, unit] : table)
    if (ends_with(key, suffix)) return unit;
  return "";
}

StudyResult aggregate(const Plan& plan) {
  StudyResult res;
  const Study& st = plan.study;
  std::map<std::pair<int, int>, size_t> index;  // (stage, point) -> res.points
  std::map<int, std::map<std::string, std::vector<double>>> run_lists;
  for (size_t si = 0; si < st.stages.size(); ++si)
    for (size_t pi = 0; pi < st.stages[si].points.size(); ++pi) {
      index[{static_cast<int>(si), static_cast<int>(pi)}] = res.points.size();
      res.points.push_back({static_cast<int>(si), static_cast<int>(pi), {}, {}, {}});
    }
  for (size_t q = 0; q < plan.runs.size(); ++q) {
    const auto& r = plan.runs[q];
    if (run_state(r.dir) != RunState::Finished) continue;
    std::ifstream in(fs::path(r.dir) / "summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    std::map<std::string, double> sc;
    std::map<std::string, std::vector<double>> li;
    try {
      flatten(ss.str(), sc, li);
    } catch (const std::exception& e) {
      throw IoError(r.dir + "/summary.json: cannot be read (" + e.what() +
                    "); remove the run folder and run the study again");
    }
    res.run_values[static_cast<int>(q)] = sc;
    run_lists[static_cast<int>(q)] = li;
    res.points[index[{r.stage, r.point}]].runs.push_back(static_cast<int>(q));
  }
  for (auto& p : res.points) {
    std::set<std::string> keys, list_keys;
    for (int q : p.runs) {
      for (const auto& [k, v] : res.run_values[q]) keys.insert(k);
      for (const auto& [k, v] : run_lists[q]) list_keys.insert(k);
    }
    for (const auto& k : keys) {
      std::vector<double> x;
      for (int q : p.runs)
        if (auto it = res.run_values[q].find(k); it != res.run_values[q].end())
          x.push_back(it->second);
      p.scalars[k] = estimate(x);
    }
    for (const auto& k : list_keys) {
      size_t len = 0;
      bool same = true;
      for (int q : p.runs) {
        auto it = run_lists[q].find(k);
        if (it == run_lists[q].end()) continue;
        if (len == 0) len = it->second.size();
        same = same && it->second.size() == len;
      }
      if (!same || len == 0) continue;  // lists of different lengths are not aligned
      std::vector<Estimate> es;
      for (size_t i = 0; i < len; ++i) {
        std::vector<double> x;
        for (int q : p.runs)
          if (auto it = run_lists[q].find(k); it != run_lists[q].end()) x.push_back(it->second[i]);
        es.push_back(estimate(x));
      }
      p.lists[k] = es;
    }
  }
  // Differences: each point with key = a against the point with key = b
  // and every other parameter equal.
  auto value_of = [](const Point& pt, const std::string& key) -> const Param* {
    for (const auto& q : pt.params)
      if (q.key == key) return &q;
    return nullptr;
  };
  auto same_value = [](const std::string& x, const std::string& y) {
    return x == y || scene::same_number(x, y);
  };
  for (const auto& c : st.compares) {
    const int si = st.stage_index(c.stage);
    const auto& pts = st.stages[si].points;
    for (size_t i = 0; i < pts.size(); ++i) {
      const Param* pa = value_of(pts[i], c.key);
      if (!pa || !same_value(pa->text, c.a)) continue;
      for (size_t k = 0; k < pts.size(); ++k) {
        const Param* pb = value_of(pts[k], c.key);
        if (!pb || !same_value(pb->text, c.b)) continue;
        bool others = true;
        std::vector<std::string> shared;
        for (const auto& q : pts[i].params) {
          if (q.key == c.key) continue;
          const Param* o = value_of(pts[k], q.key);
          if (!o || !same_value(o->text, q.text)) others = false;
          shared.push_back(q.key + " = " + q.text);
        }
        if (!others) continue;
        CompareResult cr;
        cr.cmp = c;
        cr.point_a = static_cast<int>(i);
        cr.point_b = static_cast<int>(k);
        for (const auto& s : shared) cr.label += (cr.label.empty() ? "" : ", ") + s;
        const auto& A = res.points[index[{si, static_cast<int>(i)}]];
        const auto& B = res.points[index[{si, static_cast<int>(k)}]];
        for (const auto& [key, e] : A.scalars) {
          if (!B.scalars.count(key)) continue;
          std::vector<double> xa, xb;
          if (c.paired) {  // the runs of one seed on both sides
            for (int qa : A.runs)
              for (int qb : B.runs) {
                if (plan.runs[qa].seed != plan.runs[qb].seed) continue;
                auto ia = res.run_values[qa].find(key), ib = res.run_values[qb].find(key);
                if (ia == res.run_values[qa].end() || ib == res.run_values[qb].end()) continue;
                xa.push_back(ia->second);
                xb.push_back(ib->second);
              }
            cr.diffs[key] = paired_difference(xa, xb);
            continue;
          }
          for (int q : A.runs)
            if (auto it = res.run_values[q].find(key); it != res.run_values[q].end())
              xa.push_back(it->second);
          for (int q : B.runs)
            if (auto it = res.run_values[q].find(key); it != res.run_values[q].end())
              xb.push_back(it->second);
          cr.diffs[key] = welch(xa, xb);
        }
        res.compares.push_back(cr);
      }
    }
  }
  return res;
}

namespace {

void write_h5(const Plan& plan, const StudyResult& res, const std::string& path) {
  const Study& st = plan.study;
  const std::string partial = path + ".partial";
  io::Handle f = io::create_file(partial);
  io::write_h5md_header(f, std::getenv("SANDFISH_AUTHOR") ? std::getenv("SANDFISH_AUTHOR")
                           : std::getenv("USER")          ? std::getenv("USER")
                                                          : "unknown");
  {
    io::Handle g = io::require_group(f, "/study");
    io::attr_string(g, "name", st.name);
    io::attr_string(g, "file", st.file);
    std::vector<int> seeds;
    for (auto s : st.seeds) seeds.push_back(static_cast<int>(s));
    io::attr_ints(g, "seeds", seeds);
    io::attr_double(g, "confidence_level", 0.95);
    std::ifstream in(st.file);
    std::stringstream ss;
    ss << in.rdbuf();
    io::write_string(g, "study_yaml", ss.str());
  }
  for (size_t si = 0; si < st.stages.size(); ++si) {
    const Stage& sg = st.stages[si];
    const std::string base = "/stages/" + sg.name;
    std::vector<const PointResult*> pts;
    for (const auto& p : res.points)
      if (p.stage == static_cast<int>(si)) pts.push_back(&p);
    const hsize_t np = pts.size();
    {
      io::Handle g = io::require_group(f, base + "/points");
      std::vector<std::string> labels;
      for (const auto& pt : sg.points) labels.push_back(pt.label);
      io::attr_strings(g, "labels", labels);
      std::vector<std::int64_t> n;
      for (const auto* p : pts) n.push_back(static_cast<std::int64_t>(p->runs.size()));
      io::write_ints(g, "runs", n, {np});
      // Each varied key: its values as text (attribute) and, when every
      // value is a number, as a dataset for plotting.
      if (!sg.points.empty())
        for (size_t k = 0; k < sg.points[0].params.size(); ++k) {
          const std::string key = sg.points[0].params[k].key;
          std::vector<std::string> text;
          std::vector<double> vals;
          bool numeric = true;
          for (const auto& pt : sg.points) {
            text.push_back(pt.params[k].text);
            try {
              size_t used = 0;
              vals.push_back(std::stod(pt.params[k].text, &used));
              numeric = numeric && used == pt.params[k].text.size();
            } catch (const std::exception&) {
              numeric = false;
            }
          }
          io::attr_strings(g, key, text);
          if (numeric) io::write_doubles(g, key, vals, {np});
        }
    }
    std::set<std::string> keys, list_keys;
    for (const auto* p : pts) {
      for (const auto& [k, e] : p->scalars) keys.insert(k);
      for (const auto& [k, e] : p->lists) list_keys.insert(k);
    }
    for (const auto& k : keys) {
      io::Handle g = io::require_group(f, base + "/scalars/" + k);
      const std::string unit = unit_of(k);
      std::vector<double> mean, sd, se, lo, hi;
      std::vector<std::int64_t> n;
      for (const auto* p : pts) {
        auto it = p->scalars.find(k);
        const Estimate e =
            it == p->scalars.end() ? Estimate{0, kNaN, kNaN, kNaN, kNaN, kNaN} : it->second;
        mean.push_back(e.mean);
        sd.push_back(e.n > 1 ? e.sd : kNaN);
        se.push_back(e.n > 1 ? e.se : kNaN);
        lo.push_back(e.lo);
        hi.push_back(e.hi);
        n.push_back(e.n);
      }
      io::write_doubles(g, "mean", mean, {np}, unit);
      io::write_doubles(g, "sd", sd, {np}, unit);
      io::write_doubles(g, "se", se, {np}, unit);
      io::write_doubles(g, "ci95_low", lo, {np}, unit);
      io::write_doubles(g, "ci95_high", hi, {np}, unit);
      io::write_ints(g, "n", n, {np});
    }
    for (const auto& k : list_keys) {
      size_t len = 0;
      bool same = true;
      for (const auto* p : pts)
        if (auto it = p->lists.find(k); it != p->lists.end()) {
          if (len == 0) len = it->second.size();
          same = same && it->second.size() == len;
        }
      if (!same || len == 0) continue;
      io::Handle g = io::require_group(f, base + "/lists/" + k);
      const std::string unit = unit_of(k);
      std::vector<double> mean, sd, lo, hi;
      for (const auto* p : pts) {
        auto it = p->lists.find(k);
        for (size_t i = 0; i < len; ++i) {
          const Estimate e =
              it == p->lists.end() ? Estimate{0, kNaN, kNaN, kNaN, kNaN, kNaN} : it->second[i];
          mean.push_back(e.mean);
          sd.push_back(e.n > 1 ? e.sd : kNaN);
          lo.push_back(e.lo);
          hi.push_back(e.hi);
        }
      }
      io::write_doubles(g, "mean", mean, {np, len}, unit);
      io::write_doubles(g, "sd", sd, {np, len}, unit);
      io::write_doubles(g, "ci95_low", lo, {np, len}, unit);
      io::write_doubles(g, "ci95_high", hi, {np, len}, unit);
    }
    // Every finished run's numbers.
    std::vector<int> runs;
    for (const auto* p : pts) runs.insert(runs.end(), p->runs.begin(), p->runs.end());
    if (!runs.empty()) {
      io::Handle g = io::require_group(f, base + "/runs");
      std::vector<std::string> ids;
      std::vector<std::int64_t> point, seed;
      for (int q : runs) {
        ids.push_back(plan.runs[q].id);
        point.push_back(plan.runs[q].point);
        seed.push_back(plan.runs[q].seed ? static_cast<std::int64_t>(*plan.runs[q].seed) : -1);
      }
      io::attr_strings(g, "ids", ids);
      io::write_ints(g, "point", point, {runs.size()});
      io::write_ints(g, "seed", seed, {runs.size()});
      for (const auto& k : keys) {
        std::vector<double> v;
        for (int q : runs) {
          const auto& m = res.run_values.at(q);
          auto it = m.find(k);
          v.push_back(it == m.end() ? kNaN : it->second);
        }
        io::write_doubles(g, k, v, {runs.size()}, unit_of(k));
      }
    }
  }
  for (size_t c = 0; c < res.compares.size(); ++c) {
    const auto& cr = res.compares[c];
    io::Handle g = io::require_group(f, fmt::format("/compare/{}", c));
    io::attr_string(g, "name", cr.cmp.name());
    io::attr_string(g, "stage", cr.cmp.stage);
    io::attr_string(g, "key", cr.cmp.key);
    io::attr_string(g, "a", cr.cmp.a);
    io::attr_string(g, "b", cr.cmp.b);
    io::attr_string(g, "shared_parameters", cr.label);
    io::attr_string(
        g, "interval",
        cr.cmp.paired ? "paired (per-seed differences, Student t)" : "Welch (unequal variances)");
    for (const auto& [k, d] : cr.diffs) {
      io::Handle h = io::require_group(f, fmt::format("/compare/{}/{}", c, k));
      const std::string unit = unit_of(k);
      io::write_doubles(h, "difference", {d.diff}, {1}, unit);
      io::write_doubles(h, "ci95_low", {d.defined ? d.lo : kNaN}, {1}, unit);
      io::write_doubles(h, "ci95_high", {d.defined ? d.hi : kNaN}, {1}, unit);
      io::write_doubles(h, "df", {d.defined ? d.df : kNaN}, {1});
      io::write_doubles(h, "relative", {d.relative}, {1});
    }
  }
  io::flush_and_close(f, partial);
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) throw IoError(path + ": cannot rename " + partial + ": " + ec.message());
}

}  // namespace

std::string write_results(const Plan& plan, const StudyResult& res) {
  const Study& st = plan.study;
  const fs::path out(st.output);
  write_h5(plan, res, (out / "study.h5").string());
  // study.csv: one row per point, every scalar as mean, sd, se and interval.
  std::set<std::string> keys, params;
  for (const auto& p : res.points) {
    for (const auto& [k, e] : p.scalars) keys.insert(k);
    for (const auto& q : st.stages[p.stage].points[p.point].params) params.insert(q.key);
  }
  std::ostringstream csv;
  csv << "stage,point";
  for (const auto& k : params) csv << "," << csv_field(k);
  csv << ",runs";
  for (const auto& k : keys)
    csv << "," << k << ".mean," << k << ".sd," << k << ".se," << k << ".ci95_low," << k
        << ".ci95_high";
  csv << "\n";
  for (const auto& p : res.points) {
    const Point& pt = st.stages[p.stage].points[p.point];
    csv << csv_field(st.stages[p.stage].name) << "," << csv_field(pt.label);
    for (const auto& k : params) {
      std::string v;
      for (const auto& q : pt.params)
        if (q.key == k) v = q.text;
      csv << "," << csv_field(v);
    }
    csv << "," << p.runs.size();
    for (const auto& k : keys) {
      auto it = p.scalars.find(k);
      if (it == p.scalars.end() || it->second.n == 0) {
        csv << ",,,,,";
        continue;
      }
      const Estimate& e = it->second;
      const bool spread = e.n > 1;
      csv << "," << num(e.mean) << "," << (spread ? num(e.sd) : "") << ","
          << (spread ? num(e.se) : "") << "," << (spread ? num(e.lo) : "") << ","
          << (spread ? num(e.hi) : "");
    }
    csv << "\n";
  }
  io::write_text_atomic((out / "study.csv").string(), csv.str());
  // runs.csv: one row per finished run.
  std::ostringstream rc;
  rc << "id,stage,point,seed";
  for (const auto& k : params) rc << "," << csv_field(k);
  for (const auto& k : keys) rc << "," << k;
  rc << "\n";
  for (const auto& [q, vals] : res.run_values) {
    const auto& r = plan.runs[q];
    const Point& pt = st.stages[r.stage].points[r.point];
    rc << csv_field(r.id) << "," << csv_field(st.stages[r.stage].name) << "," << csv_field(pt.label)
       << "," << (r.seed ? std::to_string(*r.seed) : "");
    for (const auto& k : params) {
      std::string v;
      for (const auto& p : pt.params)
        if (p.key == k) v = p.text;
      rc << "," << csv_field(v);
    }
    for (const auto& k : keys) {
      auto it = vals.find(k);
      rc << "," << (it == vals.end() ? "" : num(it->second));
    }
    rc << "\n";
  }
  io::write_text_atomic((out / "runs.csv").string(), rc.str());
  // report.md
  std::ostringstream md;
  md << "# Study " << st.name << "\n\n"
     << "Study file `" << st.file << "`, written by sandfish " << kVersion << " (" << kGitVersion
     << "). Seeds:";
  for (auto s : st.seeds) md << " " << s;
  md << ". Every number is the mean over a point's finished runs ± the half width of its 95 % "
        "Student-t interval (n − 1 degrees of freedom); n is the number of runs. All numbers "
        "with their standard deviations: study.h5, study.csv; per run: runs.csv.\n";
  double wall = 0;
  for (const auto& [q, vals] : res.run_values)
    if (auto it = vals.find("performance.wall_s"); it != vals.end()) wall += it->second;
  md << "\n"
     << res.run_values.size() << " of " << plan.runs.size() << " runs finished, "
     << fmt::format("{:.0f}", wall) << " s of run time in all.\n";
  for (size_t si = 0; si < st.stages.size(); ++si) {
    const Stage& sg = st.stages[si];
    std::string kind;
    for (const auto& r : plan.runs)
      if (r.stage == static_cast<int>(si)) kind = r.kind;
    std::vector<std::string> show = st.report_keys.empty() ? headline(kind) : st.report_keys;
    std::vector<std::string> present;
    for (const auto& k : show)
      for (const auto& p : res.points)
        if (p.stage == static_cast<int>(si) && p.scalars.count(k)) {
          present.push_back(k);
          break;
        }
    md << "\n## Stage `" << sg.name << "` (" << kind << ", " << sg.points.size()
       << " point(s))\n\n| point | n |";
    for (const auto& k : present) {
      const std::string u = unit_of(k);
      md << " " << k << (u.empty() ? "" : " (" + u + ")") << " |";
    }
    md << "\n|---|---|";
    for (size_t i = 0; i < present.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& p : res.points) {
      if (p.stage != static_cast<int>(si)) continue;
      md << "| " << sg.points[p.point].describe() << " | " << p.runs.size() << " |";
      for (const auto& k : present) {
        auto it = p.scalars.find(k);
        md << " " << (it == p.scalars.end() ? "—" : pm(it->second)) << " |";
      }
      md << "\n";
    }
  }
  if (!res.compares.empty()) {
    md << "\n## Differences\n\nmean(a) − mean(b) with its 95 % interval (Welch's, or of the "
          "per-seed differences where paired); *differs* when the interval excludes 0.\n";
    for (const auto& cr : res.compares) {
      std::string kind;
      const int si = st.stage_index(cr.cmp.stage);
      for (const auto& r : plan.runs)
        if (r.stage == si) kind = r.kind;
      const std::vector<std::string> show =
          st.report_keys.empty() ? headline(kind) : st.report_keys;
      md << "\n### " << cr.cmp.name() << " (stage " << cr.cmp.stage
         << (cr.label.empty() ? "" : ", " + cr.label) << (cr.cmp.paired ? ", paired by seed" : "")
         << ")\n\n"
         << "| key | a − b | 95 % interval | relative to b | df | verdict |\n"
         << "|---|---|---|---|---|---|\n";
      for (const auto& k : show) {
        auto it = cr.diffs.find(k);
        if (it == cr.diffs.end()) continue;
        const Difference& d = it->second;
        md << "| " << k << " | " << fmt::format("{:.4g}", d.diff) << " | "
           << (d.defined ? fmt::format("[{:.4g}, {:.4g}]", d.lo, d.hi) : "— (n < 2)") << " | "
           << fmt::format("{:+.1f} %", 100 * d.relative) << " | "
           << (d.defined ? fmt::format("{:.1f}", d.df) : "—") << " | "
           << (!d.defined               ? "—"
               : (d.lo > 0 || d.hi < 0) ? "differs"
                                        : "no significant difference")
           << " |\n";
      }
    }
  }
  const std::string report = (out / "report.md").string();
  io::write_text_atomic(report, md.str());
  return report;
}

}  // namespace sandfish::study
