#pragma once
// Observations for tile-store tests: a pipe (a straight run of points) and a stone, in Delft
// (EPSG:32631), with per-survey offsets so that two surveys overlap without coinciding.

#include <gtest/gtest.h>

#include <vector>

#include "gprmap/core/classes.h"
#include "gprmap/core/crs.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::tiles::testing {

inline StoreOptions delftStore() {
  StoreOptions o;
  o.crs = ProjectedCrs(31, true);
  return o;
}

/// A 30 m pipe run along grid north (crossing a tile border), 1 cm steps, and a stone.
inline std::vector<Observation> pipeAndStone(double east_shift_m = 0.0) {
  const Eigen::Vector3d start = ProjectedCrs(31, true).toProjected({52.0116, 4.3571, 44.6});
  std::vector<Observation> out;
  for (int i = 0; i < 3000; ++i) {
    Observation o;
    o.position_P = start + Eigen::Vector3d(east_shift_m, 0.01 * i, 0.0);
    o.class_id = classId("pipe");
    o.confidence = 0.8f;
    o.depth_m = 0.4f;
    out.push_back(o);
  }
  Observation stone;
  stone.position_P = start + Eigen::Vector3d(3.0 + east_shift_m, 1.0, -0.3);
  stone.class_id = classId("stone");
  stone.confidence = 0.6f;
  stone.depth_m = 0.7f;
  out.push_back(stone);
  return out;
}

/// Every fused cell of the store, tile by tile.
inline std::vector<Cell> allCells(const TileStore& s) {
  std::vector<Cell> out;
  for (const TileInfo& t : s.tiles()) {
    const auto c = s.cellsOfTile(t.key);
    out.insert(out.end(), c.begin(), c.end());
  }
  return out;
}

/// The same cells, in the same order: tile, index, class, evidence, confidence and depth.
inline void expectSameCells(const std::vector<Cell>& a, const std::vector<Cell>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].tile, b[i].tile);
    EXPECT_EQ(a[i].index, b[i].index);
    EXPECT_EQ(a[i].class_id, b[i].class_id);
    EXPECT_FLOAT_EQ(a[i].log_odds, b[i].log_odds);
    EXPECT_FLOAT_EQ(a[i].confidence, b[i].confidence);
    EXPECT_FLOAT_EQ(a[i].depth_m, b[i].depth_m);
  }
}

}  // namespace gprmap::tiles::testing
