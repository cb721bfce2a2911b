// trifuse dataset check DIR: list every problem of a dataset; trifuse dataset info DIR: print
// its header and per-case counts.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/direction.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_check.hpp"
#include "trifuse/data/dataset_reader.hpp"

namespace trifuse::cli {

namespace {

struct CheckArgs {
  std::string dir;
  bool no_images = false;
  int max_problems = 0;
};

void run_check(const CheckArgs& args, int& exit_code) {
  data::CheckOptions options;
  options.decode_images = !args.no_images;
  options.max_problems = args.max_problems;
  std::unique_ptr<ProgressBar> bar;
  std::size_t cases = 0;
  const auto problems = data::check_dataset(args.dir, options, [&](std::size_t done, std::size_t total) {
    if (!bar) bar = std::make_unique<ProgressBar>("checking cases", total);
    bar->tick(done - bar->done());
    cases = total;
  });
  if (bar) bar->finish();
  for (const auto& p : problems) std::cout << p.to_string() << "\n";
  std::cout.flush();
  if (problems.empty()) {
    spdlog::info("{}: sound ({} cases checked{})", args.dir, cases, args.no_images ? ", images not decoded" : "");
    exit_code = kOk;
  } else {
    const bool capped = args.max_problems > 0 && problems.size() >= static_cast<std::size_t>(args.max_problems);
    spdlog::error("{}: {} problem{}{}", args.dir, problems.size(), problems.size() == 1 ? "" : "s",
                  capped ? " (stopped at --max-problems)" : "");
    exit_code = kError;
  }
}

std::string generator_summary(const YAML::Node& g, bool full) {
  if (g.IsNull()) return "none (recorded data)";
  if (full) return "\n" + config::dump(g);
  std::string s = "simulated";
  if (g.IsMap() && g["variant"].IsScalar()) s += ", variant " + g["variant"].Scalar();
  if (g.IsMap() && g["water"].IsMap() && g["water"]["name"].IsScalar()) s += ", water " + g["water"]["name"].Scalar();
  return s + " (--generator prints the full config)";
}

void run_info(const std::string& dir, bool full_generator, int& exit_code) {
  const data::DatasetReader reader(dir);
  const auto& h = reader.header();
  std::cout << "dataset:    " << dir << "\n"
            << "format:     " << h.format << "\n"
            << "created_by: " << h.created_by << "\n"
            << "seed:       " << h.seed << "\n"
            << "generator:  " << generator_summary(h.generator, full_generator)
            << "\n"
            << "rig:        camera " << h.rig.camera.intrinsics.width_px << "x" << h.rig.camera.intrinsics.height_px
            << " px at " << h.rig.camera.frame_rate_hz << " Hz, " << h.rig.rangers.size() << " rangers, "
            << h.rig.pressure_ports.size() << " pressure ports at " << h.rig.pressure_rate_hz << " Hz\n"
            << "images:     " << (h.image_format == data::ImageFormat::kPng ? "png" : "jpeg")
            << (h.image_format == data::ImageFormat::kJpeg ? " quality " + std::to_string(h.jpeg_quality) : "") << "\n"
            << "cases:      " << h.cases.size() << "\n";
  std::printf("  %-24s %7s %7s %9s %5s  %-8s %-8s %-7s %s\n", "id", "frames", "pings", "pressure", "still",
              "x_m", "y_m", "heading", "dir");
  std::cout.flush();
  std::size_t broken = 0;
  for (const auto& id : h.cases) {
    try {
      const data::CaseReader c = reader.open_case(id);
      const auto& t = c.header().truth;
      std::size_t still = 0;
      for (const auto& r : c.pressure()) still += r.still ? 1 : 0;
      std::printf("  %-24s %7zu %7zu %9zu %5zu  %-8.3f %-8.3f %-7.3f %s%s\n", id.c_str(), c.frame_count(),
                  c.acoustic().size(), c.pressure().size(), still, t.x_m, t.y_m, t.heading_rad, to_code(t.direction),
                  c.truth_series().empty() ? "" : (" (moving: " + std::to_string(c.truth_series().size()) + " truth rows)").c_str());
    } catch (const DataError& e) {
      ++broken;
      std::printf("  %-24s broken: %s\n", id.c_str(), e.what());
    }
  }
  std::fflush(stdout);
  if (broken > 0) {
    spdlog::error("{}: {} broken case{} (run `trifuse dataset check {}`)", dir, broken, broken == 1 ? "" : "s", dir);
    exit_code = kError;
  } else {
    exit_code = kOk;
  }
}

}  // namespace

void add_dataset_command(CLI::App& app, int& exit_code) {
  auto* ds = app.add_subcommand("dataset", "Inspect and check trifuse datasets (docs/dataset-format.md).");
  ds->require_subcommand(1);

  auto check_args = std::make_shared<CheckArgs>();
  auto* check = ds->add_subcommand(
      "check",
      "Check a dataset directory: missing or truncated files, bad numbers and timestamps, images that\n"
      "do not decode, incomplete case.yaml, sensor indices and pressure columns that do not fit the rig.\n"
      "Prints one line per problem (file:line: message); exits 0 when the dataset is sound, 1 otherwise.");
  check->add_option("DIR", check_args->dir, "Dataset directory (holds dataset.yaml)")->required();
  check->add_flag("--no-images", check_args->no_images, "Do not decode images (still check that they exist)");
  check->add_option("--max-problems", check_args->max_problems, "Stop after N problems (0: list all)")
      ->check(CLI::NonNegativeNumber);
  check->callback([check_args, &exit_code]() { run_check(*check_args, exit_code); });

  auto info_dir = std::make_shared<std::string>();
  auto full_generator = std::make_shared<bool>(false);
  auto* info = ds->add_subcommand("info", "Print a dataset's header and the counts of every case.");
  info->add_option("DIR", *info_dir, "Dataset directory (holds dataset.yaml)")->required();
  info->add_flag("--generator", *full_generator, "Print the full generating config");
  info->callback([info_dir, full_generator, &exit_code]() { run_info(*info_dir, *full_generator, exit_code); });
}

}  // namespace trifuse::cli
