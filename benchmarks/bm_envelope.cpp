// Recovery-envelope throughput (scenario/envelope.hpp, docs/envelope.md): one cell = the eq. (29)
// certificate (minimal certified horizon) + one 15 s closed-loop run at 10 ms per controller,
// from a post-failure attitude of the paper quadrotor (data/airframes/quadrotor_paper.toml,
// rotor R4 lost), phi_PE = 40 deg. The cells cycle over the default 17 x 17 grid
// (phi0, theta0 in [-40, 40] deg, 5 deg steps). items_per_second = cells per second on one core
// (single thread); BM_EnvelopeCase/1 runs PD only, /3 PD, SMC and BSC. Machine-specific.
#include <benchmark/benchmark.h>

#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/scenario/envelope.hpp"

using namespace ftmr;

static void BM_EnvelopeCase(benchmark::State& st) {
  const Airframe airframe = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  EnvelopeOptions o;
  if (st.range(0) == 1) o.controllers = {VirtualControl::kPD};
  const EnvelopeReport layout = envelope_layout(airframe, o);
  long i = 0, cells = 0, certified = 0, recovered = 0;
  for (auto _ : st) {
    const EnvelopeCase cs = run_envelope_case(airframe, layout, i);
    benchmark::DoNotOptimize(cs);
    certified += cs.certificates[0].certified;
    recovered += cs.runs[0][0].recovered;
    i = (i + 7) % layout.total_cases;  // 7 and 289 are coprime: every cell, spread over the grid
    ++cells;
  }
  st.SetItemsProcessed(cells);
  st.counters["certified_share"] = cells ? static_cast<double>(certified) / cells : 0.0;
  st.counters["recovered_share_PD"] = cells ? static_cast<double>(recovered) / cells : 0.0;
}
BENCHMARK(BM_EnvelopeCase)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

// The certificate alone per cell (the pruned minimal-horizon search), for comparison with the
// closed-loop cost: rest states of the same grid.
static void BM_EnvelopeCertificateOnly(benchmark::State& st) {
  const Airframe airframe = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  const QuadFaultModelResult qm = quad_fault_model(airframe, 3);
  const EnvelopeOptions o;
  long i = 0, cells = 0;
  for (auto _ : st) {
    RollInitial in;
    in.phi = o.phi0_lo + static_cast<double>(i / 17) * o.step;
    const AsmpHorizon h = minimal_certified_horizon(qm.model, 0.0, in, o.phi_pe[0], 0.0, o.horizon_search);
    benchmark::DoNotOptimize(h);
    i = (i + 7) % 289;
    ++cells;
  }
  st.SetItemsProcessed(cells);
}
BENCHMARK(BM_EnvelopeCertificateOnly);
