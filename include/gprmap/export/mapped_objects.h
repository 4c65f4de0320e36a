#pragma once
/// \file
/// The store's cells as the objects a utility map lists: the occupied cells of one class that lie
/// within `link_distance_m` of each other (and always neighbouring cells, diagonals included)
/// form one object. A pipe or a cable becomes a polyline along its run (its axis is the cells'
/// principal horizontal direction; one vertex per `vertex_spacing_m`, at the mean position of the
/// cells there and the height of the highest cell's centre: the top of the utility); a stone,
/// board or void, and a utility too short for a line, become one point at its cells' middle and
/// the height of the highest cell's centre. The cells of the whole store are held at once (about
/// 100 bytes a cell). Positions are in the store's CRS (ellipsoidal heights); depths
/// are the cells' own (below the ground surface). Straight and gently curved runs come out right;
/// a run that turns back on itself (an L or U in plan) is drawn along its principal direction only.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "gprmap/tiles/tile_store.h"

namespace gprmap::exporting {

struct MappedObjectOptions {
  /// Cells of one class closer than this (centre to centre) belong to one object: more than the
  /// gaps inside a completed object (a few cells), less than the 30 cm between parallel pipes.
  /// Never less than 1.8 cells (neighbours, diagonal ones included, are always one object).
  double link_distance_m = 0.1;
  double vertex_spacing_m = 0.25;  ///< between a utility line's vertices
  std::size_t min_cells = 1;       ///< objects with fewer cells are left out
  /// A utility whose run is shorter than this is a point (an apex alone, a stub).
  double min_line_length_m = 0.1;
  void validate() const;  ///< throws ConfigError
};

struct MappedObject {
  int id = 0;  ///< 1, 2, ... in the order below (class, then position)
  int class_id = 0;
  std::size_t cells = 0;
  /// A utility's run, its first vertex at the western (lower easting) end, the southern one for a
  /// run due north; one point otherwise.
  std::vector<Eigen::Vector3d> vertices_P;
  bool line = false;      ///< vertices_P is a polyline (else one point)
  double length_m = 0.0;  ///< horizontal length of the polyline; 0 for a point
  double depth_min_m = 0.0, depth_max_m = 0.0;  ///< of its cells, below the ground surface
  double confidence = 0.0;                      ///< mean of its cells' confidences
  /// Extents along its principal horizontal direction, across it, and vertically (cells
  /// included whole).
  double extent_along_m = 0.0, extent_across_m = 0.0, extent_vertical_m = 0.0;
};

/// Every object of the store (soil cells are not objects), ordered by class id, then by the
/// easting and northing of its first vertex.
std::vector<MappedObject> mappedObjects(const tiles::TileStore& store,
                                        const MappedObjectOptions& options = {});

}  // namespace gprmap::exporting
