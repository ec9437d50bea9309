// Test signals: values and time derivatives (through dual numbers) in closed
// form, pieces at breakpoints, parse errors, CSV time series.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/signals.hpp"

namespace bifctl {
namespace {

Signal Parse(const std::string& text) {
  auto s = ParseSignal(text, "--input u", "u");
  EXPECT_TRUE(s.has_value()) << text;
  return *s;
}

TEST(Signals, StepPulseDoubletValuesAndPieces) {
  const Signal step = Parse("step(t0=1, amplitude=0.5, offset=0.1)");
  EXPECT_DOUBLE_EQ(step.Value(0.5), 0.1);
  EXPECT_DOUBLE_EQ(step.Value(1.0), 0.6);               // right-continuous
  EXPECT_DOUBLE_EQ(step.Value<double>(1.0, 0.5), 0.1);  // the piece before
  EXPECT_EQ(step.Breakpoints(), std::vector<double>({1.0}));
  const Signal doublet = Parse("doublet(t0=1, width=0.5, amplitude=2)");
  EXPECT_DOUBLE_EQ(doublet.Value(1.2), 2.0);
  EXPECT_DOUBLE_EQ(doublet.Value(1.7), -2.0);
  EXPECT_DOUBLE_EQ(doublet.Value(2.0), 0.0);
  EXPECT_EQ(doublet.Breakpoints(), std::vector<double>({1.0, 1.5, 2.0}));
  const Signal pulse = Parse("pulse(width=0.25, amplitude=3)");
  EXPECT_DOUBLE_EQ(pulse.Value(0.0), 3.0);
  EXPECT_DOUBLE_EQ(pulse.Value(0.25), 0.0);
}

TEST(Signals, SweepIsALinearChirpWithExactDerivative) {
  const Signal sweep = Parse("sweep(t0=1, duration=10, f0=0.1, f1=2.1, amplitude=0.5)");
  const double tau = 3.0, t = 1.0 + tau;
  const double phase = 2 * M_PI * (0.1 * tau + 2.0 / 20.0 * tau * tau);
  EXPECT_NEAR(sweep.Value(t), 0.5 * std::sin(phase), 1e-15);
  Dual td(t);
  td[1] = 1.0;
  const Dual v = sweep.Value(td, t);
  const double rate = 2 * M_PI * (0.1 + 2.0 / 10.0 * tau);  // d phase / dt
  EXPECT_NEAR(v[1], 0.5 * std::cos(phase) * rate, 1e-13);
  EXPECT_DOUBLE_EQ(sweep.Value(11.5), 0.0);
}

TEST(Signals, TimeSeriesFromCsvIsPiecewiseLinear) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("bifctl_series_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  std::ofstream(path) << "t,dCl,dCn\n0,0,1\n1,0,3\n3,0,-1\n";
  const Signal s = *ParseSignal("csv:" + path, "--input dCn", "dCn");
  // Column 'u' is absent and the file has three columns.
  EXPECT_THROW(ParseSignal("csv:" + path, "--input u", "u"), InputError);
  std::filesystem::remove(path);
  ASSERT_EQ(s.kind, SignalKind::kTimeSeries);
  EXPECT_DOUBLE_EQ(s.Value(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(s.Value(0.5), 2.0);
  EXPECT_DOUBLE_EQ(s.Value(2.0), 1.0);
  EXPECT_DOUBLE_EQ(s.Value(5.0), -1.0);
  Dual t(0.5);
  t[1] = 1.0;
  EXPECT_DOUBLE_EQ(s.Value(t, 0.5)[1], 2.0);
}

TEST(Signals, NumbersAndExpressionsAreNoSignals) {
  EXPECT_FALSE(ParseSignal("0.5", "--input u", "u").has_value());
  EXPECT_FALSE(ParseSignal("-2*beta", "--input u", "u").has_value());
  EXPECT_FALSE(ParseSignal("stepper", "--input u", "u").has_value());
}

TEST(Signals, MalformedSignalsNameWhatIsWrong) {
  auto message = [](const std::string& text) {
    try {
      ParseSignal(text, "--input u", "u");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("step(t0=1)").find("needs amplitude="), std::string::npos);
  EXPECT_NE(message("pulse(t0=1, width=-1, amplitude=1)").find("width must be positive"),
            std::string::npos);
  EXPECT_NE(message("step(t0=1, amp=1)").find("'amp=1'"), std::string::npos);
  EXPECT_NE(message("step(t0=x, amplitude=1)").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(message("step(amplitude=1").find("must end with ')'"), std::string::npos);
  EXPECT_NE(message("csv:/no/such/file.csv").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace bifctl
