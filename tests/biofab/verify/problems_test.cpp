// biofab verify: each problem at its coarsest levels against its analytic reference and its
// target (the finest default levels are the `long` tests of tests/biofab-long/), the
// convergence outputs, the observed order, and the command's files and exit statuses.
#include "fabcore/constants.h"
#include "biofab/command.h"
#include "biofab/verify.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) result.push_back(line);
  return result;
}

// The number after `label` in a level's details ("nu 0.4429 ..."), NaN when absent.
double detail(const biofab::VerifyLevel& level, const std::string& label) {
  const std::size_t at = level.details.find(label + " ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(level.details.substr(at + label.size() + 1));
}

// The common columns, then the problem's own quantities.
void expect_csv(const biofab::VerifyResult& result, const std::vector<std::string>& quantities = {}) {
  const std::vector<std::string> rows = lines(biofab::convergence_csv(result));
  ASSERT_EQ(rows.size(), result.levels.size() + 1);
  std::string header = "level,particles,dt,steps,seconds,error,reference,measured";
  for (const std::string& name : quantities) header += "," + name;
  EXPECT_EQ(rows[0], header);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::size_t commas = 0;
    for (char c : rows[i]) commas += c == ',' ? 1 : 0;
    EXPECT_EQ(commas, 7u + quantities.size()) << rows[i];
    EXPECT_EQ(rows[i].substr(0, rows[i].find(',')), std::to_string(i - 1));
  }
}

TEST(VerifyPatch, LinearFieldIsExactOnRegularJitteredAndSurfaceParticles) {
  const biofab::VerifyResult result = biofab::run_verification("patch", 2, 1);
  ASSERT_EQ(result.levels.size(), 2u);
  expect_csv(result);
  for (const biofab::VerifyLevel& level : result.levels) {
    EXPECT_LT(level.error, 1e-10) << level.details;
    EXPECT_NEAR(level.measured, level.reference, 1e-10);
    EXPECT_EQ(level.details.find("ill-conditioned"), std::string::npos) << level.details;
  }
  EXPECT_LT(result.levels[0].particles, result.levels[1].particles);
}

TEST(VerifyTension, TheMaterialAskedForIsTheMaterialSimulated) {
  const biofab::VerifyResult result = biofab::run_verification("tension", 2, 1);
  ASSERT_EQ(result.levels.size(), 2u);
  expect_csv(result, {"scene_sampling_E", "scene_sampling_nu"});
  for (const biofab::VerifyLevel& level : result.levels) {
    EXPECT_DOUBLE_EQ(level.reference, 3.0);
    EXPECT_GT(level.steps, 0u);
  }
  // The target, at 6 particles across: E within 3 % and nu within 5 % on the lattice, E
  // within 5 % and nu within 0.02 on the scene sampling (jitter 0.25), with the engine's
  // default settings.
  const biofab::VerifyLevel& finer = result.levels[1];
  EXPECT_LT(finer.error, 0.03) << finer.details;
  EXPECT_LT(finer.second_error, 0.05) << finer.details;
  EXPECT_NEAR(finer.quantity("scene_sampling_E"), 3.0, 0.05 * 3.0) << finer.details;
  EXPECT_NEAR(finer.quantity("scene_sampling_nu"), 0.45, 0.02) << finer.details;
  ASSERT_TRUE(result.target_met.has_value());
  EXPECT_TRUE(*result.target_met) << result.notes.back();
  EXPECT_LT(result.levels[1].error, result.levels[0].error);
  // The thesis engine leaves the jittered block soft (the defect the defaults remove).
  EXPECT_LT(detail(finer, "thesis engine on the scene sampling: E"), 0.8 * 3.0) << finer.details;
}

TEST(VerifyTorsion, PeriodOnTheLatticeAndOnTheSceneSampling) {
  const biofab::VerifyResult result = biofab::run_verification("torsion", 2, 1);
  ASSERT_EQ(result.levels.size(), 2u);
  expect_csv(result, {"scene_sampling_period"});
  // Analytic period 2 pi a / (2.5011 c_s) with c_s = sqrt(mu / rho), E = 3, nu = 0.3, rho = 1.
  const double shear_speed = std::sqrt(3.0 / (2.0 * 1.3));
  for (const biofab::VerifyLevel& level : result.levels) {
    EXPECT_NEAR(level.reference, 2.0 * fabcore::pi / (2.5011 * shear_speed), 1e-3);
    EXPECT_GT(level.dt, 0.0);
    EXPECT_GT(level.steps, 0u);
  }
  // The target, at 3 600 particles: within 5 % on the lattice and on the scene sampling.
  const biofab::VerifyLevel& finer = result.levels[1];
  EXPECT_LT(finer.error, 0.05) << finer.details;
  EXPECT_NEAR(finer.quantity("scene_sampling_period"), finer.reference, 0.05 * finer.reference) << finer.details;
  ASSERT_TRUE(result.target_met.has_value());
  EXPECT_TRUE(*result.target_met) << result.notes.back();
  EXPECT_LT(result.levels[1].error, result.levels[0].error);
  // The thesis engine's jittered sphere: soft non-affine modes lengthen the period.
  EXPECT_GT(detail(finer, "thesis engine on the scene sampling:"), 1.2 * finer.reference) << finer.details;
}

