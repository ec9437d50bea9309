#include "bifctl/simulate/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using UblasVector = boost::numeric::ublas::vector<double>;
using UblasMatrix = boost::numeric::ublas::matrix<double>;

bool AllFinite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

std::string DescribeState(const ModelInfo& info, const double* x) {
  std::string s;
  for (int i = 0; i < info.state_count(); ++i)
    s += fmt::format("{}{}={:.10g}", i ? ", " : "", info.states[i].name, x[i]);
  return s;
}

// f(x, t) of the driven model with the parameters and constant inputs of
// the run; `piece_time` selects the signal pieces.
class RightHandSide {
 public:
  RightHandSide(const DrivenModel& model, const OperatingPoint& start)
      : model_(model),
        n_(static_cast<int>(start.x.size())),
        time_index_(model.time_index()),
        p_(start.p.data(), start.p.data() + start.p.size()),
        u_(start.u.data(), start.u.data() + start.u.size()),
        u_effective_(u_.size()) {
    p_.push_back(0.0);
  }
  int state_count() const { return n_; }
  void SetPiece(double piece_time) { piece_ = piece_time; }
  double piece() const { return piece_; }

  void Evaluate(const double* x, double t, double* f) {
    p_[time_index_] = t;
    model_.EvaluateAt(x, p_.data(), u_.data(), piece_, f);
    ++evaluations;
  }
  // Inputs in effect at (x, t); the parameters with the time set.
  const double* InputsAt(const double* x, double t) {
    p_[time_index_] = t;
    model_.Inputs(x, p_.data(), u_.data(), piece_, u_effective_.data());
    return u_effective_.data();
  }
  const double* ParametersAt(double t) {
    p_[time_index_] = t;
    return p_.data();
  }
  // J = df/dx through the feedback laws, and df/dt: exact (dual numbers).
  void Jacobian(const double* x, double t, UblasMatrix& jacobian, UblasVector& dfdt) {
    ++jacobians;
    const size_t np = p_.size(), nu = u_.size();
    xd_.resize(n_);
    pd_.resize(np);
    ud_.resize(nu);
    fd_.resize(n_);
    for (int i = 0; i < n_; ++i) xd_[i] = Dual(x[i]);
    p_[time_index_] = t;
    for (size_t i = 0; i < np; ++i) pd_[i] = Dual(p_[i]);
    for (size_t i = 0; i < nu; ++i) ud_[i] = Dual(u_[i]);
    for (int j = 0; j < n_; ++j) {
      xd_[j][1] = 1.0;
      model_.EvaluateAt(xd_.data(), pd_.data(), ud_.data(), piece_, fd_.data());
      xd_[j][1] = 0.0;
      for (int i = 0; i < n_; ++i) jacobian(i, j) = fd_[i][1];
    }
    if (model_.time_dependent()) {
      pd_[time_index_][1] = 1.0;
      model_.EvaluateAt(xd_.data(), pd_.data(), ud_.data(), piece_, fd_.data());
      for (int i = 0; i < n_; ++i) dfdt[i] = fd_[i][1];
    } else {
      for (int i = 0; i < n_; ++i) dfdt[i] = 0.0;
    }
  }

  long long evaluations = 0;
  long long jacobians = 0;

 private:
  const DrivenModel& model_;
  int n_;
  int time_index_;
  double piece_ = 0.0;
  std::vector<double> p_, u_, u_effective_;
  std::vector<Dual> xd_, pd_, ud_, fd_;
};

enum class StepStatus { kAccepted, kNonFinite, kStepTooSmall };

