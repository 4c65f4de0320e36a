#include "gprmap/nn/threads.h"

#include <torch/torch.h>

#include <mutex>
#include <thread>

namespace gprmap::nn {

int setThreads(int threads) {
  static std::once_flag inter_op_once;
  std::call_once(inter_op_once, [] { torch::set_num_interop_threads(1); });
  const int count =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(count);
  return count;
}

}  // namespace gprmap::nn
