#pragma once
/// \file
/// The learned A-scan descriptor (the paper's): every A-scan is turned into a back-projection
/// image (the dewowed trace, from the pulse's departure, back-projected at a nominal 0.1 m/ns onto
/// a 64 x 16 grid of depth x lateral offset, depth-gained and standardized), a small ResNet-style
/// CNN extracts features (with a depth-coordinate channel) and a NetVLAD layer aggregates them
/// into a 256 value unit descriptor (src/localize/netvlad_model.h). Trained with a triplet loss,
/// the hardest negatives in the batch and fresh noise on every positive, on simulated surveys of
/// every soil (`gprmap train netvlad`); weights in models/netvlad.pt
/// (models/netvlad.md). libtorch stays inside the implementation.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/core/radargram.h"
#include "gprmap/localize/ascan_descriptor.h"

namespace gprmap::localize {

/// models/netvlad.pt of the source tree, or $GPRMAP_MODELS_DIR/netvlad.pt when set.
std::filesystem::path defaultNetVladWeights();

/// The back-projection images of every trace of a line (64 x 16 floats each, row-major), and
/// their kind (method, gate and window). The window runs from the gate to the trace's end rounded
/// down to 0.1 ns, or for `window_ns` after the gate (another line's or the map's window; the
/// trace may end up to kWindowOverrun_ns before it). Throws FormatError naming `what` when the
/// window does not fit the trace.
struct AscanImages {
  std::vector<std::vector<float>> images;
  std::string kind;
};
AscanImages backProjectionImages(const Radargram& line, double time_zero_s, const std::string& what,
                                 std::optional<double> window_ns = std::nullopt);

class NetVladDescriptor {
 public:
  /// Loads the weights (empty: defaultNetVladWeights()); throws IoError or FormatError naming the
  /// file. `threads` for libtorch (0: all cores).
  explicit NetVladDescriptor(const std::filesystem::path& weights = {}, int threads = 1);
  ~NetVladDescriptor();
  NetVladDescriptor(NetVladDescriptor&&) noexcept;
  /// Descriptors of every trace of a line; kind "netvlad/2 ..." with the images' window and the
  /// weights file's checksum (descriptors of other weights are not comparable).
  AscanDescriptors describe(const Radargram& line, double time_zero_s, const std::string& what,
                            std::optional<double> window_ns = std::nullopt) const;
  AscanDescriptors describeImages(const AscanImages& images) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Triplets for training: anchors[i] is the image of a place on the first pass; its positive is
/// the same place on the second pass, kept as the raw trace (a one-trace radargram) so that every
/// draw gets fresh noise of RMS positive_noise[i] before it is imaged, as a query would;
/// positions (metres, any frame) keep neighbours from serving as negatives.
struct NetVladTrainingSet {
  std::vector<std::vector<float>> anchors;
  std::vector<Radargram> positives;
  std::vector<double> positive_noise;
  double time_zero_s = 0.0;  ///< the pulse's departure on the positives' time axis
  std::vector<Eigen::Vector3d> positions;
};

struct NetVladTrainingOptions {
  int steps = 600;
  int batch = 48;
  double learning_rate = 1e-3;
  double margin = 0.2;  ///< of the triplet loss, in cosine similarity
  /// Places closer than this are not negatives. Below the database's trace spacing (5 cm), so that
  /// the network learns to tell neighbouring traces apart, which recall@1 asks of it; above the
  /// distance of a positive (the second pass is at most 2.5 cm along and 1 cm across away).
  double negative_exclusion_m = 0.035;
  /// Each batch is made of runs of this many consecutive traces of one line, so that a place's
  /// neighbours are in its batch as negatives; 1 (the default) draws every triplet at random.
  /// Runs of 4 or 8 gave lower recall@1 in wet clay (models/netvlad.md).
  int run_length = 1;
  /// Every positive is imaged with its time zero moved by a fresh uniform draw within this many
  /// ns either way, so that the descriptor learns to ignore the time shifts between two passes
  /// over a place (antenna height, time-zero drift) that the correlation baseline absorbs in
  /// its lags.
  double max_time_shift_ns = 0.0;
  std::uint64_t seed = 1;
  int threads = 1;
  std::filesystem::path output;  ///< weights written here (atomically)
  void validate() const;         ///< throws ConfigError
};

struct NetVladTrainingReport {
  int steps = 0;
  double first_loss = 0.0, last_loss = 0.0;  ///< means over the first and last 20 steps
  double seconds = 0.0;
};

NetVladTrainingReport trainNetVlad(const NetVladTrainingSet& data,
                                   const NetVladTrainingOptions& options);

}  // namespace gprmap::localize