// One integration method behind a common face: accepted steps, the state
// anywhere within the last step, the rate at the current state.
class Stepper {
 public:
  Stepper(RightHandSide* rhs, const IntegratorOptions& options)
      : rhs_(rhs), options_(options), n_(rhs->state_count()) {
    x_.resize(n_), f_.resize(n_), x_old_.resize(n_), f_old_.resize(n_);
  }
  virtual ~Stepper() = default;
  virtual void Initialize(double t, const double* x, double dt) {
    t_ = t_old_ = t;
    std::copy(x, x + n_, x_.begin());
    rhs_->Evaluate(x_.data(), t_, f_.data());
    rate_valid_ = true;
    dt_ = dt;
  }
  // One accepted step that ends at or before t_limit.
  virtual StepStatus Step(double t_limit) = 0;
  virtual void StateAt(double t, double* out) = 0;
  const double* rate() {
    if (!rate_valid_) {
      rhs_->Evaluate(x_.data(), t_, f_.data());
      rate_valid_ = true;
    }
    return f_.data();
  }
  double time() const { return t_; }
  double previous_time() const { return t_old_; }
  const double* state() const { return x_.data(); }
  const double* previous_state() const { return x_old_.data(); }
  double step_size() const { return dt_; }
  void set_step_size(double dt) { dt_ = dt; }
  long long rejected = 0;

 protected:
  double MinStep() const { return 1e-14 * std::max(1.0, std::abs(t_)); }
  double Limit(double dt) const {
    return options_.max_step > 0 ? std::min(dt, options_.max_step) : dt;
  }
  RightHandSide* rhs_;
  IntegratorOptions options_;
  int n_;
  State x_, f_, x_old_, f_old_;
  double t_ = 0, t_old_ = 0, dt_ = 0;
  bool rate_valid_ = false;
};

class DormandPrinceStepper final : public Stepper {
 public:
  using Dopri = odeint::runge_kutta_dopri5<State>;
  using Checker =
      odeint::default_error_checker<double, odeint::range_algebra, odeint::default_operations>;
  using Adjuster = odeint::default_step_adjuster<double, double>;
  using Controlled = odeint::controlled_runge_kutta<Dopri, Checker, Adjuster>;

  DormandPrinceStepper(RightHandSide* rhs, const IntegratorOptions& o)
      : Stepper(rhs, o),
        controlled_(Checker(o.absolute_tolerance, o.relative_tolerance, 1.0, 1.0),
                    Adjuster(o.max_step), Dopri()) {
    x_new_.resize(n_), f_new_.resize(n_);
  }

  StepStatus Step(double t_limit) override {
    auto system = [this](const State& x, State& f, double t) {
      rhs_->Evaluate(x.data(), t, f.data());
    };
    for (;;) {
      dt_ = Limit(dt_);
      const bool clamped = t_ + dt_ >= t_limit;
      double dt = clamped ? t_limit - t_ : dt_;
      double t = t_;
      const odeint::controlled_step_result result =
          controlled_.try_step(system, x_, f_, t, x_new_, f_new_, dt);
      if (result == odeint::success &&
          (!AllFinite(x_new_.data(), n_) || !AllFinite(f_new_.data(), n_))) {
        ++rejected;
        dt_ = 0.25 * (clamped ? t_limit - t_ : dt_);
        if (dt_ < MinStep()) return StepStatus::kNonFinite;
        continue;
      }
      if (result != odeint::success) {
        ++rejected;
        dt_ = dt;
        if (dt_ < MinStep()) return StepStatus::kStepTooSmall;
        continue;
      }
      t_old_ = t_;
      t_ = clamped ? t_limit : t;
      dt_ = clamped ? std::max(dt_, dt) : dt;
      std::swap(x_old_, x_), std::swap(x_, x_new_);
      std::swap(f_old_, f_), std::swap(f_, f_new_);
      return StepStatus::kAccepted;
    }
  }
  void StateAt(double t, double* out) override {
    out_.resize(n_);
    controlled_.stepper().calc_state(t, out_, x_old_, f_old_, t_old_, x_, f_, t_);
    std::copy(out_.begin(), out_.end(), out);
  }

 private:
  Controlled controlled_;
  State x_new_, f_new_, out_;
};

// Boost.Odeint's rosenbrock4 takes df/dt, but its coefficients for the time
// derivative are given to 3-4 digits (Hairer and Wanner's L-stable set),
// which costs the method its order on non-autonomous problems. So a
// time-dependent system is integrated as an autonomous one with time as an
// extra state (tau' = 1, its Jacobian column df/dt): exact and full order.
class RosenbrockStepper final : public Stepper {
 public:
  using Controller = odeint::rosenbrock4_controller<odeint::rosenbrock4<double>>;
  RosenbrockStepper(RightHandSide* rhs, const IntegratorOptions& o, bool time_dependent)
      : Stepper(rhs, o),
        size_(n_ + (time_dependent ? 1 : 0)),
        x_in_(size_),
        x_new_(size_),
        x_out_(size_),
        x_old_u_(size_),
        jacobian_(n_, n_),
        dfdt_(n_) {}

