#include "gprmap/sim/simulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/version.h"

namespace gprmap::sim {

void SimulationOptions::validate() const {
  options::requireInRange("SimulationOptions", "threads", threads, 0, 1024);
}

SimulationResult simulate(const FdtdModel& model, const SimulationOptions& options,
                          Progress* progress) {
  options.validate();
  const int traces = model.traces();
  int threads = options.threads > 0
                    ? options.threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, traces);

  SimulationResult result;
  result.records.resize(static_cast<std::size_t>(traces));
  result.threads_used = threads;
  result.cell_updates = static_cast<double>(traces) * model.iterations() * model.nx() * model.ny();

  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> next{0};
  CancellationToken stop;  // set when any worker fails, so the others stop early
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<std::size_t> solver_bytes{0};

  auto worker = [&]() {
    try {
      FdtdSolver solver(model);
      solver_bytes += solver.bytes();
      for (int t = next++; t < traces; t = next++) {
        result.records[static_cast<std::size_t>(t)] = solver.run(t, &stop, progress);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop.cancel();
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);

  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.grid_bytes = model.sharedBytes() + solver_bytes.load();
  return result;
}

io::GprMaxOutput toGprMaxOutput(const FdtdModel& model, const SimulationResult& result) {
  const ModelSpec& spec = model.spec();
  const int traces = model.traces();
  io::GprMaxOutput out;
  out.writer = fmt::format("gprmap {}", versionString());
  out.title = spec.title;
  out.iterations = model.iterations();
  out.traces = traces;
  out.merged = traces > 1;
  out.dt_s = model.dt_s();
  out.dx_dy_dz_m = std::array<double, 3>{model.dx(), model.dy(), model.dz()};
  out.nx_ny_nz = std::array<std::int64_t, 3>{model.nx(), model.ny(), 1};
  out.srcsteps = {model.sourceStep().i, model.sourceStep().j, 0};
  out.rxsteps = {model.receiverStep().i, model.receiverStep().j, 0};
  auto position = [&](GridPoint p) {
    return Eigen::Vector3d(p.i * model.dx(), p.j * model.dy(), 0.0);
  };

  for (std::size_t s = 0; s < spec.sources.size(); ++s) {
    io::GprMaxSource src;
    src.type = "HertzianDipole";
    src.position_m = position(model.sourceNode(s, 0));
    for (int t = 0; t < traces; ++t) src.positions_m.push_back(position(model.sourceNode(s, t)));
    out.srcs.push_back(std::move(src));
  }
  const auto iters = static_cast<std::size_t>(model.iterations());
  for (std::size_t r = 0; r < spec.receivers.size(); ++r) {
    io::GprMaxReceiver rx;
    const GridPoint base = model.receiverNode(r, 0);
    rx.name = spec.receivers[r].id.empty() ? fmt::format("Rx({},{},0)", base.i, base.j)
                                           : spec.receivers[r].id;
    rx.position_m = position(base);
    for (int t = 0; t < traces; ++t) rx.positions_m.push_back(position(model.receiverNode(r, t)));
    std::vector<std::string> outputs = spec.receivers[r].outputs;
    if (outputs.empty()) outputs = {"Ez", "Hx", "Hy"};
    for (const std::string& comp : outputs) {
      std::vector<float> values(iters * static_cast<std::size_t>(traces),
                                0.0f);  // Ex, Ey, Hz: 0 in TMz
      for (int t = 0; t < traces; ++t) {
        const ReceiverRecord& rec = result.records[static_cast<std::size_t>(t)][r];
        const std::vector<float>* src = comp == "Ez"   ? &rec.ez
                                        : comp == "Hx" ? &rec.hx
                                        : comp == "Hy" ? &rec.hy
                                                       : nullptr;
        if (!src) continue;
        for (std::size_t n = 0; n < iters; ++n) values[n * traces + t] = (*src)[n];
      }
      rx.components.emplace(comp, std::move(values));
    }
    out.rxs.push_back(std::move(rx));
  }
  return out;
}

}  // namespace gprmap::sim
