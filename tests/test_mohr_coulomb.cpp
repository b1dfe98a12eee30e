// Mohr-Coulomb envelope fits (calibration/mohr_coulomb.h) and the PEAKS.csv reader
// (calibration/peaks_csv.h): known envelopes recovered from synthetic states, the paper's
// published envelope from its five peaks, standard errors against an independent numpy
// computation, and every error path with its message.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "calibration/mohr_coulomb.h"
#include "calibration/peaks_csv.h"

using namespace demcal::calibration;
using Catch::Matchers::Contains;

namespace {

constexpr double kMPa = 1e6;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// sigma_1 = 2 c sqrt(N) + N sigma_3 with N = (1 + sin phi) / (1 - sin phi): the states that
// lie exactly on the envelope tau = c + sigma tan(phi).
std::vector<FailureState> states_on_envelope(double cohesion, double phi_deg,
                                             const std::vector<double>& sigma3) {
  const double s = std::sin(phi_deg * kDegToRad);
  const double n = (1.0 + s) / (1.0 - s);
  std::vector<FailureState> states;
  for (double p : sigma3) states.push_back({p, 2.0 * cohesion * std::sqrt(n) + n * p});
  return states;
}

// The paper's five peaks, read from Li et al. 2022 Fig. 2 (../shared/docs/li2022-model.md s. 7).
std::vector<FailureState> paper_peaks() {
  const double sigma3[] = {10, 20, 40, 60, 80};
  const double deviator[] = {38.2, 47.7, 69.7, 80.1, 105.7};
  std::vector<FailureState> states;
  for (int k = 0; k < 5; ++k)
    states.push_back({sigma3[k] * kMPa, (sigma3[k] + deviator[k]) * kMPa});
  return states;
}

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// A folder of its own under the system temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("demcal_mohr_coulomb_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

TEST_CASE("both fits recover a known envelope from states on it", "[mohr_coulomb]") {
  const double cohesion = GENERATE(0.5e6, 10e6, 35e6);  // [Pa]
  const double phi_deg = GENERATE(5.0, 18.49, 30.0, 55.0);
  const std::vector<double> sigma3 = {0.0, 5e6, 10e6, 20e6, 40e6, 80e6};
  const auto states = states_on_envelope(cohesion, phi_deg, sigma3);
  INFO("c = " << cohesion << " Pa, phi = " << phi_deg << " deg");

  for (const MohrCoulombFit& fit :
       {fit_mohr_coulomb_sigma1_on_sigma3(states), fit_mohr_coulomb_t_on_s(states)}) {
    INFO("method " << to_string(fit.method));
    REQUIRE(fit.ok());
    CHECK(fit.cohesion == Approx(cohesion).epsilon(1e-9));
    CHECK(fit.friction_angle_deg == Approx(phi_deg).epsilon(1e-9));
    CHECK(fit.r_squared == Approx(1.0).epsilon(1e-12));
    CHECK(fit.points == 6);
    CHECK(fit.has_standard_errors);
    CHECK(fit.cohesion_std_error < 1e-6 * cohesion);
    CHECK(fit.friction_angle_std_error_deg < 1e-6);
    CHECK_FALSE(fit.negative_cohesion);
    CHECK(fit.message.empty());
  }
  const auto a = fit_mohr_coulomb_sigma1_on_sigma3(states);
  const double s = std::sin(phi_deg * kDegToRad);
  CHECK(a.slope == Approx((1 + s) / (1 - s)).epsilon(1e-9));
  CHECK(a.intercept == Approx(2 * cohesion * std::sqrt((1 + s) / (1 - s))).epsilon(1e-9));
  const auto b = fit_mohr_coulomb_t_on_s(states);
  CHECK(b.slope == Approx(s).epsilon(1e-9));
  CHECK(b.intercept == Approx(cohesion * std::cos(phi_deg * kDegToRad)).epsilon(1e-9));
}

TEST_CASE("the paper's five peaks give its envelope c = 10.53 MPa, phi = 18.49 deg",
          "[mohr_coulomb]") {
  const MohrCoulombEnvelope env = fit_mohr_coulomb(paper_peaks());
  REQUIRE(env.ok());
  CHECK(env.method == MohrCoulombFitMethod::kSigma1OnSigma3);  // the default, the paper's
  // sigma_1 = 29.26 MPa + 1.929 sigma_3 -> phi = 18.49 deg, c = 10.53 MPa, to the printed digits.
  CHECK(fixed(env.intercept / kMPa, 2) == "29.26");
  CHECK(fixed(env.slope, 3) == "1.929");
  CHECK(fixed(env.cohesion / kMPa, 2) == "10.53");
  CHECK(fixed(env.friction_angle_deg, 2) == "18.49");
  CHECK(env.points == 5);
  CHECK(env.has_standard_errors);
  CHECK_FALSE(env.negative_cohesion);
  // The top level is a copy of the primary fit.
  CHECK(env.cohesion == env.sigma1_on_sigma3.cohesion);
  CHECK(env.r_squared == env.sigma1_on_sigma3.r_squared);
  CHECK(env.t_on_s.ok());
}

TEST_CASE("standard errors agree with an independent numpy computation", "[mohr_coulomb]") {
  // Reference numbers for the paper's five peaks (in Pa), from /usr/bin/python3 with numpy
  // 1.24: np.linalg.lstsq for (a, b), cov = s^2 inv(X^T X) with s^2 = SSE / (n - 2), c and
  // phi by the paper's formulas (asin, (1 - sin)/(2 cos)), and their standard errors from
  // sqrt(diag(J cov J^T)) with J by central finite differences (step 1e-6 relative), i.e.
  // without the analytic derivatives of the C++ code. A Monte Carlo (200k refits of data
  // regenerated with normal residuals of the fitted s) gave 1.278e6 Pa and 0.901 deg for fit
  // A and 1.276e6 Pa and 0.899 deg for fit B: the first-order values are within 1 %.
  const auto states = paper_peaks();
  const MohrCoulombFit a = fit_mohr_coulomb_sigma1_on_sigma3(states);
  REQUIRE(a.ok());
  const double tol = 1e-7;
  CHECK(a.intercept == Approx(29260975.609756064).epsilon(tol));
  CHECK(a.slope == Approx(1.929024390243902).epsilon(tol));
  CHECK(a.r_squared == Approx(0.9967818902919868).epsilon(tol));
  CHECK(a.residual_std_error == Approx(3624218.446726607).epsilon(tol));
  CHECK(a.intercept_std_error == Approx(3113043.058022562).epsilon(tol));
  CHECK(a.slope_std_error == Approx(0.06328159904202063).epsilon(tol));
  CHECK(a.intercept_slope_covariance == Approx(-168191.55264723286).epsilon(tol));
  CHECK(a.cohesion == Approx(1.0533918333184332e+07).epsilon(tol));
  CHECK(a.friction_angle_deg == Approx(18.492395129254579).epsilon(tol));
  CHECK(a.cohesion_std_error == Approx(1.2713952928498797e+06).epsilon(1e-6));
  CHECK(a.friction_angle_std_error_deg == Approx(0.89126782687147088).epsilon(1e-6));

  const MohrCoulombFit b = fit_mohr_coulomb_t_on_s(states);
  REQUIRE(b.ok());
  CHECK(b.intercept == Approx(9917306.170723224).epsilon(tol));
  CHECK(b.slope == Approx(0.3181336200325291).epsilon(tol));
  CHECK(b.r_squared == Approx(0.9936081769215832).epsilon(tol));
  CHECK(b.intercept_std_error == Approx(1250571.644877584).epsilon(tol));
  CHECK(b.slope_std_error == Approx(0.01473172944583864).epsilon(tol));
  CHECK(b.intercept_slope_covariance == Approx(-16524.196126714734).epsilon(tol));
  CHECK(b.cohesion == Approx(1.0460787108590266e+07).epsilon(tol));
  CHECK(b.friction_angle_deg == Approx(18.55009162317068).epsilon(tol));
  CHECK(b.cohesion_std_error == Approx(1.2704089657099855e+06).epsilon(1e-6));
  CHECK(b.friction_angle_std_error_deg == Approx(0.89032180364617197).epsilon(1e-6));
}

TEST_CASE("two states are the minimum: a fit without standard errors", "[mohr_coulomb]") {
  const auto states = states_on_envelope(5e6, 25.0, {10e6, 30e6});
  const MohrCoulombEnvelope env = fit_mohr_coulomb(states);
  REQUIRE(env.ok());
  CHECK(env.cohesion == Approx(5e6).epsilon(1e-9));
  CHECK(env.friction_angle_deg == Approx(25.0).epsilon(1e-9));
  CHECK(env.r_squared == 1.0);
  CHECK_FALSE(env.has_standard_errors);
  CHECK(env.cohesion_std_error == 0.0);  // NaN-free: the flag says they are undefined
  CHECK(env.friction_angle_std_error_deg == 0.0);
  CHECK_FALSE(env.t_on_s.has_standard_errors);
  const nlohmann::ordered_json j = to_json(env);
  CHECK(j["has_standard_errors"] == false);
  CHECK(j["cohesion_std_error"].is_null());
  CHECK(j["friction_angle_std_error_deg"].is_null());
  CHECK(j["cohesion"].is_number());
  CHECK_THAT(env.BriefReport(), Contains("no standard errors"));
}

TEST_CASE("bad failure states give a clear error, never an exception", "[mohr_coulomb]") {
  SECTION("no state and one state") {
    for (const auto& states :
         {std::vector<FailureState>{}, std::vector<FailureState>{{1e6, 5e6}}}) {
      const MohrCoulombEnvelope env = fit_mohr_coulomb(states);
      CHECK_FALSE(env.ok());
      CHECK(env.status == MohrCoulombStatus::kTooFewPoints);
      CHECK_THAT(env.message, Contains("at least 2 failure states") &&
                                  Contains("got " + std::to_string(states.size())));
      CHECK(std::isnan(env.cohesion));
      CHECK(env.t_on_s.status == MohrCoulombStatus::kTooFewPoints);
    }
  }
  SECTION("all sigma_3 equal") {
    const MohrCoulombEnvelope env = fit_mohr_coulomb({{20e6, 60e6}, {20e6, 70e6}, {20e6, 65e6}});
    CHECK(env.status == MohrCoulombStatus::kEqualConfiningPressures);
    CHECK_THAT(env.message,
               Contains("same sigma_3 = 20 MPa") && Contains("two different confining pressures"));
  }
  SECTION("slope b < 1 and b = 1: no positive friction angle") {
    for (const auto& states : {std::vector<FailureState>{{10e6, 30e6}, {20e6, 35e6}},
                               std::vector<FailureState>{{10e6, 30e6}, {20e6, 40e6}}}) {
      const MohrCoulombEnvelope env = fit_mohr_coulomb(states);
      CHECK(env.status == MohrCoulombStatus::kFrictionAngleNotPositive);
      CHECK_THAT(env.message, Contains("slope b =") && Contains("is <= 1"));
      CHECK(std::isfinite(env.slope));  // the failed regression is still reported
      CHECK(env.t_on_s.status == MohrCoulombStatus::kFrictionAngleNotPositive);
      CHECK_THAT(env.t_on_s.message, Contains("b' =") && Contains("<= 0"));
    }
  }
  SECTION("(s, t) slope b' >= 1") {
    const MohrCoulombFit fit = fit_mohr_coulomb_t_on_s({{20e6, 40e6}, {10e6, 60e6}});
    CHECK(fit.status == MohrCoulombStatus::kFrictionAngleNot90OrLess);
    CHECK(fit.slope == Approx(3.0));
    CHECK_THAT(fit.message, Contains("b' = 3") && Contains(">= 1"));
  }
  SECTION("NaN and infinite stresses") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const auto& states :
         {std::vector<FailureState>{{10e6, 40e6}, {20e6, nan}, {40e6, 90e6}},
          std::vector<FailureState>{{10e6, 40e6}, {inf, 50e6}, {40e6, 90e6}}}) {
      const MohrCoulombEnvelope env = fit_mohr_coulomb(states);
      CHECK(env.status == MohrCoulombStatus::kNonFiniteValue);
      CHECK_THAT(env.message, Contains("failure state #2 is not finite"));
    }
  }
  SECTION("sigma_1 below sigma_3") {
    const MohrCoulombEnvelope env = fit_mohr_coulomb({{10e6, 40e6}, {50e6, 20e6}});
    CHECK(env.status == MohrCoulombStatus::kSigma1BelowSigma3);
    CHECK_THAT(env.message, Contains("#2") && Contains("major principal stress"));
  }
  SECTION("invalid options") {
    MohrCoulombOptions options;
    options.equal_pressure_tolerance = -1.0;
    std::string error;
    CHECK_FALSE(options.IsValid(&error));
    CHECK_THAT(error, Contains("equal_pressure_tolerance"));
    const MohrCoulombEnvelope env = fit_mohr_coulomb(paper_peaks(), options);
    CHECK(env.status == MohrCoulombStatus::kInvalidOptions);
  }
  SECTION("the JSON of a failed envelope says why, with nulls for undefined values") {
    const nlohmann::ordered_json j = to_json(fit_mohr_coulomb({{1e6, 5e6}}));
    CHECK(j["status"] == "too_few_points");
    CHECK(j["cohesion"].is_null());
    CHECK(j["friction_angle_deg"].is_null());
    CHECK(j["r_squared"].is_null());
    CHECK_THAT(j["message"].get<std::string>(), Contains("at least 2"));
  }
}

