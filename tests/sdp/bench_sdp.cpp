// In-process timings of the SDP solver on LMIs of the size synthesis writes (Google Benchmark;
// not a test).  Run:  build/tests/sdp/bench_sdp  (tools/benchmarks/sdp.py records the results).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "trailercert/sdp.hpp"

namespace {

using trailercert::sdp::BlockKind;
using trailercert::sdp::Problem;

// Common quadratic Lyapunov function with decay rate ε over `vertices` random matrices
// Aᵢ = A₀ + Δᵢ (A₀ stable):  maximize t  s.t.  AᵢᵀP + PAᵢ + 2εP ⪯ −tI,  I ⪯ P ⪯ 100 I
// (the form of ../shared/data/lmi/tdt-backward-box-1024).  Variables: the upper triangle of P
// (n(n+1)/2) and t.  Blocks: one n×n per vertex and two for the bounds on P.
Problem lyapunov_lmi(int n, int vertices, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    A0(i, i) = -1.0 - 0.1 * i;
    if (i + 1 < n) A0(i, i + 1) = 0.5;
  }
  Problem p;
  const int np = n * (n + 1) / 2;
  p.num_variables = np + 1;
  p.c = Eigen::VectorXd::Zero(p.num_variables);
  p.c[np] = -1.0;  // minimize −t
  const double eps = 0.05;
  auto var = [&](int r, int c) {  // P(r, c), r ≤ c → variable number (1-based)
    return 1 + c * (c + 1) / 2 + r;
  };
  for (int k = 0; k < vertices; ++k) {
    Eigen::MatrixXd A = A0;
    for (int i = 0; i < n * n; ++i) A.data()[i] += 0.15 * normal(rng);
    p.blocks.push_back({BlockKind::psd, n});
    // −(AᵀP + PA + 2εP) − tI ⪰ 0 is linear in (P, t): Σ Pₐᵦ Eₐᵦ-terms, and −t I.
    for (int c = 0; c < n; ++c)
      for (int r = 0; r <= c; ++r) {
        Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, n);
        E(r, c) = E(c, r) = 1.0;
        const Eigen::MatrixXd F = -(A.transpose() * E + E * A + 2 * eps * E);
        for (int j = 0; j < n; ++j)
          for (int i = 0; i <= j; ++i)
            if (F(i, j) != 0.0) p.add(var(r, c), k, i, j, F(i, j));
      }
    for (int i = 0; i < n; ++i) p.add(np + 1, k, i, i, -1.0);
  }
  // F₀ first, as lmi::Program::compile writes a block.
  const int last = vertices;
  p.blocks.push_back({BlockKind::psd, n});
  for (int i = 0; i < n; ++i) p.add(0, last, i, i, 1.0);  // P − I ⪰ 0
  for (int c = 0; c < n; ++c)
    for (int r = 0; r <= c; ++r) p.add(var(r, c), last, r, c, 1.0);
  p.blocks.push_back({BlockKind::psd, n});
  for (int i = 0; i < n; ++i) p.add(0, last + 1, i, i, -100.0);  // 100 I − P ⪰ 0
  for (int c = 0; c < n; ++c)
    for (int r = 0; r <= c; ++r) p.add(var(r, c), last + 1, r, c, -1.0);
  return p;
}

void BM_LyapunovLmi(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int vertices = static_cast<int>(state.range(1));
  const Problem p = lyapunov_lmi(n, vertices, 42);
  trailercert::sdp::Result r;
  for (auto _ : state) {
    r = trailercert::sdp::solve(p);
    benchmark::DoNotOptimize(r.info.primal_objective);
  }
  state.counters["variables"] = p.num_variables;
  state.counters["blocks"] = static_cast<double>(p.blocks.size());
  state.counters["iterations"] = r.info.iterations;
  state.counters["solved"] = r.info.status == trailercert::sdp::Status::solved ? 1 : 0;
}
// 64 blocks (62 vertices and the two bounds on P) of 8×8 with 37 free variables: the size the
// issue sets a 1 ms target for; smaller variants beside it.
BENCHMARK(BM_LyapunovLmi)->Args({8, 62})->Args({4, 62})->Args({6, 30})->Unit(benchmark::kMillisecond);

void BM_TdtBackwardBox1024(benchmark::State& state) {
  const std::string path = std::string(TRAILERCERT_LMI_DIR) + "/tdt-backward-box-1024.dat-s";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("tdt-backward-box-1024.dat-s not found");
    return;
  }
  const Problem p = trailercert::sdp::read_sdpa(path);
  trailercert::sdp::Result r;
  for (auto _ : state) {
    r = trailercert::sdp::solve(p);
    benchmark::DoNotOptimize(r.info.primal_objective);
  }
  state.counters["iterations"] = r.info.iterations;
  state.counters["solved"] = r.info.status == trailercert::sdp::Status::solved ? 1 : 0;
}
BENCHMARK(BM_TdtBackwardBox1024)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