  void Initialize(double t, const double* x, double dt) override {
    Stepper::Initialize(t, x, dt);
    // A fresh controller: no step-size history across a restart.
    controller_.emplace(options_.absolute_tolerance, options_.relative_tolerance,
                        options_.max_step);
  }
  StepStatus Step(double t_limit) override {
    const bool augmented = size_ > n_;
    auto system = [this, augmented](const UblasVector& x, UblasVector& f, double t) {
      rhs_->Evaluate(&x[0], augmented ? x[n_] : t, &f[0]);
      if (augmented) f[n_] = 1.0;
    };
    auto jacobian = [this, augmented](const UblasVector& x, UblasMatrix& j, double t,
                                      UblasVector& dfdt) {
      if (!augmented) {
        rhs_->Jacobian(&x[0], t, j, dfdt);
        return;
      }
      rhs_->Jacobian(&x[0], x[n_], jacobian_, dfdt_);
      for (int r = 0; r <= n_; ++r) {
        for (int c = 0; c < n_; ++c) j(r, c) = r < n_ ? jacobian_(r, c) : 0.0;
        j(r, n_) = r < n_ ? dfdt_[r] : 0.0;
        dfdt[r] = 0.0;
      }
    };
    auto pair = std::make_pair(system, jacobian);
    for (int i = 0; i < n_; ++i) x_in_[i] = x_[i];
    if (augmented) x_in_[n_] = t_;
    for (;;) {
      dt_ = Limit(dt_);
      const bool clamped = t_ + dt_ >= t_limit;
      double dt = clamped ? t_limit - t_ : dt_;
      double t = t_;
      odeint::controlled_step_result result;
      try {
        result = controller_->try_step(pair, x_in_, t, x_new_, dt);
      } catch (const std::exception&) {
        result = odeint::fail;
        dt = 0.25 * dt;
      }
      if (result == odeint::success && !AllFinite(&x_new_[0], n_)) {
        ++rejected;
        dt_ = 0.25 * (clamped ? t_limit - t_ : dt_);
        if (dt_ < MinStep()) return StepStatus::kNonFinite;
        continue;
      }
      if (result != odeint::success) {
        ++rejected;
        dt_ = dt;
        if (dt_ < MinStep()) return StepStatus::kStepTooSmall;
        continue;
      }
      controller_->stepper().prepare_dense_output();
      t_old_ = t_;
      t_ = clamped ? t_limit : t;
      dt_ = clamped ? std::max(dt_, dt) : dt;
      x_old_u_ = x_in_;
      std::swap(x_old_, x_);
      for (int i = 0; i < n_; ++i) x_[i] = x_new_[i];
      rate_valid_ = false;
      return StepStatus::kAccepted;
    }
  }
  void StateAt(double t, double* out) override {
    controller_->stepper().calc_state(t, x_out_, x_old_u_, t_old_, x_new_, t_);
    for (int i = 0; i < n_; ++i) out[i] = x_out_[i];
  }

 private:
  int size_;
  std::optional<Controller> controller_;
  UblasVector x_in_, x_new_, x_out_, x_old_u_;
  UblasMatrix jacobian_;
  UblasVector dfdt_;
};

template <class Vector>
struct FixedSize : std::integral_constant<int, 0> {};
template <size_t N>
struct FixedSize<std::array<double, N>> : std::integral_constant<int, static_cast<int>(N)> {};

