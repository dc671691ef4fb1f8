// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/leaf_image_files.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "devices/dslr/sim_dslr.h"
#include "devices/dslr/sim_leaf_centre_shots.h"
#include "devices/sim/seeded_random.h"

namespace phenoarm::app {
namespace {

namespace fs = std::filesystem;

constexpr int kFewestPlantLeaves = devices::kFewestSimPlantLeaves;

constexpr const char* kUsage =
    "usage: phenoarm-cli simulate-leaves --out DIR [--count N] [--seed S] [--severity X]\n"
    "                                    [--extent E] [--leaves L] [--days D] [--render R]\n"
    "  Writes a labelled folder of simulated DSLR leaf images:\n"
    "  DIR/healthy/ and DIR/infected/, N plants each, every plant imaged on L leaves on D\n"
    "  days, named PLANTID_leafL_dayD.png with PLANTID = S<seed>P<plant number> (the plant\n"
    "  convention of 'phenoarm-cli diagnose'); DIR/leaves.csv lists every image's truth.\n"
    "  --render R    3d (default): per plant a simulated maize plant (seed (S+1)*100000 + plant\n"
    "                number, the stage that seed gives), its top L leaves each seen by the\n"
    "                station's simulated DSLR from 200 mm along the true leaf normal at the\n"
    "                leaf centre (what image-leaves sees; leaf1 = the top, whorl leaf);\n"
    "                flat: the fronto-parallel 2D leaf renderer (30-60 mm wide flat blades)\n"
    "  --count N     plants per class (default 6)\n"
    "  --seed S      seed of everything drawn (default 1)\n"
    "  --severity X  symptom severity of the infected plants, 0..1 (default: drawn per plant\n"
    "                from 0.05..1 as in bench-diagnosis); each leaf varies by +-20 %\n"
    "  --extent E    share of the visible leaf length with symptoms, from the base, 0..1\n"
    "                (default 1, the whole view; --render flat only: the plants' leaves show\n"
    "                symptoms over the whole blade)\n"
    "  --leaves L    leaves per plant (default 2; at most 3 with --render 3d, the fewest a\n"
    "                simulated plant has); --days D sampling days (default 3)\n"
    "  Exit code 0, 2 on a usage error or when DIR already holds leaf images.\n";

}  // namespace

int runSimulateLeavesCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(
      argc, argv, "simulate-leaves", kUsage,
      {"out", "count", "seed", "severity", "extent", "leaves", "days", "render"}, {}, exit_code);
  if (!args) return exit_code;
  auto fail = [](const std::string& message) {
    std::cerr << "phenoarm-cli simulate-leaves: " << message << "\n";
    return 2;
  };
  const auto out = args->value("out");
  if (!out) return fail(std::string("--out DIR is required\n") + kUsage);
  if (!args->positional().empty())
    return fail("unexpected argument '" + args->positional().front() + "'");
  auto count = args->integer("count", 6, 1, 10000);
  auto seed = args->integer("seed", 1, 0, (1LL << 62));
  auto severity = args->number("severity", -1, 0, 1);
  auto extent = args->number("extent", 1, 0, 1);
  auto leaves = args->integer("leaves", 2, 1, 100);
  auto days = args->integer("days", 3, 1, 100);
  for (const auto* r : {&count, &seed, &leaves, &days})
    if (!*r) return fail(r->error().message);
  for (const auto* r : {&severity, &extent})
    if (!*r) return fail(r->error().message);
  const bool fixed_severity = args->has("severity");
  // 3d by default: a model trained on flat leaves calls narrow healthy 3D leaves infected. On
  // 3D held-out leaves (24 plants of seed 22, 144 images), trained on 12 + 12 plants of seed
  // 21: 3d-trained 61.8 % per image (specificity 65 %), 66.7 % per plant; flat-trained 56.9 %
  // (specificity 37.5 %), 50.0 % per plant. image-leaves on the station sees 3D leaves.
  const std::string render = args->value("render").value_or("3d");
  if (render != "3d" && render != "flat")
    return fail("--render must be 3d or flat, not '" + render + "'");
  const bool flat = render == "flat";
  if (!flat && args->has("extent") && *extent != 1.0)
    return fail(
        "--extent needs --render flat: the simulated plants' leaves show symptoms over "
        "the whole blade");
  if (!flat && *leaves > kFewestPlantLeaves)
    return fail("--render 3d images at most " + std::to_string(kFewestPlantLeaves) +
                " leaves per plant (a V2 plant has no more): give --leaves " +
                std::to_string(kFewestPlantLeaves) + " or less, or --render flat");

