// Beds moved between sandfish and the tools DEM users have (io/interchange.hpp):
// a bed exported as a LAMMPS data file or CSV and read back is the same bed,
// bit for bit; a LAMMPS file sandfish did not write takes the scene's
// container; what cannot be read is refused naming the file and line.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "sandfish/errors.hpp"
#include "sandfish/io/interchange.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;

namespace {
const std::string kOut = std::string(SANDFISH_TEST_OUT) + "/interchange";

// 200 grains of two sizes on a jittered lattice, moving and spinning.
io::GrainFile sample_bed() {
  io::GrainFile f;
  f.format = io::kBedFormat;
  f.container = {0.05, 0.04, 0.03};
  f.density = 2470;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 2; ++k) {
        const double r = (i + j + k) % 2 ? 1.5e-3 : 1.7e-3;
        f.grains.add(0.0025 + 0.0045 * i + 1e-4 * u(rng), 0.002 + 0.0036 * j + 1e-4 * u(rng),
                     0.002 + 0.0036 * k, r);
      }
  auto& g = f.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = 0.01 * u(rng), g.vy[i] = 0.01 * u(rng), g.vz[i] = 0.01 * u(rng);
    g.wx[i] = u(rng), g.wy[i] = u(rng), g.wz[i] = u(rng);
  }
  return f;
}

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
}  // namespace

TEST(Interchange, LammpsDataRoundTripIsBitExact) {
  fs::create_directories(kOut);
  const io::GrainFile a = sample_bed();
  const std::string path = kOut + "/bed.data";
  io::write_lammps_data(path, a);
  const io::GrainFile b = io::read_lammps_data(path, 1.0, {1, 1, 1}, 1000);
  EXPECT_EQ(b.container, a.container);  // from the export's first line, not the defaults given
  EXPECT_EQ(b.density, a.density);
  for (auto m :
       {&dem::Grains::x, &dem::Grains::y, &dem::Grains::z, &dem::Grains::vx, &dem::Grains::vy,
        &dem::Grains::vz, &dem::Grains::wx, &dem::Grains::wy, &dem::Grains::wz, &dem::Grains::r})
    EXPECT_TRUE(same(a.grains.*m, b.grains.*m));
  // In millimetres: the same bed, to rounding.
  io::write_lammps_data(kOut + "/bed_mm.data", a, 1e-3);
  const io::GrainFile c = io::read_lammps_data(kOut + "/bed_mm.data", 1e-3, {1, 1, 1}, 1000);
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    EXPECT_NEAR(c.grains.x[i], a.grains.x[i], 1e-17);
    EXPECT_NEAR(c.grains.r[i], a.grains.r[i], 1e-18);
    EXPECT_NEAR(c.grains.vz[i], a.grains.vz[i], 1e-18);
  }
}

TEST(Interchange, CsvRoundTripIsBitExact) {
  fs::create_directories(kOut);
  const io::GrainFile a = sample_bed();
  io::write_csv_grains(kOut + "/bed.csv", a);
  const io::GrainFile b = io::read_csv_grains(kOut + "/bed.csv", 1.0, a.container, a.density);
  for (auto m : {&dem::Grains::x, &dem::Grains::y, &dem::Grains::z, &dem::Grains::vx,
                 &dem::Grains::vy, &dem::Grains::vz, &dem::Grains::r})
    EXPECT_TRUE(same(a.grains.*m, b.grains.*m));
  EXPECT_EQ(io::count_grains(kOut + "/bed.csv", "csv"), a.grains.size());
  EXPECT_EQ(io::count_grains(kOut + "/bed.data", "lammps-data"), a.grains.size());
}

// A data file as LAMMPS's write_data gives it (no sandfish first line, a
// Masses section, image flags): the scene names the container.
TEST(Interchange, ForeignLammpsFileTakesTheScenesContainer) {
  fs::create_directories(kOut);
  const std::string path = kOut + "/foreign.data";
  std::ofstream(path) << "LAMMPS data file via write_data\n\n2 atoms\n1 atom types\n\n"
                         "0 0.02 xlo xhi\n0 0.02 ylo yhi\n-0.001 0.05 zlo zhi\n\n"
                         "Masses\n\n1 3.4e-5\n\nAtoms # sphere\n\n"
                         "1 1 0.003 2470 0.005 0.01 0.0015 0 0 0\n"
                         "2 1 0.003 2470 0.015 0.01 0.0015 0 0 0\n";
  const auto s = scene::scene_from_text(
      "kind: grains\ncontainer: {size: [0.02, 0.02, 0.02]}\nbed: {file: " + path + "}\n", "t");
  EXPECT_EQ(s.bed->format, "lammps-data");
  const io::GrainFile f = run::load_bed(s);
  ASSERT_EQ(f.grains.size(), 2u);
  EXPECT_EQ(f.container, (std::array<double, 3>{0.02, 0.02, 0.02}));
  EXPECT_DOUBLE_EQ(f.grains.r[1], 0.0015);
  EXPECT_DOUBLE_EQ(f.grains.x[1], 0.015);
}

