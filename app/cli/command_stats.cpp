// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "core/batch_statistics.h"
#include "core/elisa_results.h"
#include "core/file_io.h"
#include "core/ols_effect_test.h"
#include "core/trait_observations.h"
#include "core/trait_table.h"

namespace phenoarm::app {
namespace {

constexpr const char* kUsage =
    "usage: phenoarm-cli stats --csv TRAITS.csv [--labels ELISA.csv [--threshold OD]]\n"
    "                          [--trait NAME] [--leaf K]\n"
    "                          [--days date|dai] [--bins N | --bin-width W] [--histogram]\n"
    "  Prints the batch statistics (per batch and treatment) of one trait of a table written by\n"
    "  'phenoarm-cli export', and the infection effect test: ordinary least squares of\n"
    "  log(trait) on days and infected.\n"
    "  --trait    stem_height (default), plant_height, stem_diameter, leaf_count, leaf_length,\n"
    "             leaf_width or leaf_area (leaf traits: one observation per leaf)\n"
    "  --leaf K   leaf traits only: just leaf K (bottom = 1)\n"
    "  --labels   CSV with columns plant_id,infected (e.g. ELISA calls), or the plate reader's\n"
    "             OD405 table (plant id and OD405 columns, as 'phenoarm-cli evaluate-diagnosis\n"
    "             --elisa' reads it), infected at or above --threshold (default 0.20); without\n"
    "             it the table's diagnosis column is used when it has one\n"
    "  --days     date: sampling day = session date minus the batch's first date (default);\n"
    "             dai: the days_after_inoculation column\n"
    "  --bins N   histogram bins over each group's range (default 10); --bin-width W in the\n"
    "             trait's unit instead; --histogram prints the histograms\n"
    "  Exit code 0, 1 when the effect test cannot be computed (the reason is printed), 2 on a\n"
    "  usage or input error.\n";

std::string fmt(double v, const char* spec = "%.4g") {
  if (std::isnan(v)) return "-";
  char text[40];
  std::snprintf(text, sizeof text, spec, v);
  return text;
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

void printStatistics(const std::vector<core::GroupStatistics>& groups, const std::string& column,
                     bool histogram) {
  std::cout << "Batch statistics of " << column
            << " (sd: sample; quartiles: linear interpolation, numpy's "
            << "default)\n";
  const char* heads[] = {"batch",  "treatment", "n",   "missing", "min", "q1",
                         "median", "q3",        "max", "mean",    "sd",  "range"};
  for (const char* h : heads) std::cout << pad(h, 10);
  std::cout << "\n";
  for (const auto& g : groups) {
    const auto& s = g.stats;
    for (const auto& cell :
         {g.batch, g.treatment, std::to_string(s.count), std::to_string(s.missing), fmt(s.min),
          fmt(s.q1), fmt(s.median), fmt(s.q3), fmt(s.max), fmt(s.mean), fmt(s.sd), fmt(s.range)}) {
      std::cout << pad(cell, 10);
    }
    std::cout << "\n";
  }
  if (!histogram) return;
  for (const auto& g : groups) {
    std::cout << "\nHistogram, batch " << g.batch << ", treatment " << g.treatment << ":\n";
    const auto& h = g.stats.histogram;
    for (std::size_t i = 0; i < h.counts.size(); ++i) {
      const bool last = i + 1 == h.counts.size();
      std::cout << "  [" << fmt(h.edges[i]) << ", " << fmt(h.edges[i + 1]) << (last ? "] " : ") ")
                << h.counts[i] << "\n";
    }
  }
}

void printEffectTest(const core::OlsFit& fit, const std::string& column) {
  std::cout << "OLS: log(" << column << ") ~ days + infected, " << fit.observations
            << " observations, df_resid " << fit.df_resid << "\n";
  const char* heads[] = {"term", "coef", "std err", "t", "P>|t|", "[0.025", "0.975]"};
  for (const char* h : heads) std::cout << pad(h, 12);
  std::cout << "\n";
  for (const auto& c : fit.coefficients) {
    for (const auto& cell :
         {c.name, fmt(c.estimate, "%.6f"), fmt(c.std_error, "%.6f"), fmt(c.t, "%.3f"),
          fmt(c.p, "%.4g"), fmt(c.ci_low, "%.6f"), fmt(c.ci_high, "%.6f")}) {
      std::cout << pad(cell, 12);
    }
    std::cout << "\n";
  }
  std::cout << "R-squared " << fmt(fit.r_squared, "%.4f") << ", adj. R-squared "
            << fmt(fit.adj_r_squared, "%.4f") << ", RMSE (residual standard error, log units) "
            << fmt(fit.rmse, "%.5f") << "\n";
  std::cout << "F(" << fit.df_model << ", " << fit.df_resid << ") = " << fmt(fit.f, "%.4f")
            << ", p = " << fmt(fit.f_p, "%.4g") << "\n\n";
  std::cout << "F test per effect (Type II)\n";
  const char* fheads[] = {"effect", "sum_sq", "df", "F", "PR(>F)"};
  for (const char* h : fheads) std::cout << pad(h, 12);
  std::cout << "\n";
  for (const auto& e : fit.effects) {
    for (const auto& cell : {e.name, fmt(e.sum_sq, "%.6f"), std::to_string(e.df), fmt(e.f, "%.4f"),
                             fmt(e.p, "%.4g")}) {
      std::cout << pad(cell, 12);
    }
    std::cout << "\n";
  }
  std::cout << "residual    " << pad(fmt(fit.ssr, "%.6f"), 12) << fit.df_resid << "\n\n";
  for (const auto& c : fit.coefficients) {
    if (c.name == "Intercept") continue;
    std::cout << c.name << ": x" << fmt(std::exp(c.estimate), "%.4f") << " ("
              << fmt(100 * (std::exp(c.estimate) - 1), "%+.1f") << " %)"
              << (c.name == "days" ? " per day" : " infected vs healthy at the same day")
              << ", 95% interval x" << fmt(std::exp(c.ci_low), "%.4f") << " to x"
              << fmt(std::exp(c.ci_high), "%.4f") << "\n";
  }
}

}  // namespace

int runStatsCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args =
      parseCommandArgs(argc, argv, "stats", kUsage,
                       {"csv", "labels", "threshold", "trait", "leaf", "days", "bins", "bin-width"},
                       {"histogram"}, exit_code);
  if (!args) return exit_code;
  auto fail = [](const std::string& message) {
    std::cerr << "phenoarm-cli stats: " << message << "\n";
    return 2;
  };
  const auto csv_path = args->value("csv");
  if (!csv_path) return fail(std::string("--csv TRAITS.csv is required\n") + kUsage);
  if (!args->positional().empty())
    return fail("unexpected argument '" + args->positional().front() + "'");

