// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>


#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/ctrl_c.h"
#include "calibration/calibration_store.h"
#include "core/session.h"
#include "core/thesis_mountings.h"
#include "core/traits_io.h"
#include "core/truth.h"
#include "devices/acquisition/leaf_imaging.h"
#include "devices/arm/arm_address.h"
#include "devices/arm/melfa_client.h"
#include "devices/dslr/gphoto2_dslr.h"
#include "devices/dslr/replay_dslr.h"
#include "devices/dslr/sim_plant_dslr.h"

namespace phenoarm::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: phenoarm-cli image-leaves SESSION_DIR --arm HOST[:PORT] [--leaves N]\n"
    "                                 [--calibration FILE] [--dslr sim|replay|gphoto2]\n"
    "                                 [--replay DIR] [--seed S] [--override PCT] [--settle-ms MS]\n"
    "                                 [--max-tilt DEG] [--only-top]\n"
    "  After the 3D model: brings the DSLR to the centre of each of the top N leaves of a\n"
    "  processed session (results/traits.json), 200 mm out along the leaf normal (tilted towards\n"
    "  the arm by up to 40 deg where the arm cannot reach along it), takes a colour\n"
    "  image, writes images/leaf_KK.png and lists it in session.json (purpose \"diagnosis\", the\n"
    "  pose read back from the arm). A leaf the arm cannot reach is skipped with the reason;\n"
    "  then the next lower leaf is tried in its place (--only-top: not). Leaves imaged by an\n"
    "  earlier, interrupted run are not imaged again.\n"
    "  --arm HOST:PORT   the arm controller or melfa-sim (port default 10001)\n"
    "  --leaves N        leaves from the top down (default 2)\n"
    "  --calibration F   the calibration in force (phenoarm.calibration/1); default: the\n"
    "                    session's T_flange_dslr\n"
    "  --dslr sim        simulated camera showing the session's simulated plant (needs its\n"
    "                    truth/truth.json with its simulation seed; default)\n"
    "  --dslr replay     the images of --replay DIR, in name order\n"
    "  --dslr gphoto2    the Canon through libgphoto2\n"
    "  --seed S          appearance seed of the simulated leaves (default 1)\n"
    "  --override PCT    arm speed override, 1..30 (default 10)\n"
    "  --settle-ms MS    wait at each leaf before the shot (default 200)\n"
    "  --max-tilt DEG    largest tilt of the optical axis from the leaf normal, 0..60 (default "
    "40)\n"
    "  Then 'phenoarm-cli diagnose --model MODEL.json SESSION_DIR' records the diagnosis.\n"
    "  Ctrl-C stops the arm; every image taken so far stays listed in session.json.\n"
    "Exit: 0 at least one leaf imaged (or imaged before), 1 the run stopped or no leaf could\n"
    "      be imaged (each leaf's reason is printed), 2 bad arguments or session.\n";

void printOutcome(const devices::LeafImageOutcome& o) {
  switch (o.state) {
    case devices::LeafImageState::Imaged: {
      char buf[200];
      std::snprintf(
          buf, sizeof buf,
          "leaf %d: %s (stand-off %.0f mm, roll %.0f deg, axis %.0f deg from the normal)\n",
          o.leaf_index, o.file.c_str(), o.standoff_m * 1e3, o.roll_deg, o.tilt_deg);
      std::cout << buf;
      break;
    }
    case devices::LeafImageState::AlreadyImaged:
      std::cout << "leaf " << o.leaf_index << ": " << o.file << " (imaged before)\n";
      break;
    case devices::LeafImageState::Skipped:
      std::cout << "leaf " << o.leaf_index << ": skipped: " << o.message << "\n";
      break;
  }
}

}  // namespace

int runImageLeavesCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "image-leaves", kUsage,
                               {"arm", "leaves", "calibration", "dslr", "replay", "seed",
                                "override", "settle-ms", "max-tilt"},
                               {"only-top"}, exit_code);
  if (!args) return exit_code;
  auto bad = [](const std::string& what) {
    std::cerr << "phenoarm-cli image-leaves: " << what << "\n" << kUsage;
    return 2;
  };
  if (args->positional().size() != 1) return bad("give exactly one SESSION_DIR");
  const fs::path session = args->positional().front();
  if (!args->has("arm"))
    return bad("--arm HOST:PORT is required (e.g. 127.0.0.1:10001 for melfa-sim)");
  auto leaves = args->integer("leaves", 2, 1, 20);
  auto seed = args->integer("seed", 1, 0, (1LL << 62));
  auto override_pct = args->integer("override", 10, 1, 100);
  auto settle_ms = args->integer("settle-ms", 200, 0, 60000);
  auto max_tilt = args->number("max-tilt", 40, 0, 60);
  for (const core::Error* e :
       {leaves ? nullptr : &leaves.error(), seed ? nullptr : &seed.error(),
        override_pct ? nullptr : &override_pct.error(), settle_ms ? nullptr : &settle_ms.error(),
        max_tilt ? nullptr : &max_tilt.error()})
    if (e) return bad(e->message);
  const std::string dslr_kind = args->value("dslr").value_or("sim");
  if (dslr_kind != "sim" && dslr_kind != "replay" && dslr_kind != "gphoto2")
    return bad("--dslr takes sim, replay or gphoto2, not \"" + dslr_kind + "\"");
  if (dslr_kind == "replay" && !args->has("replay")) return bad("--dslr replay needs --replay DIR");
  auto address = devices::parseArmAddress(*args->value("arm"));
  if (!address) return bad(address.error().message);

  // Everything that can be refused before the arm is touched.
  auto input_error = [](const std::string& what) {
    std::cerr << "phenoarm-cli image-leaves: " << what << "\n";
    return 2;
  };
  auto manifest = core::readSessionManifest(session);
  if (!manifest) return input_error(manifest.error().message);
  auto traits = core::readTraits(session);
  if (!traits)
    return input_error(traits.error().message +
                       "; process the session first ('phenoarm-cli process " + session.string() +
                       "')");
  devices::LeafImagingOptions options;
  options.leaves = static_cast<int>(*leaves);
  options.settle = std::chrono::milliseconds(*settle_ms);
  options.pose.max_tilt_deg = *max_tilt;
  options.next_lower_when_skipped = !args->has("only-top");
  options.dslr_info = {{"backend", dslr_kind}};
  if (auto file = args->value("calibration")) {
    auto calibration = calib::readCalibrationFile(*file);
    if (!calibration) return input_error(calibration.error().message);
    options.T_flange_dslr = calib::toSessionCalibration(*calibration, *file).T_flange_dslr;
  }
  auto mounting = devices::leafImagingMounting(*manifest, options);
  if (!mounting) return input_error(mounting.error().message + " (--calibration FILE)");

  const devices::StationConfig station = devices::simulatedStationConfig();
  devices::MelfaClientOptions arm_options;
  arm_options.host = address->host;
  arm_options.port = address->port;
  arm_options.override_percent = static_cast<int>(*override_pct);
  // The driver checks every target against the same volume the planner used.
  arm_options.safety = devices::leafImagingSafety(station, traits->traits, *mounting, options);
  devices::MelfaClient arm(arm_options);

  std::unique_ptr<devices::Dslr> dslr;
  if (dslr_kind == "sim") {
    auto truth = core::readTruth(session);
    if (!truth)
      return input_error(truth.error().message +
                         "; --dslr sim shows the simulated plant of a simulated session, use "
                         "--dslr replay or gphoto2 for others");
    auto plant = devices::simulatedPlantOfSession(*truth, manifest->plant.id);
    if (!plant) return input_error(plant.error().message);
    devices::SimPlantDslrOptions sim_options;
    // The simulated camera sits where the simulator mounted it, whatever the file says.
    sim_options.T_flange_dslr = core::thesisFlangeDslr();
    sim_options.seed = static_cast<std::uint64_t>(*seed);
    dslr = std::make_unique<devices::SimPlantDslr>(
        *plant, [&arm] { return arm.readPose(); }, sim_options);
  } else if (dslr_kind == "replay") {
    auto replay = devices::ReplayDslr::open(*args->value("replay"));
    if (!replay) return input_error(replay.error().message);
    dslr = std::make_unique<devices::ReplayDslr>(std::move(*replay));
  } else {
    devices::Gphoto2Params params;
    params.download_dir = fs::temp_directory_path() / "phenoarm-dslr";
    auto camera = devices::Gphoto2Dslr::open(params);
    if (!camera) {
      std::cerr << "phenoarm-cli image-leaves: " << camera.error().message << "\n";
      return 1;
    }
    dslr = std::move(*camera);
  }

  if (auto c = arm.connect(); !c) {
    std::cerr << "phenoarm-cli image-leaves: " << c.error().message << "\n";
    return 1;
  }
  catchCtrlC();
  TerminalProgress progress;
  const devices::LeafImagingResult result =
      devices::imageLeaves(arm, *dslr, station, session, options, progress);
  progress.finish();
  arm.shutdown();
  for (const auto& o : result.leaves) printOutcome(o);
  for (const auto& w : result.warnings)
    std::cerr << "phenoarm-cli image-leaves: warning: " << w << "\n";
  if (!result.status) {
    std::cerr << "phenoarm-cli image-leaves: " << result.status.error().message << "\n";
    return 1;
  }
  int have = 0;
  for (const auto& o : result.leaves) have += o.state != devices::LeafImageState::Skipped;
  if (have == 0) {
    std::cerr << "phenoarm-cli image-leaves: no leaf could be imaged (reasons above)\n";
    return 1;
  }
  return 0;
}

}  // namespace phenoarm::app