TEST_CASE("a negative cohesion is reported and flagged, or rejected on request", "[mohr_coulomb]") {
  // sigma_1 = -5 MPa + 3 sigma_3: b = 3 gives phi = 30 deg, a < 0 gives c < 0.
  const std::vector<FailureState> states = {{10e6, 25e6}, {20e6, 55e6}, {40e6, 115e6}};
  const MohrCoulombEnvelope env = fit_mohr_coulomb(states);
  CHECK(env.ok());
  CHECK(env.negative_cohesion);
  CHECK(env.cohesion == Approx(-5e6 / (2 * std::sqrt(3.0))).epsilon(1e-9));
  CHECK(env.friction_angle_deg == Approx(30.0).epsilon(1e-9));
  CHECK_THAT(env.warning, Contains("negative cohesion"));
  CHECK(to_json(env)["negative_cohesion"] == true);

  MohrCoulombOptions strict;
  strict.reject_negative_cohesion = true;
  const MohrCoulombEnvelope rejected = fit_mohr_coulomb(states, strict);
  CHECK_FALSE(rejected.ok());
  CHECK(rejected.status == MohrCoulombStatus::kNegativeCohesion);
  CHECK_THAT(rejected.message, Contains("negative cohesion"));
}

TEST_CASE("the primary fit is an option; JSON has the keys other tools read", "[mohr_coulomb]") {
  MohrCoulombOptions options;
  options.primary_method = MohrCoulombFitMethod::kTOnS;
  const MohrCoulombEnvelope env = fit_mohr_coulomb(paper_peaks(), options);
  REQUIRE(env.ok());
  CHECK(env.method == MohrCoulombFitMethod::kTOnS);
  CHECK(env.cohesion == env.t_on_s.cohesion);
  CHECK(env.friction_angle_deg == env.t_on_s.friction_angle_deg);
  CHECK(env.slope == env.t_on_s.slope);

  const nlohmann::ordered_json j = to_json(fit_mohr_coulomb(paper_peaks()));
  for (const char* key : {"cohesion", "friction_angle_deg", "r_squared", "cohesion_std_error",
                          "friction_angle_std_error_deg", "intercept", "slope"})
    CHECK(j[key].is_number());
  CHECK(j["cohesion"].get<double>() == Approx(10.5339e6).epsilon(1e-5));  // SI: Pa
  CHECK(j["method"] == "sigma1_on_sigma3");
  CHECK(j["points"] == 5);
  CHECK(j["status"] == "success");
  CHECK(j["t_on_s"]["method"] == "t_on_s");
  CHECK(j["t_on_s"]["friction_angle_deg"].get<double>() == Approx(18.5501).epsilon(1e-5));
  CHECK(j["sigma1_on_sigma3"]["slope"].get<double>() == Approx(1.92902).epsilon(1e-5));
}

