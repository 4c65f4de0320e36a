#pragma once
/// \file
/// What completion methods take and return: sparse apexes (a position and the depth of that
/// point below the ground surface, which places the surface in any vertical datum), and dense
/// points on the objects' surfaces with a class per point, in the frame of the input (double
/// coordinates, so that projected CRS coordinates keep their millimetres).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace gprmap::complete {

struct SparseApex {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double depth_m = 0.0;  ///< below the ground surface
};

struct DenseCloud {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::uint8_t> class_id;  ///< schemas/classes.json; 0 where a method gives no class
  std::vector<float> confidence;       ///< 0..1
  std::size_t size() const { return positions.size(); }
  void add(const Eigen::Vector3d& p, std::uint8_t c, float conf) {
    positions.push_back(p);
    class_id.push_back(c);
    confidence.push_back(conf);
  }
};

/// For every dense point the index of the nearest apex (a k-d tree); empty when there are no
/// apexes.
std::vector<std::size_t> nearestApex(const DenseCloud& dense,
                                     const std::vector<SparseApex>& apexes);

}  // namespace gprmap::complete
