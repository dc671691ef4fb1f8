// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/ols_effect_test.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "core/trait_observations.h"
#include "core/trait_table.h"
#include "tests/core/statsmodels_reference.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

const OlsCoefficient& coefficient(const OlsFit& fit, const std::string& name) {
  for (const auto& c : fit.coefficients) {
    if (c.name == name) return c;
  }
  throw std::out_of_range("no coefficient " + name);
}

// The thesis's design: 40 plants sampled on days 0..4, the first half infected; log stem
// height grows by `rate` per day from log(30 mm), infection shifts it by `effect`, and the
// measurement noise on the log scale is normal with sd `noise`.
struct GrowthTruth {
  double log_h0 = std::log(30.0);
  double rate = 0.12;
  double effect = -0.15;
  double noise = 0.05;
  int plants = 40;
  int days = 5;
};

std::vector<EffectObservation> syntheticGrowth(const GrowthTruth& truth, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, truth.noise);
  std::vector<EffectObservation> obs;
  for (int p = 0; p < truth.plants; ++p) {
    const bool infected = p < truth.plants / 2;
    for (int d = 0; d < truth.days; ++d) {
      const double log_h = truth.log_h0 + truth.rate * d + truth.effect * infected + noise(rng);
      obs.push_back({"plant " + std::to_string(p) + " day " + std::to_string(d), std::exp(log_h),
                     static_cast<double>(d), infected});
    }
  }
  return obs;
}

TEST(OlsEffectTest, SimpleRegressionByHand) {
  // x = 0..3, y = 1 3 2 5: Sxx = 5, Sxy = 5.5 -> slope 1.1, intercept 2.75 - 1.1 * 1.5 = 1.1.
  // Residuals -0.1 0.8 -1.3 0.6 -> SSR 2.7, df 2, s^2 1.35; SST = 8.75.
  auto fit = fitOls({1, 3, 2, 5}, {{"x", {0, 1, 2, 3}}});
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  const auto& slope = coefficient(*fit, "x");
  EXPECT_NEAR(coefficient(*fit, "Intercept").estimate, 1.1, 1e-12);
  EXPECT_NEAR(slope.estimate, 1.1, 1e-12);
  EXPECT_NEAR(fit->ssr, 2.7, 1e-12);
  EXPECT_EQ(fit->df_resid, 2);
  EXPECT_EQ(fit->df_model, 1);
  EXPECT_NEAR(fit->rmse, std::sqrt(1.35), 1e-12);            // sqrt(SSR / df_resid), not / n
  EXPECT_NEAR(slope.std_error, std::sqrt(1.35 / 5), 1e-12);  // s^2 / Sxx
  // Intercept variance s^2 (1/n + xbar^2 / Sxx) = 1.35 (0.25 + 0.45).
  EXPECT_NEAR(coefficient(*fit, "Intercept").std_error, std::sqrt(1.35 * 0.7), 1e-12);
  EXPECT_NEAR(fit->r_squared, 1 - 2.7 / 8.75, 1e-12);
  EXPECT_NEAR(fit->adj_r_squared, 1 - 3.0 / 2.0 * (2.7 / 8.75), 1e-12);
  // Overall F = (SST - SSR) / s^2, equal to t^2 with one regressor.
  EXPECT_NEAR(fit->f, (8.75 - 2.7) / 1.35, 1e-10);
  EXPECT_NEAR(fit->f, slope.t * slope.t, 1e-10);
  // Student t with 2 df has the closed-form tail P(|T| > t) = 1 - t / sqrt(2 + t^2).
  const double t = slope.t;
  EXPECT_NEAR(slope.p, 1 - t / std::sqrt(2 + t * t), 1e-12);
  EXPECT_NEAR(fit->f_p, slope.p, 1e-12);
  ASSERT_EQ(fit->effects.size(), 1u);
  EXPECT_NEAR(fit->effects[0].p, slope.p, 1e-12);
  EXPECT_NEAR(fit->effects[0].sum_sq, 8.75 - 2.7, 1e-10);  // dropping x leaves the SST
  // 95% interval: setting the tail formula above to 0.05 gives the 2-df quantile
  // t = sqrt(2) q / sqrt(1 - q^2) with q = 0.95 (4.3027, the tables' t(0.975, 2)).
  const double t_crit = std::sqrt(2.0) * 0.95 / std::sqrt(1 - 0.95 * 0.95);
  EXPECT_NEAR(slope.ci_high - slope.estimate, t_crit * slope.std_error, 1e-10);
}