TEST_CASE("peak and residual envelopes from one list of tests", "[mohr_coulomb]") {
  // The paper's residual deviators at 20 % strain (approximate; li2022-model.md section 7).
  const double sigma3[] = {10, 20, 40, 60, 80};
  const double peak[] = {38.2, 47.7, 69.7, 80.1, 105.7};
  const double residual[] = {13.5, 24, 39, 58, 74};
  std::vector<StrengthTestResult> tests;
  for (int k = 0; k < 5; ++k)
    tests.push_back(
        {sigma3[k] * kMPa, (sigma3[k] + peak[k]) * kMPa, (sigma3[k] + residual[k]) * kMPa});
  const PeakAndResidualEnvelopes both = fit_peak_and_residual(tests);
  REQUIRE(both.ok());
  CHECK(both.peak.cohesion == fit_mohr_coulomb(paper_peaks()).cohesion);
  CHECK(both.residual.cohesion < both.peak.cohesion);
  CHECK(both.residual.points == 5);

  tests[2].residual_sigma1 = std::numeric_limits<double>::quiet_NaN();
  const PeakAndResidualEnvelopes broken = fit_peak_and_residual(tests);
  CHECK(broken.peak.ok());
  CHECK(broken.residual.status == MohrCoulombStatus::kNonFiniteValue);
  CHECK_FALSE(broken.ok());
}

