#include "egads/demo/action_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

#include "egads/common/error.h"

namespace egads::demo {

namespace detail {
namespace {

// NaN -> 0, then clamp to [-1, 1], as EgoVehicle does with its actions.
double ClampAction(double a) { return std::isnan(a) ? 0.0 : std::clamp(a, -1.0, 1.0); }

// Distance covered in h seconds from speed v0 under acceleration a with the
// speed kept in [0, v_max]; *v_end receives the final speed.
double ClampedDistance(double v0, double a, double v_max, double h, double* v_end) {
  if (a > 0.0 && v0 + a * h > v_max) {
    const double t_full = std::max(0.0, (v_max - v0) / a);
    *v_end = v_max;
    return v0 * t_full + 0.5 * a * t_full * t_full + v_max * (h - t_full);
  }
  if (a < 0.0 && v0 + a * h < 0.0) {
    *v_end = 0.0;
    return v0 * v0 / (-2.0 * a);
  }
  *v_end = v0 + a * h;
  return v0 * h + 0.5 * a * h * h;
}

// Mean steer over one sub-step of length h while the actual steer ramps
// toward `command` at `rate`; advances *steer to the sub-step's end.
double RampSteer(double command, double rate, double h, double* steer) {
  const double diff = command - *steer;
  const double t_reach = std::abs(diff) / rate;
  if (t_reach <= h) {
    const double mean = ((*steer + command) / 2.0 * t_reach + command * (h - t_reach)) / h;
    *steer = command;
    return mean;
  }
  const double next = *steer + std::copysign(rate * h, diff);
  const double mean = 0.5 * (*steer + next);
  *steer = next;
  return mean;
}

}  // namespace

BicycleState StepBicycle(const BicycleState& state, const Eigen::Vector2d& action,
                         const EgoOptions& ego) {
  const double accel = ClampAction(action.x()) * ego.max_accel_mps2;
  const double command = ClampAction(action.y()) * ego.max_steer_rad;
  const double h = ego.dt_s / ego.substeps;
  BicycleState s = state;
  s.speed_mps = std::clamp(s.speed_mps, 0.0, ego.max_speed_mps);  // as Reset does
  for (int i = 0; i < ego.substeps; ++i) {
    const double steer_mean = RampSteer(command, ego.steer_rate_limit_radps, h, &s.steer_rad);
    double v_end = 0.0;
    const double dist = ClampedDistance(s.speed_mps, accel, ego.max_speed_mps, h, &v_end);
    s.speed_mps = v_end;
    const double kappa = std::tan(steer_mean) / ego.wheelbase_m;
    const double dyaw = kappa * dist;
    if (std::abs(dyaw) < 1e-12) {
      s.rear_m += dist * Eigen::Vector2d(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
    } else {
      s.rear_m.x() += (std::sin(s.yaw_rad + dyaw) - std::sin(s.yaw_rad)) / kappa;
      s.rear_m.y() += (std::cos(s.yaw_rad) - std::cos(s.yaw_rad + dyaw)) / kappa;
    }
    s.yaw_rad += dyaw;
  }
  return s;
}

}  // namespace detail

namespace {

using detail::BicycleState;

// Multiple-shooting state vector: rear x, rear y, yaw, speed, actual steer.
constexpr int kX = 0, kY = 1, kYaw = 2, kSpeed = 3, kSteer = 4, kStateDim = 5;
constexpr int kActionDim = 2;
constexpr int kMeasureDim = 4;  // box centre x, y, heading, speed
using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateJacobian = Eigen::Matrix<double, kStateDim, kStateDim, Eigen::RowMajor>;
using ActionJacobian = Eigen::Matrix<double, kStateDim, kActionDim, Eigen::RowMajor>;
using MeasurementJacobian = Eigen::Matrix<double, kMeasureDim, kStateDim, Eigen::RowMajor>;

// Defect weights (per metre, radian, m/s of mismatch) of the successive
// multiple-shooting solves: soft first, so that the states can leave a poor
// initial guess, then firm, so that the actions nearly reproduce them.
constexpr double kDefectWeights[] = {30.0, 300.0};
// Weight of CommandExcessCost (per m/s and per radian).
constexpr double kCommandExcessWeight = 1.0;
// Receding-horizon windows: steps optimized, steps kept, iteration cap.
constexpr int kHorizonSteps = 40;
constexpr int kCommitSteps = 10;
constexpr int kWindowIterations = 20;

double WrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

BicycleState ToBicycle(const StateVector& x) {
  return {
      .rear_m = {x[kX], x[kY]}, .yaw_rad = x[kYaw], .speed_mps = x[kSpeed], .steer_rad = x[kSteer]};
}

StateVector ToVector(const BicycleState& s) {
  StateVector x;
  x << s.rear_m.x(), s.rear_m.y(), s.yaw_rad, s.speed_mps, s.steer_rad;
  return x;
}

StateVector Step(const StateVector& x, const Eigen::Vector2d& u, const EgoOptions& ego) {
  return ToVector(detail::StepBicycle(ToBicycle(x), u, ego));
}

// ---------------------------------------------------------------------------
// Inputs

// The recording in the fit's frame: positions relative to states[0] (so that
// network coordinates of several km do not eat digits) and yaw unwrapped.
struct Track {
  std::vector<Eigen::Vector2d> center_m;
  std::vector<double> yaw_rad;
  std::vector<double> speed_mps;
  int steps() const { return static_cast<int>(center_m.size()) - 1; }
};

Track MakeTrack(const std::vector<VehicleState>& states) {
  Track track;
  const Eigen::Vector2d origin = states.front().center_m;
  double yaw = states.front().yaw_rad;
  for (size_t t = 0; t < states.size(); ++t) {
    if (t > 0) yaw += WrapAngle(states[t].yaw_rad - states[t - 1].yaw_rad);
    track.center_m.push_back(states[t].center_m - origin);
    track.yaw_rad.push_back(yaw);
    track.speed_mps.push_back(states[t].speed_mps);
  }
  return track;
}

void ValidateStates(const std::vector<VehicleState>& states) {
  if (states.size() < 2) {
    throw std::invalid_argument("FitActions: need at least 2 states (1 step), got " +
                                std::to_string(states.size()));
  }
  for (size_t t = 0; t < states.size(); ++t) {
    const VehicleState& s = states[t];
    if (!s.center_m.allFinite() || !std::isfinite(s.yaw_rad) || !std::isfinite(s.speed_mps)) {
      throw std::invalid_argument("FitActions: state " + std::to_string(t) +
                                  " has a non-finite center_m, yaw_rad or speed_mps");
    }
  }
}

void RequireNonNegative(const std::string& key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw ConfigError(key, FormatValue(v), "a finite number >= 0");
  }
}

// Everything a residual needs besides its parameters; outlives the solves.
struct FitContext {
  const Track& track;
  const EgoOptions& ego;
  const FitOptions& options;
};

// ---------------------------------------------------------------------------
// Model linearization

// One model step f(x, u) and, on request, its Jacobians. f commutes with
// translation, so its derivative by the rear position is exactly the
// identity on the position; the other inputs use central differences with
// fixed absolute steps. (Relative steps would be ~0 at zero steer, where
// (sin(yaw + dyaw) - sin(yaw)) / kappa loses most of its digits.) Across a
// clamp or the end of the steer ramp this gives the mean of the two
// one-sided slopes.
struct StepLinearization {
  StateVector next;
  StateJacobian d_state = StateJacobian::Zero();
  ActionJacobian d_action = ActionJacobian::Zero();
};

StateVector Displacement(StateVector x, const Eigen::Vector2d& u, const EgoOptions& ego) {
  x[kX] = x[kY] = 0.0;
  return Step(x, u, ego);
}

StepLinearization Linearize(const StateVector& x, const Eigen::Vector2d& u, const EgoOptions& ego,
                            bool with_jacobians) {
  StepLinearization lin;
  lin.next = Step(x, u, ego);
  if (!with_jacobians) return lin;
  lin.d_state(kX, kX) = lin.d_state(kY, kY) = 1.0;
  constexpr double kStateStep[kStateDim] = {0.0, 0.0, 1e-5, 1e-5, 1e-4};
  for (int i = kYaw; i < kStateDim; ++i) {
    StateVector lo = x, hi = x;
    lo[i] -= kStateStep[i];
    hi[i] += kStateStep[i];
    lin.d_state.col(i) =
        (Displacement(hi, u, ego) - Displacement(lo, u, ego)) / (2 * kStateStep[i]);
  }
  constexpr double kActionStep = 1e-4;
  for (int j = 0; j < kActionDim; ++j) {
    Eigen::Vector2d lo = u, hi = u;
    lo[j] -= kActionStep;
    hi[j] += kActionStep;
    lin.d_action.col(j) = (Displacement(x, hi, ego) - Displacement(x, lo, ego)) / (2 * kActionStep);
  }
  return lin;
}

// Weighted box centre, heading and speed errors of model state x against
// recorded state t, and their Jacobian by x.
void Measure(const FitContext& ctx, int t, const double* x, double* r, MeasurementJacobian* jac) {
  const double half_wheelbase = 0.5 * ctx.ego.wheelbase_m;
  const double c = std::cos(x[kYaw]), s = std::sin(x[kYaw]);
  const double wp = ctx.options.position_weight, wh = ctx.options.heading_weight;
  const double wv = ctx.options.speed_weight;
  r[0] = wp * (x[kX] + half_wheelbase * c - ctx.track.center_m[t].x());
  r[1] = wp * (x[kY] + half_wheelbase * s - ctx.track.center_m[t].y());
  r[2] = wh * WrapAngle(x[kYaw] - ctx.track.yaw_rad[t]);
  r[3] = wv * (x[kSpeed] - ctx.track.speed_mps[t]);
  if (!jac) return;
  jac->setZero();
  (*jac)(0, kX) = wp;
  (*jac)(0, kYaw) = -wp * half_wheelbase * s;
  (*jac)(1, kY) = wp;
  (*jac)(1, kYaw) = wp * half_wheelbase * c;
  (*jac)(2, kYaw) = wh;
  (*jac)(3, kSpeed) = wv;
}

// ---------------------------------------------------------------------------
// Residuals

// w · (x_{t+1} - f(x_t, u_t)), yaw difference wrapped.
class DefectCost : public ceres::SizedCostFunction<kStateDim, kStateDim, kActionDim, kStateDim> {
 public:
  DefectCost(const EgoOptions& ego, double weight) : ego_(ego), weight_(weight) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const Eigen::Map<const StateVector> x(params[0]), next(params[2]);
    const Eigen::Map<const Eigen::Vector2d> u(params[1]);
    const bool with_jacobians =
        jacobians != nullptr && (jacobians[0] || jacobians[1] || jacobians[2]);
    const StepLinearization lin = Linearize(x, u, ego_, with_jacobians);
    Eigen::Map<StateVector> r(residuals);
    r = weight_ * (next - lin.next);
    r[kYaw] = weight_ * WrapAngle(next[kYaw] - lin.next[kYaw]);
    if (!with_jacobians) return true;
    if (jacobians[0]) Eigen::Map<StateJacobian>{jacobians[0]} = -weight_ * lin.d_state;
    if (jacobians[1]) Eigen::Map<ActionJacobian>{jacobians[1]} = -weight_ * lin.d_action;
    if (jacobians[2]) Eigen::Map<StateJacobian>{jacobians[2]} = weight_ * StateJacobian::Identity();
    return true;
  }

