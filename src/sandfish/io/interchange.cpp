#include "sandfish/io/interchange.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"

namespace sandfish::io {

namespace {

[[noreturn]] void bad(const std::string& path, std::size_t line, const std::string& what) {
  throw IoError(fmt::format("{}:{}: {}", path, line, what));
}

std::ifstream open_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open for reading");
  return in;
}

// Whitespace- (or comma-) separated numbers of a line; false if any is not a number.
bool numbers(const std::string& line, std::vector<double>& out, char sep = ' ') {
  out.clear();
  std::string s = line;
  if (sep != ' ') std::replace(s.begin(), s.end(), sep, ' ');
  std::istringstream is(s);
  std::string tok;
  while (is >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || !std::isfinite(x)) return false;
    out.push_back(x);
  }
  return true;
}

std::string strip_comment(const std::string& s) {
  const auto h = s.find('#');
  return h == std::string::npos ? s : s.substr(0, h);
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

// A bed read from another format, before its grains.
GrainFile empty_bed(const std::array<double, 3>& container, double density) {
  GrainFile f;
  f.format = kBedFormat;
  f.phase = "bed";
  f.container = container;
  f.density = density;
  return f;
}

}  // namespace

GrainFile read_lammps_data(const std::string& path, double unit,
                           const std::array<double, 3>& container, double density) {
  std::ifstream in = open_text(path);
  GrainFile f = empty_bed(container, density);
  std::string line;
  std::size_t ln = 0, natoms = 0;
  std::getline(in, line);
  ++ln;
  // sandfish's own export records the container and the density.
  double c[3], rho;
  if (std::sscanf(line.c_str(), "sandfish bed: container %lf %lf %lf m, density %lf", &c[0], &c[1],
                  &c[2], &rho) == 4) {
    f.container = {c[0], c[1], c[2]};
    f.density = rho;
  }
  std::vector<double> v;
  std::string section;
  std::map<long, std::size_t> row_of;  // atom id -> grain
  auto& g = f.grains;
  std::vector<double> densities;
  while (std::getline(in, line)) {
    ++ln;
    const std::string body = strip_comment(line);
    if (blank(body)) continue;
    if (body.find_first_of("0123456789-+.") != body.find_first_not_of(" \t")) {
      // A section keyword (its style after '#': "Atoms # sphere").
      std::istringstream is(body);
      is >> section;
      if (section == "Atoms") {
        const auto h = line.find('#');
        const std::string style = h == std::string::npos ? "" : line.substr(h + 1);
        if (style.find("sphere") == std::string::npos)
          bad(path, ln,
              "the Atoms section must be atom_style sphere ('Atoms # sphere': id type diameter "
              "density x y z)");
      } else if (section != "Velocities") {
        section = "skip";  // Masses, Pair Coeffs, ...: not grain data
      }
      continue;
    }
    if (section.empty()) {  // the header
      if (body.find("atoms") != std::string::npos &&
          numbers(body.substr(0, body.find("atoms")), v) && v.size() == 1)
        natoms = static_cast<std::size_t>(v[0]);
      continue;  // the box: the container comes from the scene (or the export's first line)
    }
    if (section == "skip") continue;
    if (!numbers(body, v)) bad(path, ln, "expected numbers");
    if (section == "Atoms") {
      if (v.size() != 7 && v.size() != 10)
        bad(path, ln,
            fmt::format("expected 7 columns (id type diameter density x y z), got {}", v.size()));
      const auto id = static_cast<long>(v[0]);
      if (row_of.count(id)) bad(path, ln, fmt::format("atom {} appears twice", id));
      row_of[id] = g.size();
      g.add(v[4] * unit, v[5] * unit, v[6] * unit, 0.5 * v[2] * unit);
      densities.push_back(v[3]);
    } else if (section == "Velocities") {
      if (v.size() != 7)
        bad(path, ln,
            fmt::format("expected 7 columns (id vx vy vz wx wy wz) for spheres, got {}", v.size()));
      const auto it = row_of.find(static_cast<long>(v[0]));
      if (it == row_of.end()) bad(path, ln, fmt::format("velocity of unknown atom {}", v[0]));
      const std::size_t i = it->second;
      g.vx[i] = v[1] * unit, g.vy[i] = v[2] * unit, g.vz[i] = v[3] * unit;
      g.wx[i] = v[4], g.wy[i] = v[5], g.wz[i] = v[6];
    }
  }
  if (natoms != g.size())
    throw IoError(fmt::format("{}: the header declares {} atoms, the Atoms section holds {}", path,
                              natoms, g.size()));
  for (const double d : densities)
    if (std::abs(d - densities[0]) > 1e-9 * std::abs(densities[0]))
      throw IoError(path + ": the atoms have different densities; sandfish's grains share one");
  if (!densities.empty() && f.density == density) f.density = densities[0];
  for (std::size_t i = 0; i < g.size(); ++i) g.id[i] = static_cast<std::uint32_t>(i);
  validate(f, path);
  return f;
}