TEST(Interchange, UnreadableFilesNameTheFileAndLine) {
  fs::create_directories(kOut);
  const std::string path = kOut + "/atomic.data";
  std::ofstream(path) << "x\n\n1 atoms\n1 atom types\n\nAtoms # atomic\n\n1 1 0.1 0.1 0.1\n";
  try {
    io::read_lammps_data(path, 1, {1, 1, 1}, 2470);
    FAIL() << "read an atomic-style file";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":6: the Atoms section must be atom_style sphere"),
              std::string::npos)
        << e.what();
  }
  const std::string csv = kOut + "/nor.csv";
  std::ofstream(csv) << "x,y,z\n0.1,0.1,0.1\n";
  try {
    io::read_csv_grains(csv, 1, {1, 1, 1}, 2470);
    FAIL() << "read a CSV without radii";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no 'radius'"), std::string::npos) << e.what();
  }
}

// A LAMMPS custom dump: the last snapshot is the bed, its atoms in id order
// whatever order the ranks wrote them in, scaled coordinates mapped through
// the box, a diameter column halved, angular velocities kept.
TEST(Interchange, LammpsDumpLastSnapshotInIdOrder) {
  fs::create_directories(kOut);
  const std::string path = kOut + "/bed.dump";
  std::ofstream(path) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
                         "ITEM: BOX BOUNDS ff ff ff\n0 0.05\n0 0.04\n0 0.03\n"
                         "ITEM: ATOMS id x y z radius\n1 0.01 0.01 0.01 0.0015\n"
                         "2 0.02 0.01 0.01 0.0015\n"
                         "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n3\n"
                         "ITEM: BOX BOUNDS ff ff ff\n-0.01 0.04\n0 0.04\n0 0.02\n"
                         "ITEM: ATOMS id type xs ys zs diameter vx vy vz omegax omegay omegaz\n"
                         "7 1 0.5 0.25 0.5 0.004 0.1 0 0 1 2 3\n"
                         "3 1 0.2 0.5 0.25 0.003 0 0.2 0 0 0 0\n"
                         "5 2 0.8 0.75 0.75 0.0035 0 0 -0.3 0 0 0\n";
  const io::GrainFile b = io::read_lammps_dump(path, 1.0, {0.05, 0.04, 0.03}, 2500);
  ASSERT_EQ(b.grains.size(), 3u);
  const auto& g = b.grains;
  // id 3, 5, 7 in that order; x = lo + xs (hi - lo).
  EXPECT_NEAR(g.x[0], -0.01 + 0.2 * 0.05, 1e-17);
  EXPECT_NEAR(g.z[0], 0.25 * 0.02, 1e-17);
  EXPECT_DOUBLE_EQ(g.r[0], 0.0015);
  EXPECT_DOUBLE_EQ(g.vy[0], 0.2);
  EXPECT_DOUBLE_EQ(g.r[1], 0.00175);
  EXPECT_DOUBLE_EQ(g.vz[1], -0.3);
  EXPECT_NEAR(g.x[2], -0.01 + 0.5 * 0.05, 1e-17);
  EXPECT_DOUBLE_EQ(g.wz[2], 3);
  EXPECT_EQ(b.density, 2500);                            // a dump holds no density: the scene's
  EXPECT_EQ(io::count_grains(path, "lammps-dump"), 2u);  // the first snapshot's count
  // Millimetres.
  const io::GrainFile mm = io::read_lammps_dump(path, 1e-3, {0.05, 0.04, 0.03}, 2500);
  EXPECT_DOUBLE_EQ(mm.grains.r[0], 0.0015e-3);
  // Refusals name the file and line.
  std::ofstream(kOut + "/bad.dump") << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                                       "ITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                                       "ITEM: ATOMS id x y z\n1 0.5 0.5 0.5\n";
  try {
    io::read_lammps_dump(kOut + "/bad.dump", 1.0, {1, 1, 1}, 2500);
    FAIL() << "a dump without radii was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.dump:9: the atoms need a 'radius' or 'diameter'"),
              std::string::npos)
        << e.what();
  }
}