 private:
  const EgoOptions& ego_;
  double weight_;
};

class MeasurementCost : public ceres::SizedCostFunction<kMeasureDim, kStateDim> {
 public:
  MeasurementCost(const FitContext& ctx, int t) : ctx_(ctx), t_(t) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    if (!jacobians || !jacobians[0]) {
      Measure(ctx_, t_, params[0], residuals, nullptr);
      return true;
    }
    MeasurementJacobian jac;
    Measure(ctx_, t_, params[0], residuals, &jac);
    Eigen::Map<MeasurementJacobian>{jacobians[0]} = jac;
    return true;
  }

 private:
  const FitContext& ctx_;
  int t_;
};

// w · (u_{t+1} - u_t).
class SmoothnessCost : public ceres::SizedCostFunction<kActionDim, kActionDim, kActionDim> {
 public:
  explicit SmoothnessCost(double weight) : weight_(weight) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    for (int k = 0; k < kActionDim; ++k) residuals[k] = weight_ * (params[1][k] - params[0][k]);
    if (jacobians) {
      using J = Eigen::Matrix<double, kActionDim, kActionDim, Eigen::RowMajor>;
      if (jacobians[0]) Eigen::Map<J>{jacobians[0]} = -weight_ * J::Identity();
      if (jacobians[1]) Eigen::Map<J>{jacobians[1]} = weight_ * J::Identity();
    }
    return true;
  }

 private:
  double weight_;
};