TEST_CASE("Mohr circles, tangent points and the envelope line", "[mohr_coulomb]") {
  const MohrCircle circle = mohr_circle({10e6, 40e6});
  CHECK(circle.centre == 25e6);
  CHECK(circle.radius == 15e6);
  CHECK(envelope_shear_stress(2e6, 45.0, 3e6) == Approx(5e6));

  const auto states = states_on_envelope(8e6, 28.0, {0.0, 10e6, 30e6});
  const MohrCoulombEnvelope env = fit_mohr_coulomb(states);
  const MohrDiagram d = mohr_diagram(states, env, 11);
  REQUIRE(d.circles.size() == 3);
  REQUIRE(d.tangent_points.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const MohrPoint p = d.tangent_points[k];
    // On the circle and on the envelope line: the envelope touches every circle.
    CHECK(std::hypot(p.normal_stress - d.circles[k].centre, p.shear_stress) ==
          Approx(d.circles[k].radius).epsilon(1e-12));
    CHECK(p.shear_stress ==
          Approx(envelope_shear_stress(8e6, 28.0, p.normal_stress)).epsilon(1e-9));
  }
  REQUIRE(d.envelope_line.size() == 11);
  CHECK(d.envelope_line.front().normal_stress == 0.0);
  CHECK(d.envelope_line.front().shear_stress == Approx(8e6).epsilon(1e-9));
  CHECK(d.envelope_line.back().normal_stress == Approx(d.circles[2].centre + d.circles[2].radius));
  CHECK(mohr_diagram(states, fit_mohr_coulomb({}), 11).envelope_line.empty());
}