  const fs::path dir = *out;
  const char* const classes[] = {"healthy", "infected"};
  for (const char* cls : classes) {
    if (!listLeafImages(dir / cls).empty()) {
      return fail((dir / cls).string() +
                  " already holds leaf images; give an empty or new folder so that two sets do "
                  "not mix");
    }
  }

  // As bench-diagnosis: severity per plant, leaves of one plant differ a little, each day a
  // new capture of the same leaf (other lighting and noise).
  devices::sim::SeededRandom rng(static_cast<std::uint64_t>(*seed));
  devices::SimDslr dslr;
  std::string csv = "file,plant_id,class,severity,extent\n";
  long written = 0;
  auto write = [&](const core::Image8& rgb, const char* plant, bool infected, int leaf, int day,
                   double leaf_severity, double leaf_extent) -> bool {
    char name[96];
    std::snprintf(name, sizeof name, "%s_leaf%d_day%d.png", plant, leaf, day);
    const fs::path file = dir / classes[infected] / name;
    if (auto st = core::writeImage(file, rgb); !st) {
      fail(st.error().message);
      return false;
    }
    char row[256];
    std::snprintf(row, sizeof row, "%s/%s,%s,%s,%.4f,%.4f\n", classes[infected], name, plant,
                  classes[infected], leaf_severity, leaf_extent);
    csv += row;
    ++written;
    return true;
  };
  for (int i = 0; i < 2 * *count; ++i) {
    const bool infected = i >= *count;
    const double plant_severity = !infected        ? 0.0
                                  : fixed_severity ? *severity
                                                   : rng.uniform(0.05, 1.0);
    char plant[48];
    std::snprintf(plant, sizeof plant, "S%lldP%03d", *seed, i);
    const std::uint64_t appearance_seed =
        static_cast<std::uint64_t>(*seed) * 1000003 + static_cast<std::uint64_t>(i) * 101;
    if (!flat) {
      auto shots = devices::simulatePlantLeafShots(
          (static_cast<std::uint64_t>(*seed) + 1) * 100000 + static_cast<std::uint64_t>(i),
          infected, plant_severity, appearance_seed, static_cast<int>(*leaves),
          static_cast<int>(*days));
      if (!shots) return fail(shots.error().message);
      for (const auto& shot : *shots)
        if (!write(shot.rgb, plant, infected, shot.leaf, shot.day, shot.severity, 1.0)) return 2;
      continue;
    }
    for (int l = 0; l < *leaves; ++l) {
      devices::SimLeafAppearance a;
      a.seed = appearance_seed + static_cast<std::uint64_t>(l);
      a.infected = infected;
      a.severity = infected ? std::clamp(plant_severity * rng.uniform(0.8, 1.2), 0.0, 1.0) : 0.0;
      a.extent = infected ? *extent : 1.0;
      dslr.setLeaf(a);
      for (int d = 0; d < *days; ++d) {
        auto shot = dslr.capture();
        if (!shot) return fail(shot.error().message);
        if (!write(shot->rgb, plant, infected, l + 1, d + 1, a.severity, a.extent)) return 2;
      }
    }
  }
  if (auto st = core::writeFileAtomically(dir / "leaves.csv", csv); !st)
    return fail(st.error().message);
  std::cout << "Wrote " << written << " simulated leaf images (" << render << ", " << *count
            << " healthy and " << *count << " infected plants x " << *leaves << " leaves x "
            << *days << " days) to " << dir.string() << "\n";
  return 0;
}

}  // namespace phenoarm::app