// w · (commanded - achieved) change of speed and end steer over a step. Zero
// while neither the speed clamp nor the steer rate limit binds, so it does
// not bias the motion; beyond them a command has no effect on the motion,
// and without this term one that drifted past the limit would get no
// gradient to come back.
class CommandExcessCost
    : public ceres::SizedCostFunction<kActionDim, kStateDim, kActionDim, kStateDim> {
 public:
  CommandExcessCost(const EgoOptions& ego, double weight)
      : accel_scale_(ego.max_accel_mps2 * ego.dt_s),
        steer_scale_(ego.max_steer_rad),
        weight_(weight) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double *x = params[0], *u = params[1], *next = params[2];
    residuals[0] = weight_ * (u[0] * accel_scale_ - (next[kSpeed] - x[kSpeed]));
    residuals[1] = weight_ * (u[1] * steer_scale_ - next[kSteer]);
    if (!jacobians) return true;
    using StateRows = Eigen::Matrix<double, kActionDim, kStateDim, Eigen::RowMajor>;
    using ActionRows = Eigen::Matrix<double, kActionDim, kActionDim, Eigen::RowMajor>;
    if (jacobians[0]) {
      Eigen::Map<StateRows> j(jacobians[0]);
      j.setZero();
      j(0, kSpeed) = weight_;
    }
    if (jacobians[1]) {
      Eigen::Map<ActionRows> j(jacobians[1]);
      j.setZero();
      j(0, 0) = weight_ * accel_scale_;
      j(1, 1) = weight_ * steer_scale_;
    }
    if (jacobians[2]) {
      Eigen::Map<StateRows> j(jacobians[2]);
      j.setZero();
      j(0, kSpeed) = -weight_;
      j(1, kSteer) = -weight_;
    }
    return true;
  }

 private:
  double accel_scale_, steer_scale_, weight_;
};