TEST(VerifyCantilever, TipDeflectionApproachesEulerBernoulli) {
  const biofab::VerifyResult result = biofab::run_verification("cantilever", 2, 1);
  ASSERT_EQ(result.levels.size(), 2u);
  expect_csv(result);
  for (const biofab::VerifyLevel& level : result.levels) {
    // q = rho g A = 2e-5, E I = 3 / 12: q L^4 / (8 E I) = 0.1 at x = L = 10, a little less
    // at the last layer.
    EXPECT_GT(level.reference, 0.095);
    EXPECT_LT(level.reference, 0.1);
    EXPECT_GT(level.steps, 0u);
  }
  // The error falls with resolution; the 5 % target is the finest default level's (long tests).
  EXPECT_LT(result.levels[1].error, result.levels[0].error);
  EXPECT_GT(biofab::observed_order(result.levels), 0.8);
}

TEST(VerifyHydrostatic, SettledColumnHasTheHydrostaticGradient) {
  const biofab::VerifyResult result = biofab::run_verification("hydrostatic", 2, 1);
  ASSERT_EQ(result.levels.size(), 2u);
  expect_csv(result);
  for (const biofab::VerifyLevel& level : result.levels) {
    EXPECT_DOUBLE_EQ(level.reference, 1.0);  // rho g
    EXPECT_GT(level.measured, level.reference) << level.details;
    // Settled: the fluid barely moves over the averaging window (1e-6 on this build).
    EXPECT_LT(detail(level, "largest fluid speed over them"), 1e-4) << level.details;
  }
  // 4 and 6 cubes up the height: 14.7 % and 1.97 % above rho g on this build, the error
  // falling with resolution; 16 and 108 fluid particles fitted.
  EXPECT_LT(result.levels[1].error, 0.025) << result.levels[1].details;
  EXPECT_LT(result.levels[1].error, 0.5 * result.levels[0].error);
}

TEST(VerifyCoalescence, SurfaceTensionMergesTwoDropsIntoOneRoundDrop) {
  const biofab::VerifyResult result = biofab::run_verification("coalescence", 3, 1);
  ASSERT_EQ(result.levels.size(), 3u);
  expect_csv(result);
  // 140 lattice points per drop of radius 1 (cell 1/2) at the coarsest level: the reference
  // is 2^(1/3) times the radius of the sphere of their N s^3 (s^3 = (1/2)^3 / 4).
  EXPECT_NEAR(result.levels[0].reference, std::cbrt(2.0 * 3.0 * 140.0 * (0.125 / 4.0) / (4.0 * fabcore::pi)), 1e-9);
  // The merged drop's radius converges to 2^(1/3) a and is within the 3 % of the target at
  // the finest level run here (6 cubes across a drop), and the drop is round (the
  // problem's target: moment ratio at least 0.9; 0.17 at the start).
  EXPECT_LT(result.levels[2].error, result.levels[0].error);
  const biofab::VerifyLevel& level = result.levels[2];
  EXPECT_LT(level.error, 0.03) << level.details;
  EXPECT_LT(level.second_error, 0.1) << level.details;
  EXPECT_NEAR(detail(level, "moment ratio"), 1.0 - level.second_error, 1e-3);
  // The drops' own centres, 2 a apart at the start, have run into each other.
  EXPECT_LT(detail(level, "centre distance"), 1.2) << level.details;
  // The Laplace pressure compresses the centre (its size, 2 sigma / R over k, is the open
  // target of SurfaceTension.LaplacePressureFollowsTwiceSigmaOverTheRadius).
  EXPECT_GT(detail(level, "centre density / rho0"), 1.0) << level.details;
}