TEST(OlsEffectTest, OneResidualDegreeOfFreedomGivesCauchyTail) {
  // n = 3, p = 2: Student t with 1 df is the Cauchy law, P(|T| > t) = 1 - (2 / pi) atan(t).
  auto fit = fitOls({0, 2, 1}, {{"x", {0, 1, 2}}});
  ASSERT_TRUE(fit.ok());
  const auto& slope = coefficient(*fit, "x");
  EXPECT_NEAR(slope.estimate, 0.5, 1e-12);  // Sxy = 1, Sxx = 2
  EXPECT_NEAR(slope.p, 1 - 2 / kPi * std::atan(std::fabs(slope.t)), 1e-12);
}

TEST(OlsEffectTest, ExactLinearRelationHasZeroResiduals) {
  // y = 2 + 0.5 a - 3 b with a, b not collinear: recovered exactly, R^2 = 1.
  const std::vector<double> a = {0, 1, 2, 3, 4, 5}, b = {1, 0, 1, 1, 0, 0};
  std::vector<double> y;
  for (std::size_t i = 0; i < a.size(); ++i) y.push_back(2 + 0.5 * a[i] - 3 * b[i]);
  auto fit = fitOls(y, {{"a", a}, {"b", b}});
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(coefficient(*fit, "Intercept").estimate, 2, 1e-12);
  EXPECT_NEAR(coefficient(*fit, "a").estimate, 0.5, 1e-12);
  EXPECT_NEAR(coefficient(*fit, "b").estimate, -3, 1e-12);
  EXPECT_NEAR(fit->r_squared, 1.0, 1e-12);
  EXPECT_LT(fit->rmse, 1e-12);
  for (double r : fit->residuals) EXPECT_NEAR(r, 0, 1e-12);
}

TEST(OlsEffectTest, ScaleOfARegressorDoesNotChangeTheFit) {
  // Days in seconds instead of days: the slope shrinks by 86400, t, p and R^2 stay put.
  auto obs = syntheticGrowth({}, 3);
  std::vector<double> y, days, secs, inf;
  for (const auto& o : obs) {
    y.push_back(std::log(o.trait));
    days.push_back(o.days);
    secs.push_back(o.days * 86400.0);
    inf.push_back(o.infected);
  }
  auto a = fitOls(y, {{"days", days}, {"infected", inf}});
  auto b = fitOls(y, {{"days", secs}, {"infected", inf}});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(b->coefficients[1].estimate * 86400.0, a->coefficients[1].estimate, 1e-12);
  EXPECT_NEAR(b->coefficients[1].t, a->coefficients[1].t, 1e-8);
  EXPECT_NEAR(b->coefficients[2].p, a->coefficients[2].p, 1e-12);
  EXPECT_NEAR(b->r_squared, a->r_squared, 1e-12);
}

TEST(OlsEffectTest, SyntheticInfectionEffectIsRecovered) {
  const GrowthTruth truth;
  auto fit = testInfectionEffect(syntheticGrowth(truth, 42));
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  EXPECT_EQ(fit->observations, 200u);
  EXPECT_EQ(fit->df_resid, 197);
  const auto& inf = coefficient(*fit, "infected");
  const auto& days = coefficient(*fit, "days");
  EXPECT_LE(inf.ci_low, truth.effect);
  EXPECT_GE(inf.ci_high, truth.effect);
  EXPECT_LE(days.ci_low, truth.rate);
  EXPECT_GE(days.ci_high, truth.rate);
  // An effect of 3 noise sds over 100 plants per arm is far beyond chance.
  EXPECT_LT(inf.p, 1e-6);
  // The residual sd estimates the noise: its relative sd is about 1 / sqrt(2 * 197) = 5%.
  EXPECT_NEAR(fit->rmse, truth.noise, 0.2 * truth.noise);
}

TEST(OlsEffectTest, IntervalsCoverTheTruthAtTheirNominalRate) {
  // Over 400 seeded histories the 95% interval of the infected effect should cover -0.15 in
  // 95% of them; the binomial sd is sqrt(0.95 * 0.05 / 400) = 1.1%, so [0.91, 0.99] is 3.6 sd
  // either side. Too narrow standard errors (e.g. a wrong df) would fail this.
  const GrowthTruth truth;
  int covered = 0;
  const int runs = 400;
  for (int seed = 1; seed <= runs; ++seed) {
    auto fit = testInfectionEffect(syntheticGrowth(truth, 1000 + seed));
    ASSERT_TRUE(fit.ok());
    const auto& c = coefficient(*fit, "infected");
    covered += c.ci_low <= truth.effect && truth.effect <= c.ci_high;
  }
  const double rate = static_cast<double>(covered) / runs;
  EXPECT_GT(rate, 0.91);
  EXPECT_LT(rate, 0.99);
}

