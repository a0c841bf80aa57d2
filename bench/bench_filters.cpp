// One cooperative filter update (eq. (42) Kalman, eq. (12)-(15) H-infinity) for groups of
// N = 3, 10, 100 agents on a circle: predict + measurement update per iteration.
#include <benchmark/benchmark.h>

#include "swarm/core/formation.hpp"
#include "swarm/core/hinf.hpp"
#include "swarm/core/kalman.hpp"
#include "swarm/core/random.hpp"

namespace {
using swarm::core::Model2;

struct Fixture {
  explicit Fixture(int n) : rng(42) {
    Model2::Points r = swarm::core::regular_polygon(n, 0.5);
    geo = swarm::core::group_geometry<2>(r);
    y = swarm::VecX(n);
    for (int i = 0; i < n; ++i) y(i) = rng.normal(1.0, 0.1);
    w = swarm::VecX::Constant(n, 0.01);
  }
  swarm::Rng rng;
  swarm::core::GroupGeometry<2> geo;
  swarm::VecX y, w;
  Model2::HessianVec hv = Model2::HessianVec::Zero();
  Model2::Cov a = Model2::Cov::Identity();
  Model2::State h = Model2::State::Zero();
  Model2::Cov v = 0.001 * Model2::Cov::Identity();
};

// One iteration = one predict + one measurement update of `f`.
template <typename Filter>
void run_updates(benchmark::State& state, Filter& f, const Fixture& fx) {
  for (auto _ : state) {
    f.predict(fx.a, fx.h, fx.v);
    auto st = f.update(fx.y, fx.geo.c, fx.geo.d, fx.hv, fx.w);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(f.state().data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_KalmanUpdate(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)));
  swarm::core::CooperativeKalman<2> kf(Model2::State::Zero(), Model2::Cov::Identity());
  run_updates(state, kf, fx);
}

void BM_HinfUpdate(benchmark::State& state) {
  Fixture fx(static_cast<int>(state.range(0)));
  swarm::core::CooperativeHinf<2> hf(Model2::State::Zero(), 0.01 * Model2::Cov::Identity(), 3.0,
                                     Model2::Cov::Identity());
  run_updates(state, hf, fx);
}

}  // namespace

BENCHMARK(BM_KalmanUpdate)->Arg(3)->Arg(10)->Arg(100);
BENCHMARK(BM_HinfUpdate)->Arg(3)->Arg(10)->Arg(100);
BENCHMARK_MAIN();