TEST(VerifyOutput, ObservedOrderIsTheLeastSquaresSlope) {
  std::vector<biofab::VerifyLevel> levels(4);
  for (int i = 0; i < 4; ++i) {
    levels[i].level = i;
    levels[i].spacing = 0.2 / std::pow(2.0, i);
    levels[i].error = 3.0 * std::pow(levels[i].spacing, 2.0) * (i % 2 == 0 ? 1.1 : 1.0 / 1.1);
  }
  // Alternating factors 1.1 and 1/1.1 tilt the least-squares fit in a known way.
  const double slope = biofab::observed_order(levels);
  double mean_x = 0.0, mean_y = 0.0;
  for (const auto& level : levels) {
    mean_x += std::log(level.spacing) / 4.0;
    mean_y += std::log(level.error) / 4.0;
  }
  double sxy = 0.0, sxx = 0.0;
  for (const auto& level : levels) {
    sxy += (std::log(level.spacing) - mean_x) * (std::log(level.error) - mean_y);
    sxx += (std::log(level.spacing) - mean_x) * (std::log(level.spacing) - mean_x);
  }
  EXPECT_NEAR(slope, sxy / sxx, 1e-12);
  EXPECT_NEAR(slope, 2.0, 0.2);
  levels.resize(1);
  EXPECT_TRUE(std::isnan(biofab::observed_order(levels)));
}

TEST(VerifyOutput, SvgHasOneLabelledPointPerLevelAndTickLabels) {
  biofab::VerifyResult result;
  result.problem = "patch";
  for (int i = 0; i < 3; ++i) {
    biofab::VerifyLevel level;
    level.level = i;
    level.particles = 100u << (2 * i);
    level.seconds = 0.05 * std::pow(4.0, i);
    level.error = 0.1 / std::pow(2.0, i);
    result.levels.push_back(level);
  }
  const std::string svg = biofab::convergence_svg(result);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  std::size_t circles = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 3u);
  EXPECT_NE(svg.find("level 0 (100)"), std::string::npos);
  EXPECT_NE(svg.find("level 2 (1600)"), std::string::npos);
  EXPECT_NE(svg.find(">0.01<"), std::string::npos);  // a decade tick label on the x axis
  EXPECT_NE(svg.find(">0.1<"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

class VerifyCommand : public ::testing::Test {
protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("biofab_verify_" + std::to_string(getpid()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path folder_;
};

TEST_F(VerifyCommand, WritesCsvAndSvgAndPrintsTheOrder) {
  std::ostringstream out, err;
  const int status =
      biofab::biofab_main({"verify", "patch", "--out", folder_.string(), "--levels", "2", "--threads", "1"}, out, err);
  ASSERT_EQ(status, 0) << err.str();
  EXPECT_TRUE(fs::exists(folder_ / "convergence.csv"));
  EXPECT_TRUE(fs::exists(folder_ / "convergence.svg"));
  std::ifstream csv(folder_ / "convergence.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "level,particles,dt,steps,seconds,error,reference,measured");
  EXPECT_NE(out.str().find("observed order"), std::string::npos);
}

// A missed target is a result: the table and the files are written and the status is 1.
// The coarsest tension level (4 particles across) misses the 3 % target on the lattice.
TEST_F(VerifyCommand, AMissedTargetExitsOneAndSaysSo) {
  std::ostringstream out, err;
  const int status =
      biofab::biofab_main({"verify", "tension", "--out", folder_.string(), "--levels", "1", "--threads", "1"}, out, err);
  EXPECT_EQ(status, 1) << out.str() << err.str();
  EXPECT_NE(out.str().find("MISSED"), std::string::npos) << out.str();
  EXPECT_TRUE(fs::exists(folder_ / "convergence.csv"));
  const biofab::VerifyResult result = biofab::run_verification("tension", 1, 1);
  ASSERT_TRUE(result.target_met.has_value());
  EXPECT_FALSE(*result.target_met);
  EXPECT_GT(result.levels[0].error, 0.03);
}

TEST_F(VerifyCommand, BadProblemOrArgumentsExitTwoWithOneLineNamingTheProblems) {
  for (const std::vector<std::string>& arguments :
       {std::vector<std::string>{"verify", "bogus", "--out", folder_.string()},
        std::vector<std::string>{"verify"},
        std::vector<std::string>{"verify", "patch", "--levels", "0", "--out", folder_.string()},
        std::vector<std::string>{"verify", "patch", "--levels", "9", "--out", folder_.string()},
        std::vector<std::string>{"verify", "patch", "--frobnicate"}}) {
    std::ostringstream out, err;
    EXPECT_EQ(biofab::biofab_main(arguments, out, err), 2) << arguments.size();
    const std::string message = err.str();
    EXPECT_EQ(message.find('\n'), message.size() - 1) << message;
    EXPECT_NE(message.find("patch, tension, torsion, cantilever"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(folder_));
  EXPECT_THROW(biofab::run_verification("bogus", 1, 1), fabcore::InputError);
}

}  // namespace