TEST(OlsEffectTest, TooFewObservationsIsAnError) {
  // Three parameters need four observations (one residual degree of freedom).
  auto fit = testInfectionEffect({{"a", 1, 0, false}, {"b", 2, 1, true}, {"c", 3, 2, false}});
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("at least 4"), std::string::npos) << fit.error().message;
}

TEST(OlsEffectTest, NonPositiveTraitNamesTheObservation) {
  auto obs = syntheticGrowth({}, 5);
  obs[17].trait = 0.0;
  auto fit = testInfectionEffect(obs);
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find(obs[17].label), std::string::npos) << fit.error().message;
  EXPECT_NE(fit.error().message.find("log"), std::string::npos);
}

TEST(OlsEffectTest, AllHealthyCannotEstimateTheInfectedEffect) {
  auto obs = syntheticGrowth({}, 6);
  for (auto& o : obs) o.infected = false;
  auto fit = testInfectionEffect(obs);
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("all 200 observations are healthy"), std::string::npos)
      << fit.error().message;
  EXPECT_NE(fit.error().message.find("infected effect cannot be estimated"), std::string::npos);
}

TEST(OlsEffectTest, AConstantTraitFitsWithoutANegativeF) {
  // Every plant 300 mm: nothing to explain. Rounding once left ssr above the total sum of
  // squares, a negative F, and Boost threw on it.
  std::vector<EffectObservation> obs;
  for (int plant = 0; plant < 8; ++plant)
    for (int day = 0; day < 4; ++day) obs.push_back({"o", 300.0, 2.0 * day, plant % 2 == 1});
  auto fit = testInfectionEffect(obs);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  EXPECT_FALSE(fit->f < 0);
  for (const auto& e : fit->effects) EXPECT_FALSE(e.f < 0) << e.name;
  EXPECT_NEAR(fit->coefficients[2].estimate, 0.0, 1e-9);
}

TEST(OlsEffectTest, OneSamplingDayCannotEstimateGrowth) {
  auto obs = syntheticGrowth({}, 7);
  for (auto& o : obs) o.days = 3;
  auto fit = testInfectionEffect(obs);
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("days effect cannot be estimated"), std::string::npos);
}

TEST(OlsEffectTest, ConstantRegressorInAGeneralDesignIsNamed) {
  auto fit = fitOls({1, 2, 3, 5, 4}, {{"x", {1, 2, 3, 4, 5}}, {"dose", {2, 2, 2, 2, 2}}});
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("'dose' is 2 for every one of the 5"), std::string::npos)
      << fit.error().message;
}

TEST(OlsEffectTest, ConfoundedDesignIsAnError) {
  // Infected plants only on day 4, healthy only on day 0: infected = days / 4 exactly.
  std::vector<EffectObservation> obs;
  for (int i = 0; i < 6; ++i)
    obs.push_back({"o" + std::to_string(i), 10.0 + i, i % 2 ? 4.0 : 0.0, i % 2 == 1});
  auto fit = testInfectionEffect(obs);
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("linearly dependent"), std::string::npos)
      << fit.error().message;
}

TEST(OlsEffectTest, BadInputsAreErrors) {
  EXPECT_FALSE(fitOls({1, 2, 3, 4}, {{"x", {1, 2, 3}}}).ok());                     // sizes
  EXPECT_FALSE(fitOls({1, 2, std::nan(""), 4}, {{"x", {1, 2, 3, 4}}}).ok());       // NaN y
  EXPECT_FALSE(fitOls({1, 2, 3, 4}, {{"x", {1, 2, 3, 5}}}, OlsParams{1.0}).ok());  // level
}

// ---- agreement with statsmodels -------------------------------------------------------------

// Relative deviations of our numbers from statsmodels', the largest kept for the report.
class Agreement {
 public:
  explicit Agreement(double tol) : tol_(tol) {}
  void check(double ours, double ref, const std::string& what) {
    const double dev = ref == 0.0 ? std::fabs(ours) : std::fabs(ours - ref) / std::fabs(ref);
    worst_ = std::max(worst_, dev);
    EXPECT_LE(dev, tol_) << what << ": ours " << ours << ", statsmodels " << ref;
  }
  double worst() const { return worst_; }

 private:
  double tol_;
  double worst_ = 0.0;
};