GrainFile read_lammps_dump(const std::string& path, double unit,
                           const std::array<double, 3>& container, double density) {
  std::ifstream in = open_text(path);
  GrainFile f = empty_bed(container, density);
  std::string line;
  std::size_t ln = 0, snapshots = 0;
  std::vector<double> v;
  // Each snapshot replaces the one before: the bed is the file's last.
  while (std::getline(in, line)) {
    ++ln;
    if (blank(line)) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      ++snapshots;
      continue;
    }
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) != 0) continue;
    std::size_t n = 0;
    if (!std::getline(in, line) || !numbers(line, v) || v.size() != 1 || v[0] < 0)
      bad(path, ln + 1, "expected the number of atoms");
    ++ln;
    n = static_cast<std::size_t>(v[0]);
    if (!std::getline(in, line) || line.rfind("ITEM: BOX BOUNDS", 0) != 0)
      bad(path, ln + 1, "expected 'ITEM: BOX BOUNDS' after the number of atoms");
    ++ln;
    if (line.find("xy") != std::string::npos)
      bad(path, ln, "a triclinic box; a bed's container is a rectangular box");
    double lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      if (!std::getline(in, line) || !numbers(line, v) || v.size() < 2)
        bad(path, ln + 1, "expected the box bounds 'lo hi'");
      ++ln;
      lo[d] = v[0];
      hi[d] = v[1];
    }
    if (!std::getline(in, line) || line.rfind("ITEM: ATOMS", 0) != 0)
      bad(path, ln + 1, "expected 'ITEM: ATOMS' and the column names");
    ++ln;
    std::map<std::string, int> col;
    {
      std::istringstream is(line.substr(11));
      std::string name;
      for (int k = 0; is >> name; ++k) col[name] = k;
    }
    auto pick = [&](std::initializer_list<const char*> names) -> std::pair<int, std::string> {
      for (const char* nm : names)
        if (col.count(nm)) return {col[nm], nm};
      return {-1, ""};
    };
    std::pair<int, std::string> pos[3] = {pick({"x", "xu", "xs", "xsu"}),
                                          pick({"y", "yu", "ys", "ysu"}),
                                          pick({"z", "zu", "zs", "zsu"})};
    const auto rad = pick({"radius", "diameter"});
    for (const auto& p : pos)
      if (p.first < 0) bad(path, ln, "the atoms need positions (x y z, xu yu zu or xs ys zs)");
    if (rad.first < 0) bad(path, ln, "the atoms need a 'radius' or 'diameter' column");
    const int vx = col.count("vx") ? col["vx"] : -1, vy = col.count("vy") ? col["vy"] : -1,
              vz = col.count("vz") ? col["vz"] : -1;
    const int wx = col.count("omegax") ? col["omegax"] : -1,
              wy = col.count("omegay") ? col["omegay"] : -1,
              wz = col.count("omegaz") ? col["omegaz"] : -1;
    const int id = col.count("id") ? col["id"] : -1;
    dem::Grains g;
    std::vector<std::pair<long, std::size_t>> ids;
    for (std::size_t a = 0; a < n; ++a) {
      if (!std::getline(in, line)) bad(path, ln, fmt::format("{} atoms declared, {} found", n, a));
      ++ln;
      if (!numbers(line, v) || v.size() != col.size())
        bad(path, ln, fmt::format("expected {} numbers (the ATOMS columns)", col.size()));
      double x[3];
      for (int d = 0; d < 3; ++d) {
        const bool scaled = pos[d].second.size() > 1 && pos[d].second[1] == 's';
        x[d] = scaled ? lo[d] + v[pos[d].first] * (hi[d] - lo[d]) : v[pos[d].first];
      }
      const double r = v[rad.first] * (rad.second == "diameter" ? 0.5 : 1.0);
      g.add(x[0] * unit, x[1] * unit, x[2] * unit, r * unit);
      const std::size_t i = g.size() - 1;
      if (vx >= 0 && vy >= 0 && vz >= 0)
        g.vx[i] = v[vx] * unit, g.vy[i] = v[vy] * unit, g.vz[i] = v[vz] * unit;
      if (wx >= 0 && wy >= 0 && wz >= 0) g.wx[i] = v[wx], g.wy[i] = v[wy], g.wz[i] = v[wz];
      ids.emplace_back(id >= 0 ? static_cast<long>(v[id]) : static_cast<long>(a), i);
    }
    // Grains in atom-id order (a dump lists them as the ranks hold them).
    std::sort(ids.begin(), ids.end());
    for (std::size_t k = 1; k < ids.size(); ++k)
      if (ids[k].first == ids[k - 1].first)
        bad(path, ln, fmt::format("atom {} appears twice in one snapshot", ids[k].first));
    f.grains = dem::Grains{};
    for (const auto& [atom, i] : ids) {
      f.grains.add(g.x[i], g.y[i], g.z[i], g.r[i]);
      const std::size_t j = f.grains.size() - 1;
      f.grains.vx[j] = g.vx[i], f.grains.vy[j] = g.vy[i], f.grains.vz[j] = g.vz[i];
      f.grains.wx[j] = g.wx[i], f.grains.wy[j] = g.wy[i], f.grains.wz[j] = g.wz[i];
    }
  }
  if (snapshots == 0) throw IoError(path + ": no 'ITEM: TIMESTEP': not a LAMMPS dump file");
  for (std::size_t i = 0; i < f.grains.size(); ++i) f.grains.id[i] = static_cast<std::uint32_t>(i);
  validate(f, path);
  return f;
}

