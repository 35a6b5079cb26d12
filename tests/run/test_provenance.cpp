// What a run records about the machine and build its wall times belong to
// (summary.json, performance): the CPU model, the logical CPUs and the
// instruction set of the grain-pair kernel.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "sandfish/dem/engine.hpp"
#include "sandfish/host.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

namespace fs = std::filesystem;
using namespace sandfish;

TEST(Provenance, CpuModelIsTheFirstModelNameLine) {
  std::istringstream two(
      "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 9354 32-Core Processor\n"
      "processor\t: 1\nmodel name\t: Other\n");
  EXPECT_EQ(cpu_model(two), "AMD EPYC 9354 32-Core Processor");
  std::istringstream none("processor\t: 0\nHardware\t: BCM2835\n");
  EXPECT_EQ(cpu_model(none), "unknown");
  std::istringstream empty("model name\t:\n");
  EXPECT_EQ(cpu_model(empty), "unknown");
}

TEST(Provenance, SummaryNamesTheHostAndThePairKernelBuilt) {
  // The tests are compiled with the library's public flags (-march=native
  // with SANDFISH_NATIVE), so this file sees the macros the kernel saw.
#if defined(__AVX512F__)
  const std::string isa = "AVX-512";
#elif defined(__AVX__) && defined(__FMA__)
  const std::string isa = "AVX2";
#else
  const std::string isa = "generic";
#endif
  EXPECT_EQ(dem::pair_kernel_isa(), isa);
  const auto s = scene::scene_from_text(R"(
kind: grains
gravity: [0, 0, 0]
time: {duration: 1e-5}
container: {size: [0.02, 0.02, 0.02]}
grains:
  positions: [[0.008497, 0.01, 0.01], [0.011503, 0.01, 0.01]]
  velocities: [[0.05, 0, 0], [-0.05, 0, 0]]
)",
                                        "provenance");
  run::RunOptions opt;
  opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/provenance";
  fs::remove_all(opt.out_dir);
  opt.quiet = true;
  const auto r = run::run_scene(s, opt);
  const auto& p = r.summary["performance"];
  EXPECT_EQ(p["pair_kernel"].get<std::string>(), isa);
  EXPECT_EQ(p["cpu"].get<std::string>(), host_cpu());
  EXPECT_EQ(p["logical_cpus"].get<unsigned>(), host_logical_cpus());
}