// Single shooting over a window: actions u_first .. u_first+length-1 driven
// from the fixed model state `start`, measured at every state they reach.
// The Jacobian follows from the per-step linearizations by the chain rule
// (forward sensitivities), so one evaluation costs `length` linearizations.
class WindowCost : public ceres::CostFunction {
 public:
  WindowCost(const FitContext& ctx, const StateVector& start, int first, int length)
      : ctx_(ctx), start_(start), first_(first), length_(length) {
    set_num_residuals(kMeasureDim * length);
    for (int i = 0; i < length; ++i) mutable_parameter_block_sizes()->push_back(kActionDim);
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    using Block = Eigen::Matrix<double, kMeasureDim, kActionDim>;
    using JacobianMap =
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kActionDim, Eigen::RowMajor>>;
    const bool with_jacobians = jacobians != nullptr;
    std::vector<ActionJacobian> sensitivity(length_);  // d state_j / d u_i for i <= j
    StateVector x = start_;
    for (int j = 0; j < length_; ++j) {
      const StepLinearization lin =
          Linearize(x, Eigen::Map<const Eigen::Vector2d>(params[j]), ctx_.ego, with_jacobians);
      x = lin.next;
      MeasurementJacobian m;
      Measure(ctx_, first_ + j + 1, x.data(), residuals + kMeasureDim * j,
              with_jacobians ? &m : nullptr);
      if (!with_jacobians) continue;
      for (int i = 0; i < j; ++i) sensitivity[i] = lin.d_state * sensitivity[i];
      sensitivity[j] = lin.d_action;
      for (int i = 0; i < length_; ++i) {
        if (!jacobians[i]) continue;
        JacobianMap(jacobians[i], num_residuals(), kActionDim)
            .block<kMeasureDim, kActionDim>(kMeasureDim * j, 0) =
            i <= j ? Block(m * sensitivity[i]) : Block::Zero();
      }
    }
    return true;
  }