void write_lammps_data(const std::string& path, const GrainFile& f, double unit) {
  const auto& g = f.grains;
  const std::size_t n = g.size();
  // Grain-id order, one type per distinct radius (increasing).
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[g.id[i] < n ? g.id[i] : i] = i;
  std::vector<double> radii(g.r.begin(), g.r.end());
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  double zmin = 0, zmax = f.container[2];
  for (std::size_t i = 0; i < n; ++i) {
    zmin = std::min(zmin, g.z[i] - g.r[i]);
    zmax = std::max(zmax, g.z[i] + g.r[i]);
  }
  std::string s = fmt::format(
      "sandfish bed: container {:.17g} {:.17g} {:.17g} m, density {:.17g} kg/m^3 (length unit "
      "{:g} m)\n\n{} atoms\n{} atom types\n\n",
      f.container[0], f.container[1], f.container[2], f.density, unit, n, radii.size());
  s += fmt::format("0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n",
                   f.container[0] / unit, f.container[1] / unit, (zmin - 1e-3) / unit,
                   (2 * zmax) / unit);
  s += "Atoms # sphere\n\n";
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    const auto t = std::lower_bound(radii.begin(), radii.end(), g.r[i]) - radii.begin() + 1;
    s += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", k + 1, t, 2 * g.r[i] / unit,
                     f.density, g.x[i] / unit, g.y[i] / unit, g.z[i] / unit);
  }
  s += "\nVelocities\n\n";
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    s += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", k + 1, g.vx[i] / unit,
                     g.vy[i] / unit, g.vz[i] / unit, g.wx[i], g.wy[i], g.wz[i]);
  }
  write_text_atomic(path, s);
}