void compareWithStatsmodels(const OlsFit& fit, const nlohmann::json& ref, const std::string& tag) {
  Agreement a(1e-6);
  EXPECT_EQ(ref["nobs"].get<double>(), static_cast<double>(fit.observations));
  EXPECT_EQ(ref["df_resid"].get<double>(), fit.df_resid);
  for (const auto& c : fit.coefficients) {
    a.check(c.estimate, ref["params"][c.name], tag + " params " + c.name);
    a.check(c.std_error, ref["bse"][c.name], tag + " bse " + c.name);
    a.check(c.t, ref["tvalues"][c.name], tag + " t " + c.name);
    a.check(c.p, ref["pvalues"][c.name], tag + " p " + c.name);
    a.check(c.ci_low, ref["conf_int"][c.name][0], tag + " ci low " + c.name);
    a.check(c.ci_high, ref["conf_int"][c.name][1], tag + " ci high " + c.name);
  }
  for (const auto& e : fit.effects) {
    const auto& row = ref["anova"][e.name];
    a.check(e.sum_sq, row["sum_sq"], tag + " anova sum_sq " + e.name);
    a.check(e.df, row["df"], tag + " anova df " + e.name);
    a.check(e.f, row["F"], tag + " anova F " + e.name);
    a.check(e.p, row["PR(>F)"], tag + " anova p " + e.name);
  }
  a.check(fit.r_squared, ref["rsquared"], tag + " R^2");
  a.check(fit.adj_r_squared, ref["rsquared_adj"], tag + " adj R^2");
  a.check(fit.f, ref["fvalue"], tag + " F");
  a.check(fit.f_p, ref["f_pvalue"], tag + " F p");
  a.check(fit.ssr, ref["ssr"], tag + " SSR");
  a.check(fit.rmse, std::sqrt(ref["mse_resid"].get<double>()), tag + " RMSE");
  std::printf("[statsmodels %s] %s: largest relative deviation %.3g over %zu coefficients\n",
              ref["statsmodels_version"].get<std::string>().c_str(), tag.c_str(), a.worst(),
              fit.coefficients.size());
}

#define SKIP_WITHOUT_STATSMODELS()                                                               \
  if (!phenoarm::testing::statsmodelsAvailable())                                                \
  GTEST_SKIP() << "python3-statsmodels not found for " << phenoarm::testing::statsmodelsPython() \
               << "; install it (scripts/setup.sh) to run the reference comparison"

testing::ReferenceColumn traitColumn(const std::vector<EffectObservation>& obs) {
  testing::ReferenceColumn c{"trait", {}};
  for (const auto& o : obs) c.values.push_back(o.trait);
  return c;
}

std::vector<testing::ReferenceColumn> designColumns(const std::vector<EffectObservation>& obs) {
  testing::ReferenceColumn days{"days", {}}, inf{"infected", {}};
  for (const auto& o : obs) {
    days.values.push_back(o.days);
    inf.values.push_back(o.infected ? 1.0 : 0.0);
  }
  return {days, inf};
}

TEST(OlsEffectTest, AgreesWithStatsmodelsOnASyntheticHistory) {
  SKIP_WITHOUT_STATSMODELS();
  testing::TempDir dir("ols_sm");
  const auto obs = syntheticGrowth({}, 42);
  std::string error;
  auto ref =
      testing::runStatsmodelsOls(dir.path(), traitColumn(obs), designColumns(obs), true, error);
  ASSERT_TRUE(ref) << error;
  auto fit = testInfectionEffect(obs);
  ASSERT_TRUE(fit.ok());
  compareWithStatsmodels(*fit, *ref, "40 plants x 5 days");
}

TEST(OlsEffectTest, AgreesWithStatsmodelsOnASmallUnbalancedDesign) {
  SKIP_WITHOUT_STATSMODELS();
  // Nine observations, three infected, days unevenly spread, a weak effect: p-values in the
  // middle of (0, 1), where a wrong df or tail shows most. Values chosen by hand.
  const std::vector<EffectObservation> obs = {
      {"a", 31.0, 0, false}, {"b", 29.5, 0, true},  {"c", 35.2, 1, false},
      {"d", 33.1, 2, true},  {"e", 40.3, 3, false}, {"f", 36.0, 3, false},
      {"g", 44.8, 5, true},  {"h", 47.9, 6, false}, {"i", 52.6, 7, false},
  };
  testing::TempDir dir("ols_sm");
  std::string error;
  auto ref = testing::runStatsmodelsOls(dir.path(), traitColumn(obs), designColumns(obs), true,
                                        error, 0.1);
  ASSERT_TRUE(ref) << error;
  auto fit = testInfectionEffect(obs, OlsParams{0.9});
  ASSERT_TRUE(fit.ok());
  compareWithStatsmodels(*fit, *ref, "9 unbalanced, 90% intervals");
}