 private:
  const FitContext& ctx_;
  StateVector start_;
  int first_, length_;
};

// ---------------------------------------------------------------------------
// Solves

// The model state at t = 0, as EgoVehicle::Reset(states[0]) makes it.
StateVector StartState(const FitContext& ctx) {
  const double yaw = ctx.track.yaw_rad[0];
  BicycleState s;
  s.rear_m = ctx.track.center_m[0] -
             0.5 * ctx.ego.wheelbase_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  s.yaw_rad = yaw;
  s.speed_mps = std::clamp(ctx.track.speed_mps[0], 0.0, ctx.ego.max_speed_mps);
  return ToVector(s);
}

// States straight from the recording, the steer from the rear axle's
// curvature; actions that would produce them if nothing lagged or clamped.
void InitialGuess(const FitContext& ctx, std::vector<StateVector>* x,
                  std::vector<Eigen::Vector2d>* u) {
  const EgoOptions& ego = ctx.ego;
  const Track& track = ctx.track;
  const int n = track.steps();
  x->assign(n + 1, StateVector::Zero());
  u->assign(n, Eigen::Vector2d::Zero());
  (*x)[0] = StartState(ctx);
  double steer = 0.0;
  for (int t = 1; t <= n; ++t) {
    const double yaw = track.yaw_rad[t];
    const Eigen::Vector2d rear =
        track.center_m[t] - 0.5 * ego.wheelbase_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    const double dist = (rear - (*x)[t - 1].head<2>()).norm();
    if (dist > 1e-3) {  // keep the last steer while (nearly) standing
      const double kappa = (yaw - (*x)[t - 1][kYaw]) / dist;
      steer = std::clamp(std::atan(ego.wheelbase_m * kappa), -ego.max_steer_rad, ego.max_steer_rad);
    }
    const double speed = std::clamp(track.speed_mps[t], 0.0, ego.max_speed_mps);
    (*x)[t] << rear.x(), rear.y(), yaw, speed, steer;
    const double accel = (track.speed_mps[t] - track.speed_mps[t - 1]) / ego.dt_s;
    (*u)[t - 1] = {std::clamp(accel / ego.max_accel_mps2, -1.0, 1.0),
                   std::clamp(steer / ego.max_steer_rad, -1.0, 1.0)};
  }
}

ceres::Solver::Options SolverOptions(const FitOptions& options, int max_iterations,
                                     double function_tolerance,
                                     ceres::LinearSolverType linear_solver) {
  ceres::Solver::Options so;
  so.linear_solver_type = linear_solver;
  if (linear_solver == ceres::SPARSE_NORMAL_CHOLESKY) {
    so.sparse_linear_algebra_library_type =
        ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ? ceres::SUITE_SPARSE
                                                                              : ceres::EIGEN_SPARSE;
  }
  so.num_threads = 1;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = function_tolerance;
  so.parameter_tolerance = 1e-8;
  so.gradient_tolerance = 1e-10;
  // With bounds, Ceres follows each step with a projected line search that
  // evaluates the Jacobian again, doubling the cost. Without it every step
  // is still clamped to the bounds.
  so.max_num_line_search_step_size_iterations = 0;
  so.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.minimizer_progress_to_stdout = options.verbose;
  return so;
}

// The normal equations of the multiple-shooting problem are banded.
ceres::LinearSolverType SparseSolver() {
  const bool sparse = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE);
  return sparse ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
}

void BoundActions(ceres::Problem* problem, double* u) {
  for (int k = 0; k < kActionDim; ++k) {
    problem->SetParameterLowerBound(u, k, -1.0);
    problem->SetParameterUpperBound(u, k, 1.0);
  }
}