GrainFile read_csv_grains(const std::string& path, double unit,
                          const std::array<double, 3>& container, double density) {
  std::ifstream in = open_text(path);
  GrainFile f = empty_bed(container, density);
  std::string line;
  std::size_t ln = 0;
  std::map<std::string, int> col;
  while (std::getline(in, line)) {
    ++ln;
    if (blank(line) || line[0] == '#') continue;
    std::istringstream is(line);
    std::string name;
    int k = 0;
    while (std::getline(is, name, ',')) {
      name.erase(0, name.find_first_not_of(" \t\r"));
      name.erase(name.find_last_not_of(" \t\r") + 1);
      col[name] = k++;
    }
    break;
  }
  for (const char* need : {"x", "y", "z", "radius"})
    if (!col.count(need))
      throw IoError(
          fmt::format("{}:{}: the header must name the columns x, y, z, radius (and "
                      "optionally vx, vy, vz); it has no '{}'",
                      path, ln, need));
  const bool vel = col.count("vx") && col.count("vy") && col.count("vz");
  std::vector<double> v;
  auto& g = f.grains;
  while (std::getline(in, line)) {
    ++ln;
    if (blank(line) || line[0] == '#') continue;
    if (!numbers(line, v, ',') || v.size() != col.size())
      bad(path, ln, fmt::format("expected {} numbers separated by commas", col.size()));
    g.add(v[col["x"]] * unit, v[col["y"]] * unit, v[col["z"]] * unit, v[col["radius"]] * unit);
    if (vel) {
      const std::size_t i = g.size() - 1;
      g.vx[i] = v[col["vx"]] * unit, g.vy[i] = v[col["vy"]] * unit, g.vz[i] = v[col["vz"]] * unit;
    }
  }
  for (std::size_t i = 0; i < g.size(); ++i) g.id[i] = static_cast<std::uint32_t>(i);
  validate(f, path);
  return f;
}

void write_csv_grains(const std::string& path, const GrainFile& f, double unit) {
  const auto& g = f.grains;
  std::string s = "x,y,z,radius,vx,vy,vz\n";
  std::vector<std::size_t> order(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) order[g.id[i] < g.size() ? g.id[i] : i] = i;
  for (const std::size_t i : order)
    s += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", g.x[i] / unit,
                     g.y[i] / unit, g.z[i] / unit, g.r[i] / unit, g.vx[i] / unit, g.vy[i] / unit,
                     g.vz[i] / unit);
  write_text_atomic(path, s);
}

std::size_t count_grains(const std::string& path, const std::string& format) {
  std::ifstream in = open_text(path);
  std::string line;
  std::size_t rows = 0;
  std::vector<double> v;
  if (format == "lammps-dump") {  // the first snapshot's count (a bed's grains do not change)
    while (std::getline(in, line))
      if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0 && std::getline(in, line) &&
          numbers(line, v) && v.size() == 1)
        return static_cast<std::size_t>(v[0]);
    throw IoError(path + ": no 'ITEM: NUMBER OF ATOMS': not a LAMMPS dump file");
  }
  if (format == "lammps-data") {
    while (std::getline(in, line)) {
      const std::string body = strip_comment(line);
      const auto a = body.find("atoms");
      if (a != std::string::npos && numbers(body.substr(0, a), v) && v.size() == 1)
        return static_cast<std::size_t>(v[0]);
      if (body.find("Atoms") != std::string::npos) break;
    }
    throw IoError(path + ": no 'N atoms' line in the header: not a LAMMPS data file");
  }
  bool header = true;
  while (std::getline(in, line)) {
    if (blank(line) || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    ++rows;
  }
  return rows;
}

}  // namespace sandfish::io