// Classical fourth-order Runge-Kutta with a fixed step, the state held in
// `Vector` (std::vector for any size, std::array for the small sizes).
template <class Vector>
class RungeKutta4Stepper final : public Stepper {
 public:
  RungeKutta4Stepper(RightHandSide* rhs, const IntegratorOptions& o) : Stepper(rhs, o) {
    if constexpr (kFixedSize == 0) {
      x_in_.resize(n_), f_in_.resize(n_), x_out_.resize(n_);
    }
  }
  StepStatus Step(double t_limit) override {
    auto system = [this](const Vector& x, Vector& f, double t) {
      rhs_->Evaluate(x.data(), t, f.data());
    };
    const double h = options_.fixed_step;
    // A last step shorter than 1e-9 h is merged into this one.
    const bool last = t_ + h * (1 + 1e-9) >= t_limit;
    const double dt = last ? t_limit - t_ : h;
    Copy(x_.data(), x_in_.data());
    Copy(f_.data(), f_in_.data());
    stepper_.do_step(system, x_in_, f_in_, t_, x_out_, dt);
    t_old_ = t_;
    t_ = last ? t_limit : t_ + dt;
    std::swap(x_old_, x_), std::swap(f_old_, f_);
    Copy(x_out_.data(), x_.data());
    rhs_->Evaluate(x_.data(), t_, f_.data());
    if (!AllFinite(x_.data(), n_) || !AllFinite(f_.data(), n_)) return StepStatus::kNonFinite;
    return StepStatus::kAccepted;
  }
  // Cubic Hermite between the ends of the step.
  void StateAt(double t, double* out) override {
    const double h = t_ - t_old_;
    const double s = h > 0 ? (t - t_old_) / h : 1.0;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
                 h11 = s3 - s2;
    for (int i = 0; i < n_; ++i)
      out[i] = h00 * x_old_[i] + h10 * h * f_old_[i] + h01 * x_[i] + h11 * h * f_[i];
  }

 private:
  // With a compile-time size the copy is a few moves, not a call.
  void Copy(const double* from, double* to) const {
    if constexpr (kFixedSize > 0) {
      for (int i = 0; i < kFixedSize; ++i) to[i] = from[i];
    } else {
      std::copy_n(from, n_, to);
    }
  }
  static constexpr int kFixedSize = FixedSize<Vector>::value;
  odeint::runge_kutta4_classic<Vector> stepper_;
  Vector x_in_{}, f_in_{}, x_out_{};
};

// Up to this many states the fixed-step method works on std::array, whose
// stage loops odeint unrolls: for HP115 (4 states) that is a third of the
// cost of a step.
constexpr int kFixedSizeStates = 16;

template <int N>
std::unique_ptr<Stepper> MakeRungeKutta4(RightHandSide* rhs, const IntegratorOptions& o) {
  if constexpr (N > kFixedSizeStates) {
    return std::make_unique<RungeKutta4Stepper<State>>(rhs, o);
  } else {
    if (rhs->state_count() == N)
      return std::make_unique<RungeKutta4Stepper<std::array<double, N>>>(rhs, o);
    return MakeRungeKutta4<N + 1>(rhs, o);
  }
}

std::unique_ptr<Stepper> MakeStepper(RightHandSide* rhs, const IntegratorOptions& o,
                                     bool time_dependent) {
  switch (o.method) {
    case IntegrationMethod::kDormandPrince:
      return std::make_unique<DormandPrinceStepper>(rhs, o);
    case IntegrationMethod::kRosenbrock:
      return std::make_unique<RosenbrockStepper>(rhs, o, time_dependent);
    case IntegrationMethod::kRungeKutta4:
      return MakeRungeKutta4<1>(rhs, o);
  }
  return nullptr;
}

// Hairer, Norsett and Wanner's first guess: 1% of |x| / |x'| in the norm of
// the tolerances.
double InitialStep(const IntegratorOptions& o, const double* x, const double* f, int n,
                   double span) {
  if (o.method == IntegrationMethod::kRungeKutta4) return o.fixed_step;
  if (o.initial_step > 0) return o.initial_step;
  double d0 = 0, d1 = 0;
  for (int i = 0; i < n; ++i) {
    const double scale = o.absolute_tolerance + o.relative_tolerance * std::abs(x[i]);
    d0 += (x[i] / scale) * (x[i] / scale);
    d1 += (f[i] / scale) * (f[i] / scale);
  }
  d0 = std::sqrt(d0 / n), d1 = std::sqrt(d1 / n);
  double h = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h = std::min(h, 0.01 * span);
  if (o.max_step > 0) h = std::min(h, o.max_step);
  return std::max(h, 1e-12 * std::max(1.0, span));
}

}  // namespace

