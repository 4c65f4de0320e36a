#pragma once
/// \file
/// An approximate nearest-neighbour index over descriptor vectors by inner product (cosine for
/// unit vectors), on FAISS: an inverted file (IVF-Flat) whose k-means lists are built once over a
/// tile's records; a query scans only the `nprobe` lists nearest to it. Below `exact_below`
/// vectors the index is a flat exact scan (the lists would cost more than they save). FAISS stays
/// inside the implementation.

#include <cstddef>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace gprmap::localize {

struct DescriptorIndexOptions {
  std::size_t exact_below = 2048;  ///< fewer vectors than this: exact flat scan
  int lists = 0;                   ///< k-means lists; 0 = sqrt(n) rounded
  int nprobe = 8;                  ///< lists scanned per query
  int seed = 1;                    ///< of the k-means initialization
  void validate() const;           ///< throws ConfigError
  bool operator==(const DescriptorIndexOptions& o) const {
    return exact_below == o.exact_below && lists == o.lists && nprobe == o.nprobe && seed == o.seed;
  }
};

class DescriptorIndex {
 public:
  /// Indexes `vectors` (all of `dim` values; copied). Throws ConfigError for an empty set or a
  /// vector of another length.
  DescriptorIndex(const std::vector<const std::vector<float>*>& vectors, std::size_t dim,
                  const DescriptorIndexOptions& options = {});
  ~DescriptorIndex();
  DescriptorIndex(DescriptorIndex&&) noexcept;
  DescriptorIndex& operator=(DescriptorIndex&&) noexcept;

  /// The `k` vectors of largest inner product with `query` among those `accept` takes (by their
  /// position in the constructor's list; empty: all), best first, as (inner product, position).
  /// Fewer when fewer are accepted within the scanned lists.
  std::vector<std::pair<float, std::size_t>> search(
      const std::vector<float>& query, std::size_t k,
      const std::function<bool(std::size_t)>& accept = {}) const;

  std::size_t size() const;
  std::size_t dim() const;
  bool exact() const;  ///< a flat scan (below exact_below vectors)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gprmap::localize