// One multiple-shooting solve over states x (x[0] held) and actions u, in place.
ceres::Solver::Summary SolveMultipleShooting(const FitContext& ctx, double defect_weight,
                                             std::vector<StateVector>* x,
                                             std::vector<Eigen::Vector2d>* u) {
  const int n = ctx.track.steps();
  const double smoothness = ctx.options.smoothness_weight;
  ceres::Problem problem;
  for (int t = 0; t <= n; ++t) {
    double* xt = (*x)[t].data();
    problem.AddParameterBlock(xt, kStateDim);
    if (t == 0) {
      problem.SetParameterBlockConstant(xt);
      continue;
    }
    problem.SetParameterLowerBound(xt, kSpeed, 0.0);
    problem.SetParameterUpperBound(xt, kSpeed, ctx.ego.max_speed_mps);
    problem.SetParameterLowerBound(xt, kSteer, -ctx.ego.max_steer_rad);
    problem.SetParameterUpperBound(xt, kSteer, ctx.ego.max_steer_rad);
    problem.AddResidualBlock(new MeasurementCost(ctx, t), nullptr, xt);
  }
  for (int t = 0; t < n; ++t) {
    double *xt = (*x)[t].data(), *ut = (*u)[t].data(), *next = (*x)[t + 1].data();
    problem.AddParameterBlock(ut, kActionDim);
    BoundActions(&problem, ut);
    problem.AddResidualBlock(new DefectCost(ctx.ego, defect_weight), nullptr, xt, ut, next);
    problem.AddResidualBlock(new CommandExcessCost(ctx.ego, kCommandExcessWeight), nullptr, xt, ut,
                             next);
    if (t > 0 && smoothness > 0.0) {
      problem.AddResidualBlock(new SmoothnessCost(smoothness), nullptr, (*u)[t - 1].data(), ut);
    }
  }
  ceres::Solver::Summary summary;
  // Loose: near the optimum LM creeps along the kinks of the clamps, and the
  // receding-horizon pass refines the result anyway.
  ceres::Solve(SolverOptions(ctx.options, ctx.options.max_iterations, 1e-5, SparseSolver()),
               &problem, &summary);
  if (ctx.options.verbose) std::cout << summary.BriefReport() << "\n";
  return summary;
}

// Single-shooting solve of the actions u[k, k+length) from model state x.
ceres::Solver::Summary SolveWindow(const FitContext& ctx, const StateVector& x, int k, int length,
                                   std::vector<Eigen::Vector2d>* u) {
  const double smoothness = ctx.options.smoothness_weight;
  ceres::Problem problem;
  std::vector<double*> blocks;
  for (int i = 0; i < length; ++i) {
    blocks.push_back((*u)[k + i].data());
    problem.AddParameterBlock(blocks.back(), kActionDim);
    BoundActions(&problem, blocks.back());
  }
  problem.AddResidualBlock(new WindowCost(ctx, x, k, length), nullptr, blocks);
  Eigen::Vector2d before = k > 0 ? (*u)[k - 1] : Eigen::Vector2d::Zero();  // already kept
  if (smoothness > 0.0) {
    if (k > 0) {
      problem.AddParameterBlock(before.data(), kActionDim);
      problem.SetParameterBlockConstant(before.data());
      problem.AddResidualBlock(new SmoothnessCost(smoothness), nullptr, before.data(), blocks[0]);
    }
    for (int i = 1; i < length; ++i) {
      problem.AddResidualBlock(new SmoothnessCost(smoothness), nullptr, blocks[i - 1], blocks[i]);
    }
  }
  ceres::Solver::Options so = SolverOptions(
      ctx.options, std::min(kWindowIterations, ctx.options.max_iterations), 1e-7, ceres::DENSE_QR);
  so.logging_type = ceres::SILENT;  // verbose output covers the multiple-shooting solves
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return summary;
}

int IterationCount(const ceres::Solver::Summary& s) {
  return s.num_successful_steps + s.num_unsuccessful_steps;
}

// Receding horizon: re-fits the actions window by window from the state the
// kept actions actually reach, so that the small dynamics defects the
// multiple-shooting solution still has cannot add up along the replay (and a
// recording the model cannot follow, e.g. braking harder than max_accel,
// is caught up with after the fact instead of leaving an offset).
int RecedingHorizon(const FitContext& ctx, std::vector<Eigen::Vector2d>* u) {
  const int n = ctx.track.steps();
  StateVector x = StartState(ctx);
  int iterations = 0;
  for (int k = 0; k < n; k += kCommitSteps) {
    iterations += IterationCount(SolveWindow(ctx, x, k, std::min(kHorizonSteps, n - k), u));
    for (int i = k; i < std::min(k + kCommitSteps, n); ++i) x = Step(x, (*u)[i], ctx.ego);
  }
  return iterations;
}