TEST_CASE("PEAKS.csv: units, sigma1 or deviator columns, comments, extra columns",
          "[mohr_coulomb]") {
  const TempDir dir;
  SECTION("MPa, deviator column, comments and blank lines") {
    const auto file = dir.write("peaks.csv",
                                "# the paper's peaks\n"
                                "sigma3[MPa],deviator[MPa]\n"
                                "10,38.2\n"
                                "\n"
                                "20,47.7\n"
                                "# a comment between rows\n"
                                "40,69.7\n60,80.1\n80,105.7\n");
    const PeaksCsv peaks = read_peaks_csv(file);
    REQUIRE(peaks.ok());
    REQUIRE(peaks.states.size() == 5);
    CHECK(peaks.from_deviator);
    CHECK(peaks.states[0].sigma3 == 10e6);
    CHECK(peaks.states[0].sigma1 == Approx(48.2e6).epsilon(1e-15));
    CHECK(peaks.lines == std::vector<int>{3, 5, 7, 8, 9});
    const MohrCoulombEnvelope env = fit_mohr_coulomb(peaks.states);
    CHECK(fixed(env.cohesion / kMPa, 2) == "10.53");
    CHECK(fixed(env.friction_angle_deg, 2) == "18.49");
  }
  SECTION("Pa, sigma1 column, spaces around names, extra columns, CRLF") {
    const auto file = dir.write("peaks_pa.csv",
                                "test , sigma3 [Pa] ,note, sigma1[Pa]\r\n"
                                "a, 1e7 ,x, 4.82e7\r\n"
                                "b,20000000,y,67700000\r\n");
    const PeaksCsv peaks = read_peaks_csv(file);
    REQUIRE(peaks.ok());
    REQUIRE(peaks.states.size() == 2);
    CHECK_FALSE(peaks.from_deviator);
    CHECK(peaks.sigma3_column == "sigma3 [Pa]");
    CHECK(peaks.states[0].sigma3 == 1e7);
    CHECK(peaks.states[0].sigma1 == 4.82e7);
    CHECK(peaks.states[1].sigma1 == 6.77e7);
  }
  SECTION("different units per column") {
    const PeaksCsv peaks =
        read_peaks_csv(dir.write("mixed.csv", "sigma1[kPa],sigma3[MPa]\n48200,10\n"));
    REQUIRE(peaks.ok());
    CHECK(peaks.states[0].sigma1 == Approx(48.2e6).epsilon(1e-15));
    CHECK(peaks.states[0].sigma3 == 10e6);
  }
}

