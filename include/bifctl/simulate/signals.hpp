// Standard test signals for control inputs, and time series read from CSV.
//
//   step(t0=1, amplitude=0.01)                     A for t >= t0
//   pulse(t0=1, width=0.5, amplitude=0.01)         A on [t0, t0 + width)
//   doublet(t0=1, width=0.5, amplitude=0.01)       +A, then -A, width each
//   sweep(t0=0, duration=20, f0=0.1, f1=2, amplitude=0.01)
//        A sin(2 pi (f0 tau + (f1 - f0) tau^2 / (2 duration))), tau = t - t0,
//        on [t0, t0 + duration): a linear chirp, frequencies in Hz
//   csv:FILE.csv                                    piecewise linear in time
//
// Every signal also takes offset=V (the value outside the signal, added
// throughout; default 0). A signal is smooth between its breakpoints; the
// integrator stops and restarts there, and evaluates each piece by its own
// formula (`piece_time` picks the piece), so jumps are resolved exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/model/jet.hpp"

namespace bifctl {

enum class SignalKind { kStep, kPulse, kDoublet, kSweep, kTimeSeries };
std::string ToString(SignalKind kind);

// Samples of one input: strictly increasing times, held constant before the
// first and after the last.
struct TimeSeries {
  std::vector<double> times;
  std::vector<double> values;
  std::string source;  // file and column, for messages
};

struct Signal {
  SignalKind kind = SignalKind::kStep;
  double start = 0.0;      // t0
  double width = 0.0;      // pulse, doublet
  double duration = 0.0;   // sweep
  double amplitude = 0.0;  // A
  double offset = 0.0;
  double f0 = 0.0, f1 = 0.0;  // sweep, Hz
  std::shared_ptr<const TimeSeries> series;
  std::string text;  // as given

  // Times where the signal or its slope jumps, increasing.
  std::vector<double> Breakpoints() const;
  // Value at t, with the formula of the piece that contains `piece_time`.
  template <class T>
  T Value(const T& t, double piece_time) const;
  double Value(double t) const { return Value<double>(t, t); }
};

// The signal that `text` describes, nullopt when the text is no signal
// (a number or an expression). `what` names the option in messages;
// `column` is the CSV column read for csv:FILE (when the file has more
// than two columns). Throws InputError for a malformed signal.
std::optional<Signal> ParseSignal(const std::string& text, const std::string& what,
                                  const std::string& column);

// Reads a CSV with a header; the first column is time. InputError with
// file:line for anything malformed.
TimeSeries ReadTimeSeriesCsv(const std::string& path, const std::string& column);

template <class T>
T Signal::Value(const T& t, double piece_time) const {
  using std::sin;
  const double on = offset + amplitude;
  switch (kind) {
    case SignalKind::kStep:
      return T(piece_time >= start ? on : offset);
    case SignalKind::kPulse:
      return T(piece_time >= start && piece_time < start + width ? on : offset);
    case SignalKind::kDoublet:
      if (piece_time >= start && piece_time < start + width) return T(on);
      if (piece_time >= start + width && piece_time < start + 2 * width)
        return T(offset - amplitude);
      return T(offset);
    case SignalKind::kSweep: {
      if (piece_time < start || piece_time >= start + duration) return T(offset);
      const T tau = t - T(start);
      const T phase = 2.0 * M_PI * (f0 * tau + (f1 - f0) / (2.0 * duration) * tau * tau);
      return T(offset) + amplitude * sin(phase);
    }
    case SignalKind::kTimeSeries: {
      const auto& times = series->times;
      const auto& values = series->values;
      const auto upper = std::upper_bound(times.begin(), times.end(), piece_time);
      if (upper == times.begin()) return T(offset + values.front());
      if (upper == times.end()) return T(offset + values.back());
      const size_t k = static_cast<size_t>(upper - times.begin()) - 1;
      const double slope = (values[k + 1] - values[k]) / (times[k + 1] - times[k]);
      return T(offset + values[k]) + slope * (t - T(times[k]));
    }
  }
  return T(offset);
}

}  // namespace bifctl
