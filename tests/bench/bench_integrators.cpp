// Which ARKODE method for the plant's state sets (issue: nonlinear AMB simulator, "measure and choose the
// method per state set"). The electrical state sets (the four magnet fluxes with the eddy-current branch
// and the full network) of the self-sensing AMB, rotor held, 100 ms of fixed PWM (duties 0.55, 0.5, 0.45,
// 0.5), integrated between the known edges with one fixed step per interval and restarted at each edge:
// - Method/0: explicit ERKStep, Bogacki–Shampine 3(2) (the simulator's choice);
// - Method/1: implicit ARKStep, ESDIRK ARK324L2SA (order 3, stiffly accurate), dense Newton, DQ Jacobian.
// Counter flux_error: max relative deviation of the final fluxes from an adaptive run at rtol 1e-12.
// Counter rhs: right-hand-side evaluations. With the eddy currents a resistor (algebraic), the fastest
// eigenvalue is R/L ≈ 1/(6.6 ms): h·λ ≈ 0.004 at 25 µs, so nothing here is stiff.
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <benchmark/benchmark.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "amb/magnetic_plant.hpp"
#include "amb/pwm_period.hpp"
#include "amb/system_parameters.hpp"

using namespace ambstudio::amb;

namespace {

enum class Method { Explicit = 0, Implicit = 1, Reference = 2 };

struct Problem {
  const MagneticPlant* plant;
  PlantContext context;
  Eigen::Vector4d voltage;
  long rhs = 0;
};

int electrical_rhs(double, N_Vector y, N_Vector ydot, void* user) {
  auto* problem = static_cast<Problem*>(user);
  ++problem->rhs;
  const Eigen::Map<const PlantState> state(NV_DATA_S(y));
  PlantState d = problem->plant->derivative(problem->context, state, problem->voltage, Eigen::Vector2d::Zero());
  d.tail<4>().setZero();  // rotor held
  Eigen::Map<PlantState>(NV_DATA_S(ydot)) = d;
  return 0;
}

// Integrates 3000 PWM periods; returns the final state and counts the right-hand sides.
PlantState integrate(Method method, long& rhs) {
  const SystemParameters p = load_system("self_sensing", {{"eddy_currents", "true"}, {"gravity", "false"}});
  const MagneticPlant plant(p);
  const PlantState start = plant.state_with_currents(10e-6, -20e-6, Eigen::Vector4d::Constant(p.bias_current));
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(kPlantStates, ctx);
  std::copy(start.data(), start.data() + kPlantStates, NV_DATA_S(y));
  Problem problem{&plant, plant.make_context(), Eigen::Vector4d::Constant(-p.supply_voltage)};
  const bool implicit = method == Method::Implicit;
  void* mem = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  if (implicit) {
    mem = ARKStepCreate(nullptr, electrical_rhs, 0.0, y, ctx);
    ARKStepSetUserData(mem, &problem);
    ARKStepSetTableNum(mem, ARKODE_ARK324L2SA_DIRK_4_2_3, ARKODE_ERK_NONE);
    ARKStepSStolerances(mem, 1e-7, 1e-14);
    jacobian = SUNDenseMatrix(kPlantStates, kPlantStates, ctx);
    linear_solver = SUNLinSol_Dense(y, jacobian, ctx);
    ARKStepSetLinearSolver(mem, linear_solver, jacobian);
    ARKStepSetMaxNumSteps(mem, 1000000);
  } else {
    mem = ERKStepCreate(electrical_rhs, 0.0, y, ctx);
    ERKStepSetUserData(mem, &problem);
    ERKStepSetTableNum(mem, ARKODE_BOGACKI_SHAMPINE_4_2_3);
    ERKStepSStolerances(mem, method == Method::Reference ? 1e-12 : 1e-7, 1e-14);
    ERKStepSetMaxNumSteps(mem, 1000000);
  }
  const double T = 1.0 / p.switching_frequency;
  const Eigen::Vector4d duty(0.55, 0.5, 0.45, 0.5);
  double t = 0;
  for (int k = 0; k < 3000; ++k) {
    const PwmPeriod pwm = PwmPeriod::centre_aligned(k * T, T, p.supply_voltage, duty, Eigen::Vector4d::Zero());
    const auto edges = pwm.sorted_edges();
    std::vector<double> stops(edges.begin(), edges.end());
    stops.push_back((k + 1) * T);
    for (const double stop : stops) {
      if (stop - t < 1e-15) continue;
      problem.voltage = pwm.voltage(0.5 * (t + stop));
      if (implicit) {
        ARKStepReset(mem, t, y), ARKStepSetStopTime(mem, stop), ARKStepSetFixedStep(mem, stop - t);
      } else {
        ERKStepReset(mem, t, y), ERKStepSetStopTime(mem, stop);
        if (method == Method::Explicit) ERKStepSetFixedStep(mem, stop - t);
        else ERKStepSetInitStep(mem, stop - t);
      }
      while (t < stop - 1e-15) {
        double reached = t;
        const int flag = implicit ? ARKStepEvolve(mem, stop, y, &reached, ARK_ONE_STEP)
                                  : ERKStepEvolve(mem, stop, y, &reached, ARK_ONE_STEP);
        if (flag < 0) throw std::runtime_error("ARKODE failed with flag " + std::to_string(flag));
        t = reached;
      }
      t = stop;
    }
  }
  const PlantState end = Eigen::Map<const PlantState>(NV_DATA_S(y));
  if (implicit) ARKStepFree(&mem);
  else ERKStepFree(&mem);
  if (linear_solver) SUNLinSolFree(linear_solver);
  if (jacobian) SUNMatDestroy(jacobian);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  rhs = problem.rhs;
  return end;
}

void Method(benchmark::State& state) {
  const auto method = static_cast<enum Method>(state.range(0));
  long reference_rhs = 0, rhs = 0;
  const PlantState reference = integrate(Method::Reference, reference_rhs);
  PlantState end = PlantState::Zero();
  for (auto _ : state) end = integrate(method, rhs);
  state.counters["rhs"] = double(rhs);
  state.counters["flux_error"] =
      (end.head<4>() - reference.head<4>()).cwiseAbs().maxCoeff() / reference.head<4>().cwiseAbs().maxCoeff();
}
BENCHMARK(Method)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
