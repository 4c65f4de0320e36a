#include "gprmap/localize/descriptor_index.h"

#include <faiss/IndexFlat.h>
#include <faiss/IndexIVFFlat.h>
#include <faiss/impl/IDSelector.h>
#include <fmt/format.h>

#include <cmath>

#include "gprmap/core/error.h"

namespace gprmap::localize {
namespace {

/// FAISS's filter calling the caller's predicate on a vector's position.
struct AcceptSelector : faiss::IDSelector {
  const std::function<bool(std::size_t)>* accept = nullptr;
  bool is_member(faiss::Index::idx_t id) const override {
    return (*accept)(static_cast<std::size_t>(id));
  }
};

}  // namespace

void DescriptorIndexOptions::validate() const {
  if (lists < 0)
    throw ConfigError(fmt::format("descriptor index: lists must be >= 0, got {}", lists));
  if (nprobe < 1)
    throw ConfigError(fmt::format("descriptor index: nprobe must be >= 1, got {}", nprobe));
}

struct DescriptorIndex::Impl {
  std::size_t dim = 0;
  std::unique_ptr<faiss::IndexFlatIP> flat;  // the exact index, or the IVF's coarse quantizer
  std::unique_ptr<faiss::IndexIVFFlat> ivf;
  int nprobe = 8;
};

DescriptorIndex::DescriptorIndex(const std::vector<const std::vector<float>*>& vectors,
                                 std::size_t dim, const DescriptorIndexOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  if (vectors.empty() || dim == 0) throw ConfigError("descriptor index: no vectors to index");
  std::vector<float> data;
  data.reserve(vectors.size() * dim);
  for (const std::vector<float>* v : vectors) {
    if (v->size() != dim) {
      throw ConfigError(fmt::format("descriptor index: a vector of {} values among vectors of {}",
                                    v->size(), dim));
    }
    data.insert(data.end(), v->begin(), v->end());
  }
  impl_->dim = dim;
  const auto n = static_cast<faiss::Index::idx_t>(vectors.size());
  impl_->flat = std::make_unique<faiss::IndexFlatIP>(static_cast<faiss::Index::idx_t>(dim));
  if (vectors.size() < options.exact_below) {
    impl_->flat->add(n, data.data());
    return;
  }
  // k-means wants at least 39 vectors per list (FAISS warns below that).
  const double n_vectors = static_cast<double>(vectors.size());
  const auto lists = static_cast<std::size_t>(std::max(
      1.0, options.lists > 0 ? options.lists
                             : std::min(std::round(std::sqrt(n_vectors)), n_vectors / 39.0)));
  impl_->ivf = std::make_unique<faiss::IndexIVFFlat>(
      impl_->flat.get(), static_cast<faiss::Index::idx_t>(dim), std::min(lists, vectors.size()),
      faiss::METRIC_INNER_PRODUCT);
  impl_->ivf->cp.seed = options.seed;
  impl_->ivf->cp.niter = 10;
  impl_->ivf->train(n, data.data());
  impl_->ivf->add(n, data.data());
  impl_->nprobe = options.nprobe;
}

DescriptorIndex::~DescriptorIndex() = default;
DescriptorIndex::DescriptorIndex(DescriptorIndex&&) noexcept = default;
DescriptorIndex& DescriptorIndex::operator=(DescriptorIndex&&) noexcept = default;

std::size_t DescriptorIndex::size() const {
  return static_cast<std::size_t>(impl_->ivf ? impl_->ivf->ntotal : impl_->flat->ntotal);
}
std::size_t DescriptorIndex::dim() const { return impl_->dim; }
bool DescriptorIndex::exact() const { return !impl_->ivf; }

std::vector<std::pair<float, std::size_t>> DescriptorIndex::search(
    const std::vector<float>& query, std::size_t k,
    const std::function<bool(std::size_t)>& accept) const {
  if (query.size() != impl_->dim) {
    throw ConfigError(fmt::format("descriptor index: a query of {} values for vectors of {}",
                                  query.size(), impl_->dim));
  }
  k = std::min(k, size());
  if (k == 0) return {};
  AcceptSelector selector;
  selector.accept = &accept;
  std::vector<float> scores(k);
  std::vector<faiss::Index::idx_t> ids(k, -1);
  const auto kk = static_cast<faiss::Index::idx_t>(k);
  if (impl_->ivf) {
    faiss::SearchParametersIVF params;
    params.nprobe = static_cast<std::size_t>(impl_->nprobe);
    if (accept) params.sel = &selector;
    impl_->ivf->search(1, query.data(), kk, scores.data(), ids.data(), &params);
  } else {
    faiss::SearchParameters params;
    if (accept) params.sel = &selector;
    impl_->flat->search(1, query.data(), kk, scores.data(), ids.data(), &params);
  }
  std::vector<std::pair<float, std::size_t>> out;
  for (std::size_t i = 0; i < k; ++i)
    if (ids[i] >= 0) out.emplace_back(scores[i], static_cast<std::size_t>(ids[i]));
  return out;
}

}  // namespace gprmap::localize