// The fit's objective (without defects) for actions u replayed from the start.
double ReplayCost(const FitContext& ctx, const std::vector<Eigen::Vector2d>& u) {
  StateVector x = StartState(ctx);
  double cost = 0.0;
  for (size_t t = 0; t < u.size(); ++t) {
    x = Step(x, u[t], ctx.ego);
    double r[kMeasureDim];
    Measure(ctx, static_cast<int>(t) + 1, x.data(), r, nullptr);
    cost += Eigen::Map<Eigen::Vector4d>(r).squaredNorm();
    if (t > 0) cost += std::pow(ctx.options.smoothness_weight, 2) * (u[t] - u[t - 1]).squaredNorm();
  }
  return cost;
}

// Errors of the replay against the recording.
void Score(const std::vector<VehicleState>& states, ActionFit* fit) {
  const size_t m = states.size();
  double sum_p = 0, sum_h = 0, sum_v = 0;
  fit->position_error_m.resize(m);
  fit->max_position_m = 0.0;
  for (size_t t = 0; t < m; ++t) {
    const VehicleState& f = fit->fitted[t];
    const double dp = (f.center_m - states[t].center_m).norm();
    const double dh = WrapAngle(f.yaw_rad - states[t].yaw_rad);
    const double dv = f.speed_mps - states[t].speed_mps;
    fit->position_error_m[t] = dp;
    fit->max_position_m = std::max(fit->max_position_m, dp);
    sum_p += dp * dp;
    sum_h += dh * dh;
    sum_v += dv * dv;
  }
  fit->rms_position_m = std::sqrt(sum_p / m);
  fit->rms_heading_rad = std::sqrt(sum_h / m);
  fit->rms_speed_mps = std::sqrt(sum_v / m);
}

}  // namespace

void FitOptions::Validate() const {
  if (!(position_weight > 0.0) || !std::isfinite(position_weight)) {
    throw ConfigError("fit.position_weight", FormatValue(position_weight), "a finite number > 0");
  }
  RequireNonNegative("fit.heading_weight", heading_weight);
  RequireNonNegative("fit.speed_weight", speed_weight);
  RequireNonNegative("fit.smoothness_weight", smoothness_weight);
  if (max_iterations < 1) {
    throw ConfigError("fit.max_iterations", std::to_string(max_iterations), "an integer >= 1");
  }
}

std::vector<VehicleState> ReplayActions(const VehicleState& start,
                                        const std::vector<Eigen::Vector2d>& actions,
                                        const EgoOptions& ego) {
  EgoVehicle car(ego);
  car.Reset(start);
  std::vector<VehicleState> out;
  out.reserve(actions.size() + 1);
  out.push_back(car.State());
  for (const Eigen::Vector2d& a : actions) {
    car.Step(a.x(), a.y());
    out.push_back(car.State());
  }
  return out;
}

ActionFit FitActions(const std::vector<VehicleState>& states, const EgoOptions& ego,
                     const FitOptions& options) {
  ego.Validate();
  options.Validate();
  ValidateStates(states);
  const Track track = MakeTrack(states);
  const FitContext ctx{track, ego, options};

  ActionFit fit;
  std::vector<StateVector> x;
  std::vector<Eigen::Vector2d> u;
  InitialGuess(ctx, &x, &u);
  fit.converged = true;
  for (double weight : kDefectWeights) {
    const ceres::Solver::Summary summary = SolveMultipleShooting(ctx, weight, &x, &u);
    fit.iterations += IterationCount(summary);
    fit.converged = fit.converged && summary.termination_type == ceres::CONVERGENCE;
  }

  // The windows only ever start from states the model really reaches; keep
  // their result unless, exceptionally, the plain replay scores better.
  std::vector<Eigen::Vector2d> refined = u;
  fit.iterations += RecedingHorizon(ctx, &refined);
  if (ReplayCost(ctx, refined) <= ReplayCost(ctx, u)) u = refined;

  fit.actions = u;
  fit.fitted = ReplayActions(states.front(), u, ego);
  Score(states, &fit);
  return fit;
}

}  // namespace egads::demo