bool SimulationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(t0) || !std::isfinite(t_end))
    return fail("the start and end times must be finite");
  if (!(t_end > t0))
    return fail(fmt::format("the end time ({}) must be after the start ({})", t_end, t0));
  if (!(output_step >= 0) || !std::isfinite(output_step))
    return fail("the output step must be a positive number (or 0 for 1000 intervals)");
  if (record_samples && output_step > 0 && (t_end - t0) / output_step > 5e7)
    return fail("the output step gives more than 50 million samples");
  if (!max_memory.IsValid()) return fail("the memory budget must be positive");
  if (!(event_tolerance > 0) || !std::isfinite(event_tolerance))
    return fail("the event tolerance must be positive");
  if (!integrator.IsValid(why)) return false;
  if (!steady_state.IsValid(why)) return false;
  return true;
}

std::string ToString(SimulationTermination t) {
  switch (t) {
    case SimulationTermination::kReachedEnd:
      return "reached end";
    case SimulationTermination::kStoppedByEvent:
      return "stopped by event";
    case SimulationTermination::kSettled:
      return "settled";
    case SimulationTermination::kDiverged:
      return "diverged";
    case SimulationTermination::kNonFinite:
      return "non-finite";
    case SimulationTermination::kStepSizeTooSmall:
      return "step size too small";
    case SimulationTermination::kMaxSteps:
      return "too many steps";
    case SimulationTermination::kMemoryLimit:
      return "memory limit";
  }
  return "";
}

double SimulationSampleCount(const SimulationOptions& options) {
  if (!options.record_samples) return 0.0;
  const double span = options.t_end - options.t0;
  const double step = options.output_step > 0 ? options.output_step : span / 1000;
  // The regular samples, one at t_end and one where the run stops.
  return std::floor(span / step + 1e-9) + 3;
}

double SimulationSampleBytes(const SimulationOptions& options, int state_count, int input_count) {
  // Held twice at the end: the run's buffers, copied into the result's
  // matrices (and the buffers grow by doubling: up to as much again).
  return SimulationSampleCount(options) * 8.0 * (1 + state_count + input_count) * 3;
}