TEST_CASE("PEAKS.csv: errors name the file, the line, the column and the problem",
          "[mohr_coulomb]") {
  const TempDir dir;
  auto read = [&](const std::string& text) {
    const auto file = dir.write("bad.csv", text);
    const PeaksCsv p = read_peaks_csv(file);
    CHECK_FALSE(p.ok());
    CHECK(p.states.empty());
    CHECK_THAT(p.message, Contains(file.string()));
    return p;
  };
  SECTION("missing unit") {
    const PeaksCsv p = read("sigma3,deviator[MPa]\n10,38.2\n");
    CHECK(p.error_line == 1);
    CHECK_THAT(p.message, Contains("bad.csv:1: 'sigma3': missing unit") && Contains("[MPa]"));
  }
  SECTION("unknown unit (case-sensitive)") {
    const PeaksCsv p = read("# c\nsigma3[mPa],deviator[MPa]\n10,38.2\n");
    CHECK(p.error_line == 2);
    CHECK_THAT(p.message, Contains("'sigma3[mPa]': unknown unit [mPa]"));
  }
  SECTION("malformed unit") {
    const PeaksCsv p = read("sigma3[MPa,deviator[MPa]\n10,38.2\n");
    CHECK_THAT(p.message, Contains("malformed unit"));
  }
  SECTION("missing sigma3 column") {
    const PeaksCsv p = read("pressure[MPa],deviator[MPa]\n10,38.2\n");
    CHECK(p.error_column == "sigma3");
    CHECK_THAT(p.message, Contains(":1: 'sigma3': required column missing"));
  }
  SECTION("neither sigma1 nor deviator") {
    const PeaksCsv p = read("sigma3[MPa],q[MPa]\n10,38.2\n");
    CHECK_THAT(p.message, Contains("neither a sigma1 nor a deviator column"));
  }
  SECTION("both sigma1 and deviator") {
    const PeaksCsv p = read("sigma3[MPa],sigma1[MPa],deviator[MPa]\n10,48.2,38.2\n");
    CHECK_THAT(p.message, Contains("either sigma1 or deviator, not both"));
  }
  SECTION("a column twice") {
    const PeaksCsv p = read("sigma3[MPa],sigma3[Pa],deviator[MPa]\n10,1e7,38.2\n");
    CHECK_THAT(p.message, Contains("'sigma3': column given twice"));
  }
  SECTION("bad number") {
    const PeaksCsv p = read("sigma3[MPa],deviator[MPa]\n10,38.2\n20,4x7.7\n");
    CHECK(p.error_line == 3);
    CHECK(p.error_column == "deviator[MPa]");
    CHECK_THAT(p.message, Contains("bad.csv:3: 'deviator[MPa]': \"4x7.7\" is not a number"));
  }
  SECTION("missing value") {
    const PeaksCsv p = read("sigma3[MPa],deviator[MPa]\n10,38.2\n,47.7\n");
    CHECK_THAT(p.message, Contains(":3: 'sigma3[MPa]': missing value"));
  }
  SECTION("non-finite value") {
    const PeaksCsv p = read("sigma3[MPa],deviator[MPa]\n10,nan\n");
    CHECK_THAT(p.message, Contains(":2: 'deviator[MPa]': \"nan\" is not a finite number"));
    const PeaksCsv q = read("sigma3[MPa],deviator[MPa]\n10,38.2\ninf,47.7\n");
    CHECK_THAT(q.message, Contains(":3: 'sigma3[MPa]': \"inf\" is not a finite number"));
  }
  SECTION("too few and too many values in a row") {
    CHECK_THAT(read("sigma3[MPa],deviator[MPa]\n10\n").message, Contains(":2: too few values"));
    CHECK_THAT(read("sigma3[MPa],deviator[MPa]\n10,38.2,7\n").message,
               Contains(":2: too many values"));
  }
  SECTION("empty file, comments only, header only") {
    CHECK_THAT(read("").message, Contains("the file is empty"));
    CHECK_THAT(read("# only a comment\n\n").message, Contains("the file is empty"));
    CHECK_THAT(read("sigma3[MPa],deviator[MPa]\n# no rows\n").message,
               Contains(":1: no data row after the header"));
  }
  SECTION("missing file") {
    const auto missing = dir.path() / "does_not_exist.csv";
    const PeaksCsv p = read_peaks_csv(missing);
    CHECK_FALSE(p.ok());
    CHECK_THAT(p.message, Contains(missing.string()) && Contains("no such file"));
  }
}

TEST_CASE("data/biaxial/li2022_peaks.csv holds the paper's five peaks", "[mohr_coulomb]") {
  const PeaksCsv peaks = read_peaks_csv(std::filesystem::path(DEMCAL_SOURCE_DIR) / "data" /
                                        "biaxial" / "li2022_peaks.csv");
  REQUIRE(peaks.ok());
  REQUIRE(peaks.states.size() == 5);
  const auto reference = paper_peaks();
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(peaks.states[k].sigma3 == reference[k].sigma3);
    CHECK(peaks.states[k].sigma1 == Approx(reference[k].sigma1).epsilon(1e-15));
  }
  const MohrCoulombEnvelope env = fit_mohr_coulomb(peaks.states);
  CHECK(fixed(env.cohesion / kMPa, 2) == "10.53");
  CHECK(fixed(env.friction_angle_deg, 2) == "18.49");
}