  auto trait = core::traitSelection(args->value("trait").value_or("stem_height"));
  if (!trait) return fail("--trait: " + trait.error().message);
  if (args->has("leaf")) {
    if (trait->level != "leaf")
      return fail("--leaf applies only to leaf traits (leaf_length, leaf_width, leaf_area)");
    auto k = args->integer("leaf", 1, 1, 100);
    if (!k) return fail(k.error().message);
    trait->leaf_index = static_cast<int>(*k);
  }
  const std::string days_name = args->value("days").value_or("date");
  if (days_name != "date" && days_name != "dai")
    return fail("--days must be 'date' or 'dai', not '" + days_name + "'");
  const auto days =
      days_name == "date" ? core::DaySource::SessionDate : core::DaySource::DaysAfterInoculation;

  core::HistogramParams hist;
  auto bins = args->integer("bins", 10, 1, 100000);
  if (!bins) return fail(bins.error().message);
  hist.bin_count = static_cast<int>(*bins);
  if (auto w = args->value("bin-width")) {
    char* end = nullptr;
    hist.bin_width = std::strtod(w->c_str(), &end);
    if (end != w->c_str() + w->size() || !(hist.bin_width > 0)) {
      return fail("--bin-width must be a positive number, got '" + *w + "'");
    }
  }

  auto threshold = args->number("threshold", core::kDefaultElisaThreshold, 0.0, 10.0);
  if (!threshold) return fail(threshold.error().message);
  if (args->has("threshold") && !args->has("labels"))
    return fail("--threshold applies to an OD405 table given with --labels");
  std::optional<core::InfectionLabels> labels;
  if (auto path = args->value("labels")) {
    auto text = core::readWholeFile(*path);
    if (!text) return fail(text.error().message);
    auto parsed = core::parseInfectionLabelsOrElisa(*text, *path, *threshold);
    if (!parsed) return fail(parsed.error().message);
    labels = std::move(*parsed);
  }
  auto text = core::readWholeFile(*csv_path);
  if (!text) return fail(text.error().message);
  auto table = core::parseCsv(*text);
  if (!table) return fail(*csv_path + ": " + table.error().message);
  auto obs = core::traitObservations(*table, *trait, days, labels);
  if (!obs) return fail(*csv_path + ": " + obs.error().message);

  auto groups = core::computeBatchStatistics(core::groupedValues(*obs), hist);
  if (!groups) return fail(groups.error().message);
  printStatistics(*groups, trait->column, args->has("histogram"));
  std::cout << "\n";

  const auto effect_obs = core::effectObservations(*obs);
  std::cout << "Effect test on " << effect_obs.size() << " of " << obs->rows.size() << " rows ("
            << obs->missing << " without a value, " << obs->unlabelled
            << " without an infection status); infection from "
            << (obs->infection_source.empty() ? "nowhere" : obs->infection_source) << "\n";
  if (obs->infection_source.empty()) {
    std::cerr << "phenoarm-cli stats: the table has no diagnosis calls (no diagnosis column, or "
                 "no session diagnosed positive or negative); pass --labels ELISA.csv "
                 "(columns "
                 "plant_id,infected) to run the effect test\n";
    return 1;
  }
  auto fit = core::testInfectionEffect(effect_obs);
  if (!fit) {
    std::cerr << "phenoarm-cli stats: " << fit.error().message << "\n";
    return 1;
  }
  printEffectTest(*fit, trait->column);
  return 0;
}

}  // namespace phenoarm::app
