#include "gprmap/export/mapped_objects.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/options.h"

namespace gprmap::exporting {
namespace {

/// Union-find over cell indices.
class Groups {
 public:
  explicit Groups(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t root(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent_[root(a)] = root(b); }

 private:
  std::vector<std::size_t> parent_;
};

using Bucket = std::tuple<std::int64_t, std::int64_t, std::int64_t>;

Bucket bucketOf(const Eigen::Vector3d& p, double size) {
  return {static_cast<std::int64_t>(std::floor(p.x() / size)),
          static_cast<std::int64_t>(std::floor(p.y() / size)),
          static_cast<std::int64_t>(std::floor(p.z() / size))};
}

/// Indices of `cells` grouped into objects: same class, linked through neighbours closer than
/// `link_m`. Cells are put in buckets of side link_m / sqrt(3), whose cells all lie within link_m
/// of each other (joined at once); two buckets up to two apart are joined where any pair of their
/// cells of one class is close enough, looked for only while they are not one group yet, so that
/// dense objects cost about one comparison per bucket pair.
std::vector<std::vector<std::size_t>> linkCells(const std::vector<tiles::Cell>& cells,
                                                double link_m) {
  const double side = link_m / std::sqrt(3.0);
  std::map<std::pair<int, Bucket>, std::vector<std::size_t>> buckets;  // by class, then place
  for (std::size_t i = 0; i < cells.size(); ++i)
    buckets[{cells[i].class_id, bucketOf(cells[i].centre_P, side)}].push_back(i);
  Groups groups(cells.size());
  for (const auto& [key, members] : buckets)
    for (std::size_t i : members) groups.join(i, members.front());
  const double link2 = link_m * link_m;
  for (const auto& [key, members] : buckets) {
    const auto& [cls, place] = key;
    const auto& [bx, by, bz] = place;
    for (std::int64_t dx = -2; dx <= 2; ++dx)
      for (std::int64_t dy = -2; dy <= 2; ++dy)
        for (std::int64_t dz = -2; dz <= 2; ++dz) {
          const std::pair<int, Bucket> neighbour{cls, {bx + dx, by + dy, bz + dz}};
          if (!(key < neighbour)) continue;  // each pair of buckets once
          const auto other = buckets.find(neighbour);
          if (other == buckets.end()) continue;
          if (groups.root(members.front()) == groups.root(other->second.front())) continue;
          const auto close = [&] {
            for (std::size_t i : members)
              for (std::size_t j : other->second)
                if ((cells[i].centre_P - cells[j].centre_P).squaredNorm() <= link2) return true;
            return false;
          };
          if (close()) groups.join(members.front(), other->second.front());
        }
  }
  std::map<std::size_t, std::vector<std::size_t>> by_root;
  for (std::size_t i = 0; i < cells.size(); ++i) by_root[groups.root(i)].push_back(i);
  std::vector<std::vector<std::size_t>> out;
  for (auto& [root, members] : by_root) out.push_back(std::move(members));
  return out;
}

bool isUtility(int class_id) {
  static const int pipe = classId("pipe"), cable = classId("cable");
  return class_id == pipe || class_id == cable;
}

/// One object from its cells: extents, depths, and its vertices (a polyline for a utility long
/// enough, else the top's centre).
MappedObject describe(const std::vector<tiles::Cell>& all, const std::vector<std::size_t>& members,
                      double voxel_m, const MappedObjectOptions& o) {
  MappedObject m;
  m.class_id = all[members.front()].class_id;
  m.cells = members.size();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double z_lo = 1e300, z_hi = -1e300;
  m.depth_min_m = 1e300;
  m.depth_max_m = -1e300;
  for (std::size_t i : members) {
    const tiles::Cell& c = all[i];
    mean += c.centre_P.head<2>();
    z_lo = std::min(z_lo, c.centre_P.z());
    z_hi = std::max(z_hi, c.centre_P.z());
    m.depth_min_m = std::min(m.depth_min_m, double(c.depth_m));
    m.depth_max_m = std::max(m.depth_max_m, double(c.depth_m));
    m.confidence += c.confidence;
  }
  mean /= double(members.size());
  m.confidence /= double(members.size());
  m.extent_vertical_m = z_hi - z_lo + voxel_m;
  // The principal horizontal direction, pointing east (then north) so that lines run west to east.
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (std::size_t i : members) {
    const Eigen::Vector2d d = all[i].centre_P.head<2>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  Eigen::Vector2d along = eigen.eigenvectors().col(1);
  if (along.x() < -1e-12 || (std::abs(along.x()) <= 1e-12 && along.y() < 0)) along = -along;
  const Eigen::Vector2d across(-along.y(), along.x());
  double t_lo = 1e300, t_hi = -1e300, s_lo = 1e300, s_hi = -1e300;
  for (std::size_t i : members) {
    const Eigen::Vector2d d = all[i].centre_P.head<2>() - mean;
    t_lo = std::min(t_lo, d.dot(along));
    t_hi = std::max(t_hi, d.dot(along));
    s_lo = std::min(s_lo, d.dot(across));
    s_hi = std::max(s_hi, d.dot(across));
  }
  m.extent_along_m = t_hi - t_lo + voxel_m;
  m.extent_across_m = s_hi - s_lo + voxel_m;

  if (isUtility(m.class_id) && t_hi - t_lo >= o.min_line_length_m) {
    // One vertex per stretch of vertex_spacing_m along the axis: the mean position of its cells,
    // at the height of the highest; the end vertices moved out to the run's ends.
    const int stretches = std::max(1, int(std::ceil((t_hi - t_lo) / o.vertex_spacing_m)));
    const double step = std::max((t_hi - t_lo) / stretches, 1e-9);
    struct Stretch {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      double top = -1e300;
      std::size_t n = 0;
    };
    std::vector<Stretch> stretch(static_cast<std::size_t>(stretches));
    for (std::size_t i : members) {
      const Eigen::Vector2d d = all[i].centre_P.head<2>() - mean;
      const double t = d.dot(along);
      const auto k = static_cast<std::size_t>(std::clamp(int((t - t_lo) / step), 0, stretches - 1));
      stretch[k].sum += all[i].centre_P.head<2>();
      stretch[k].top = std::max(stretch[k].top, all[i].centre_P.z());
      ++stretch[k].n;
    }
    for (const Stretch& s : stretch) {
      if (s.n == 0) continue;  // a gap the link distance bridged
      m.vertices_P.emplace_back(s.sum.x() / s.n, s.sum.y() / s.n, s.top);
    }
    const auto moveTo = [&](Eigen::Vector3d& v, double t) {
      const double now = (v.head<2>() - mean).dot(along);
      v.head<2>() += (t - now) * along;
    };
    if (m.vertices_P.size() == 1) m.vertices_P.push_back(m.vertices_P.front());
    moveTo(m.vertices_P.front(), t_lo);
    moveTo(m.vertices_P.back(), t_hi);
    m.line = true;
    for (std::size_t k = 1; k < m.vertices_P.size(); ++k)
      m.length_m += (m.vertices_P[k] - m.vertices_P[k - 1]).head<2>().norm();
  } else {
    m.vertices_P.emplace_back(mean.x(), mean.y(), z_hi);
  }
  return m;
}

}  // namespace

void MappedObjectOptions::validate() const {
  options::requireInRange("mapped objects", "link_distance_m", link_distance_m, 1e-3, 10.0);
  options::requireInRange("mapped objects", "vertex_spacing_m", vertex_spacing_m, 1e-3, 1000.0);
  options::requireNonNegative("mapped objects", "min_line_length_m", min_line_length_m);
}

std::vector<MappedObject> mappedObjects(const tiles::TileStore& store,
                                        const MappedObjectOptions& options) {
  options.validate();
  static const int soil = classId("soil");
  std::vector<tiles::Cell> cells;
  for (const tiles::TileInfo& t : store.tiles()) {
    throwIfInterrupted("export");
    for (const tiles::Cell& c : store.cellsOfTile(t.key))
      if (c.class_id != soil) cells.push_back(c);
  }
  // Neighbouring cells, diagonal ones included (1.73 cells apart), are always linked: the link
  // distance is at least 1.8 cells in a store of coarse cells.
  const double voxel_m = store.options().tiling.voxel_size_m;
  const double link_m = std::max(options.link_distance_m, 1.8 * voxel_m);
  std::vector<MappedObject> out;
  for (const std::vector<std::size_t>& members : linkCells(cells, link_m)) {
    if (members.size() < options.min_cells) continue;
    out.push_back(describe(cells, members, voxel_m, options));
  }
  std::sort(out.begin(), out.end(), [](const MappedObject& a, const MappedObject& b) {
    return std::make_tuple(a.class_id, a.vertices_P.front().x(), a.vertices_P.front().y()) <
           std::make_tuple(b.class_id, b.vertices_P.front().x(), b.vertices_P.front().y());
  });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].id = static_cast<int>(i) + 1;
  return out;
}

}  // namespace gprmap::exporting