TEST(OlsEffectTest, AgreesWithStatsmodelsOnAGeneralDesign) {
  SKIP_WITHOUT_STATSMODELS();
  // Three regressors of very different scales, no log: the general fitOls path.
  std::mt19937 rng(9);
  std::normal_distribution<double> n01(0, 1);
  testing::ReferenceColumn y{"y", {}}, a{"a", {}}, b{"b", {}}, c{"c", {}};
  for (int i = 0; i < 30; ++i) {
    a.values.push_back(1000 + 200 * n01(rng));
    b.values.push_back(1e-3 * n01(rng));
    c.values.push_back(i % 3);
    y.values.push_back(5 + 0.002 * a.values.back() + 300 * b.values.back() - 0.4 * c.values.back() +
                       n01(rng));
  }
  testing::TempDir dir("ols_sm");
  std::string error;
  auto ref = testing::runStatsmodelsOls(dir.path(), y, {a, b, c}, false, error);
  ASSERT_TRUE(ref) << error;
  auto fit = fitOls(y.values, {{"a", a.values}, {"b", b.values}, {"c", c.values}});
  ASSERT_TRUE(fit.ok());
  compareWithStatsmodels(*fit, *ref, "general design, 3 regressors");
}

// ---- the whole chain: exported table + ELISA labels -> effect test ----------------------------

TEST(OlsEffectTest, ExportedTableAndLabelsRecoverTheEffect) {
  // 40 plants x 5 daily sessions written as `phenoarm-cli export` does (stem height rounded to
  // 0.1 mm), labels as an ELISA CSV; the sampling day comes from the session dates.
  const GrowthTruth truth;
  const auto obs = syntheticGrowth(truth, 77);
  std::vector<std::vector<std::string>> rows;
  std::string labels_csv = "plant_id,infected\n";
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const int plant = static_cast<int>(i) / truth.days, day = static_cast<int>(obs[i].days);
    SessionManifest m;
    m.id = "s" + std::to_string(i);
    m.plant.id = "P" + std::to_string(plant);
    m.plant.batch = "B1";
    m.plant.treatment = obs[i].infected ? "inoculated" : "mock";
    // Days 0..4 span a month end, which a day-of-month difference would get wrong.
    static const char* kDates[] = {"2026-11-28", "2026-11-29", "2026-11-30", "2026-12-01",
                                   "2026-12-02"};
    m.created = std::string(kDates[day]) + "T09:0" + std::to_string(plant % 10) + ":00Z";
    TraitsDocument doc;
    doc.traits.stem_height_m = obs[i].trait / 1000.0;
    for (auto& row : traitTableRows(m, doc)) rows.push_back(std::move(row));
    if (day == 0) labels_csv += m.plant.id + "," + (obs[i].infected ? "1" : "0") + "\n";
  }
  std::ostringstream csv;
  writeCsv(csv, traitTableColumns(), rows);
  auto table = parseCsv(csv.str());
  ASSERT_TRUE(table.ok());
  auto labels = parseInfectionLabels(labels_csv, "elisa.csv");
  ASSERT_TRUE(labels.ok()) << labels.error().message;
  auto selection = traitSelection("stem_height");
  ASSERT_TRUE(selection.ok());
  auto observations = traitObservations(*table, *selection, DaySource::SessionDate, *labels);
  ASSERT_TRUE(observations.ok()) << observations.error().message;
  const auto effect_obs = effectObservations(*observations);
  ASSERT_EQ(effect_obs.size(), obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) EXPECT_EQ(effect_obs[i].days, obs[i].days) << i;
  auto fit = testInfectionEffect(effect_obs);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  const auto& inf = coefficient(*fit, "infected");
  EXPECT_LE(inf.ci_low, truth.effect);
  EXPECT_GE(inf.ci_high, truth.effect);
  // Rounding to 0.1 mm of ~30-50 mm is < 0.2% on the log scale against 5% noise: the fit on
  // the table matches the fit on the exact values to well within one standard error.
  auto exact = testInfectionEffect(obs);
  ASSERT_TRUE(exact.ok());
  EXPECT_NEAR(inf.estimate, coefficient(*exact, "infected").estimate, 0.1 * inf.std_error);
}

}  // namespace
}  // namespace phenoarm::core