SimulationResult Simulate(const SimulationProblem& problem, const SimulationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (!problem.model) throw InputError("simulation without a model");
  const DrivenModel& model = *problem.model;
  const ModelInfo& info = model.base().info();
  const int n = info.state_count(), m = info.input_count();
  if (problem.start.x.size() != n || problem.start.p.size() != info.parameter_count() ||
      problem.start.u.size() != m)
    throw InputError("the starting point does not match the model's sizes");
  const double sample_bytes = SimulationSampleBytes(options, n, m);
  if (!options.max_memory.Fits(sample_bytes))
    throw InputError(fmt::format(
        "the {:.0f} samples of the time history ({} states and {} inputs each) would take {}, "
        "more than the memory budget of {}: a larger output step or a shorter run",
        SimulationSampleCount(options), n, m, FormatBytes(sample_bytes),
        FormatBytes(options.max_memory.bytes())));

  RightHandSide rhs(model, problem.start);
  std::unique_ptr<Stepper> stepper = MakeStepper(&rhs, options.integrator, model.time_dependent());
  SimulationResult result;
  const double t0 = options.t0, t_end = options.t_end, span = t_end - t0;
  const double window_length =
      options.steady_state.window > 0 ? options.steady_state.window : 0.25 * span;
  // Knots are kept only where the steady state will be decided from them.
  const double record_from = options.stop_when_settled ? t0
                             : options.classify        ? t_end - window_length
                                                       : INFINITY;
  TrajectoryWindow window(n);

  // Samples.
  const double sample_step = options.output_step > 0 ? options.output_step : span / 1000;
  const long long sample_count =
      !options.record_samples ? 0
                              : static_cast<long long>(std::floor(span / sample_step + 1e-9)) + 1;
  long long next_sample = 0;
  auto sample_time = [&](long long k) {
    return k < sample_count ? t0 + static_cast<double>(k) * sample_step : t_end;
  };
  const bool end_sample = sample_count > 0 && sample_time(sample_count - 1) < t_end - 1e-12 * span;
  const long long total_samples = sample_count + (end_sample ? 1 : 0);
  std::vector<double> sample_states, sample_inputs;
  // Inputs in samples are right-continuous: at a breakpoint, the value that
  // holds from there on.
  double piece_end = t_end;
  auto record_sample = [&](double t, const double* x) {
    result.times.push_back(t);
    sample_states.insert(sample_states.end(), x, x + n);
    const double piece = rhs.piece();
    if (t >= piece_end) rhs.SetPiece(t);
    const double* u = rhs.InputsAt(x, t);
    rhs.SetPiece(piece);
    sample_inputs.insert(sample_inputs.end(), u, u + m);
  };

  // Events.
  const auto& events = problem.events;
  std::vector<double> g(events.size());
  auto event_value = [&](const EventSpec& e, const double* x, double t) {
    const double* u = rhs.InputsAt(x, t);
    return e.function->Evaluate(x, rhs.ParametersAt(t), u);
  };
  auto guard_holds = [&](const EventSpec& e, const double* x, double t) {
    if (!e.guard) return true;
    const double* u = rhs.InputsAt(x, t);
    return e.GuardHolds(e.guard->Evaluate(x, rhs.ParametersAt(t), u));
  };
  std::vector<double> scratch(n);
  // The crossing in [a, b] to within the tolerance; returns the time on the
  // far side, where the crossing has happened.
  auto locate = [&](const EventSpec& e, double a, double ga, double b, double gb) {
    const bool rising = ga < 0;
    auto after = [&](double v) { return rising ? v >= 0 : v <= 0; };
    int side = 0;
    for (int it = 0; it < 200 && b - a > options.event_tolerance; ++it) {
      double s = (a * gb - b * ga) / (gb - ga);
      if (!(s > a && s < b)) s = 0.5 * (a + b);
      stepper->StateAt(s, scratch.data());
      const double v = event_value(e, scratch.data(), s);
      if (after(v)) {
        b = s, gb = v;
        if (v == 0) break;
        if (side == +1) ga *= 0.5;
        side = +1;
      } else {
        a = s, ga = v;
        if (side == -1) gb *= 0.5;
        side = -1;
      }
    }
    return b;
  };
  // An event record: the record, its state and its name on the heap.
  const double event_bytes = sizeof(EventRecord) + HeapBlockBytes(8.0 * n) + HeapBlockBytes(32);
  auto record_event = [&](int index, double t, const double* x, bool stops) {
    EventRecord r;
    r.event = index;
    r.name = events[index].name;
    r.t = t;
    r.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    r.stopped = stops;
    result.events.push_back(std::move(r));
  };

  std::vector<double> breaks = model.Breakpoints(t0, t_end);
  breaks.push_back(t_end);
  double t = t0;
  std::vector<double> x(problem.start.x.data(), problem.start.x.data() + n);
  std::vector<double> x_event(n), rate_event(n);
  double dt = 0;
  bool done = false;
  double next_check = t0 + window_length;
  auto finish = [&](SimulationTermination termination, std::string message) {
    result.termination = termination;
    result.message = std::move(message);
    done = true;
  };

  for (size_t piece = 0; piece < breaks.size() && !done; ++piece) {
    const double b = breaks[piece];
    if (b <= t) continue;
    rhs.SetPiece(0.5 * (t + b));
    piece_end = b;
    stepper->Initialize(t, x.data(), dt);
    if (piece == 0) {
      if (!AllFinite(stepper->rate(), n)) {
        finish(SimulationTermination::kNonFinite,
               fmt::format("the right-hand side is not finite at the start, t = {} ({})", t,
                           DescribeState(info, x.data())));
        break;
      }
      dt = InitialStep(options.integrator, x.data(), stepper->rate(), n, span);
      stepper->set_step_size(dt);
    }
    for (size_t e = 0; e < events.size(); ++e) g[e] = event_value(events[e], x.data(), t);
    if (piece == 0) {
      if (next_sample < total_samples && sample_time(next_sample) <= t) {
        record_sample(t, x.data());
        ++next_sample;
      }
      if (t >= record_from) window.Append(t, x.data(), stepper->rate());
      for (size_t e = 0; e < events.size() && !done; ++e) {
        if (events[e].HoldsAtStart(g[e]) && guard_holds(events[e], x.data(), t)) {
          record_event(static_cast<int>(e), t, x.data(), events[e].stop);
          if (events[e].stop)
            finish(SimulationTermination::kStoppedByEvent,
                   fmt::format("stopped by event '{}' at t = {}", events[e].name, t));
        }
      }
    }
    while (!done && t < b) {
      if (result.stats.accepted_steps >= options.integrator.max_steps) {
        finish(SimulationTermination::kMaxSteps,
               fmt::format("stopped after {} steps at t = {} ({})", result.stats.accepted_steps, t,
                           DescribeState(info, x.data())));
        break;
      }
      const StepStatus status = stepper->Step(b);
      if (status != StepStatus::kAccepted) {
        std::string where = fmt::format("t = {:.10g} ({})", t, DescribeState(info, x.data()));
        std::vector<double> f(n);
        rhs.Evaluate(x.data(), t, f.data());
        for (int i = 0; i < n; ++i) {
          if (!std::isfinite(f[i])) {
            where += fmt::format("; the equation for '{}' is {} there", info.states[i].name, f[i]);
            break;
          }
        }
        if (status == StepStatus::kNonFinite) {
          finish(SimulationTermination::kNonFinite,
                 "the solution became non-finite (NaN or Inf) in the step after " + where);
        } else {
          finish(SimulationTermination::kStepSizeTooSmall,
                 fmt::format("the step size fell below {:.3g} at {}; the model may be stiff "
                             "(try rosenbrock4) or singular there",
                             1e-14 * std::max(1.0, std::abs(t)), where));
        }
        break;
      }
      ++result.stats.accepted_steps;
      // What the run keeps, every 256 steps (a few hundred steps add a few
      // KB at most).
      if ((result.stats.accepted_steps & 255) == 0) {
        // Sizes, doubled for the buffers' growth: what they can come to.
        const double samples =
            16.0 *
            static_cast<double>(result.times.size() + sample_states.size() + sample_inputs.size());
        const double events = 2.0 * static_cast<double>(result.events.size()) * event_bytes;
        if (!options.max_memory.Fits(window.StoredBytes() + samples + events)) {
          // Where the run stops is a sample, as at any early end (t and x
          // are still those of the previous step).
          if (total_samples > 0 && (result.times.empty() || result.times.back() != t))
            record_sample(t, x.data());
          finish(SimulationTermination::kMemoryLimit,
                 fmt::format(
                     "stopped at t = {:.10g} at the memory budget of {}: the steady-state window "
                     "({} steps since t = {:.6g}) takes {}, the {} samples {} and the {} events "
                     "{} (with room for their buffers to double); a shorter window or run, or a "
                     "larger output step",
                     t, FormatBytes(options.max_memory.bytes()), window.size(),
                     window.size() > 0 ? window.time(0) : t, FormatBytes(window.StoredBytes()),
                     result.times.size(), FormatBytes(samples), result.events.size(),
                     FormatBytes(events)));
          break;
        }
      }
      const double t_prev = stepper->previous_time(), t_now = stepper->time();
      const double* x_now = stepper->state();

      // Events in this step, in time order, up to the first that stops.
      struct Hit {
        double t;
        int event;
      };
      std::vector<Hit> hits;
      for (size_t e = 0; e < events.size(); ++e) {
        const double g_now = event_value(events[e], x_now, t_now);
        if (events[e].Crosses(g[e], g_now)) {
          hits.push_back({locate(events[e], t_prev, g[e], t_now, g_now), static_cast<int>(e)});
        }
        g[e] = g_now;
      }
      std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& c) { return a.t < c.t; });
      bool stopped = false;
      double t_stop = t_now;
      for (const Hit& hit : hits) {
        stepper->StateAt(hit.t, x_event.data());
        if (!guard_holds(events[hit.event], x_event.data(), hit.t)) continue;
        const bool stops = events[hit.event].stop;
        record_event(hit.event, hit.t, x_event.data(), stops);
        if (stops) {
          stopped = true;
          t_stop = hit.t;
          break;
        }
      }
      const double t_reached = stopped ? t_stop : t_now;
      if (stopped) stepper->StateAt(t_stop, x_event.data());
      const double* x_reached = stopped ? x_event.data() : x_now;

      while (next_sample < total_samples && sample_time(next_sample) <= t_reached) {
        const double ts = sample_time(next_sample++);
        if (ts == t_now) {
          record_sample(ts, x_now);
        } else {
          stepper->StateAt(ts, scratch.data());
          record_sample(ts, scratch.data());
        }
      }
      if (t_reached >= record_from) {
        if (stopped) {
          rhs.Evaluate(x_reached, t_reached, rate_event.data());
          window.Append(t_reached, x_reached, rate_event.data());
        } else {
          window.Append(t_now, x_now, stepper->rate());
        }
      }
      t = t_reached;
      x.assign(x_reached, x_reached + n);
      const bool sampled_here = !result.times.empty() && result.times.back() == t;
      if (stopped) {
        if (!sampled_here && total_samples > 0) record_sample(t, x.data());
        finish(SimulationTermination::kStoppedByEvent,
               fmt::format("stopped by event '{}' at t = {:.12g}", result.events.back().name, t));
        break;
      }
      double largest = 0;
      for (int i = 0; i < n; ++i) largest = std::max(largest, std::abs(x[i]));
      if (largest > options.steady_state.divergence_bound) {
        if (!sampled_here && total_samples > 0) record_sample(t, x.data());
        finish(SimulationTermination::kDiverged,
               fmt::format("diverged: |x| passed {:g} at t = {:.10g}",
                           options.steady_state.divergence_bound, t));
        break;
      }
      if (options.stop_when_settled && t >= next_check) {
        next_check = t + 0.5 * window_length;
        window.DropBefore(t - window_length);
        OperatingPoint at = problem.start;
        at.p.conservativeResize(at.p.size() + 1);
        at.p[at.p.size() - 1] = t;
        SteadyState s = ClassifySteadyState(model, at, window, options.steady_state);
        if (s.kind == SteadyStateKind::kEquilibrium || s.kind == SteadyStateKind::kPeriodic) {
          result.steady_state = std::move(s);
          if (!sampled_here && total_samples > 0) record_sample(t, x.data());
          finish(SimulationTermination::kSettled,
                 fmt::format("settled at t = {:.10g} ({})", t, ToString(result.steady_state.kind)));
          break;
        }
      }
    }
    dt = stepper->step_size();
  }
  if (!done) {
    result.termination = SimulationTermination::kReachedEnd;
    result.message = fmt::format("reached t = {}", t);
  }
  result.t_final = t;
  result.x_final = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  result.stats.rejected_steps = stepper->rejected;
  result.stats.rhs_evaluations = rhs.evaluations;
  result.stats.jacobian_evaluations = rhs.jacobians;
  const long long rows = static_cast<long long>(result.times.size());
  result.states =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          sample_states.data(), rows, n);
  result.inputs =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          sample_inputs.data(), rows, m);

  SteadyState& s = result.steady_state;
  s.time = t;
  switch (result.termination) {
    case SimulationTermination::kSettled:
      break;
    case SimulationTermination::kReachedEnd:
      if (options.classify) {
        window.DropBefore(t - window_length);
        OperatingPoint at = problem.start;
        at.p.conservativeResize(at.p.size() + 1);
        at.p[at.p.size() - 1] = t;
        s = ClassifySteadyState(model, at, window, options.steady_state);
      } else {
        s.message = "not classified";
      }
      break;
    case SimulationTermination::kStoppedByEvent:
      s.kind = SteadyStateKind::kStopped;
      s.message = result.message;
      break;
    case SimulationTermination::kDiverged:
      s.kind = SteadyStateKind::kDiverged;
      s.message = result.message;
      break;
    case SimulationTermination::kNonFinite:
      s.kind = SteadyStateKind::kNonFinite;
      s.message = result.message;
      break;
    case SimulationTermination::kStepSizeTooSmall:
    case SimulationTermination::kMaxSteps:
    case SimulationTermination::kMemoryLimit:
      s.kind = SteadyStateKind::kUndecided;
      s.message = result.message;
      break;
  }
  return result;
}

}  // namespace bifctl
