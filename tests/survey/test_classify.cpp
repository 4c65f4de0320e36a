// The link classifier on synthetic sparse clouds whose answer is known.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/survey/classify.h"

namespace gprmap::survey {
namespace {

SparsePoint at(double x, double y, double z, int line, std::optional<double> radius = {}) {
  SparsePoint p;
  p.position_P = {x, y, z};
  p.line = line;
  p.radius_m = radius;
  return p;
}

TEST(LinkClassifier, RunsAcrossLinesAndIsolatedStones) {
  std::vector<SparsePoint> pts;
  // Four lines along x at y = 0.4, 0.8, 1.2, 1.6; a pipe along y at x ~ 0.9 (radius 8 cm), a
  // cable at x ~ 2.7 (1.5 cm), both slightly oblique; a stone seen by line 2 only.
  for (int l = 0; l < 4; ++l) {
    const double y = 0.4 + 0.4 * l;
    pts.push_back(at(0.9 + 0.01 * l, y, -0.37, l, 0.08));
    pts.push_back(at(2.74 - 0.01 * l, y, -0.24, l, 0.015));
  }
  pts.push_back(at(1.5, 1.2, -0.6, 2));
  const int runs = classifyByLinking(pts, {});
  EXPECT_EQ(runs, 2);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(pts[2 * l].class_id, classId("pipe"));
    EXPECT_EQ(pts[2 * l + 1].class_id, classId("cable"));
    EXPECT_EQ(pts[2 * l].object, pts[0].object);
    EXPECT_EQ(pts[2 * l + 1].object, pts[1].object);
  }
  EXPECT_NE(pts[0].object, pts[1].object);
  EXPECT_EQ(pts.back().class_id, classId("stone"));
}

// Where the apexes carry the B-scan classifier's probabilities (detect/apex_classifier.h), the
// run's product of them decides pipe or cable, over any radius the fits give: three apexes of a
// run leaning cable (0.7 to 0.9) outvote one sure it is a pipe (0.95), and a run without them
// falls back on the radii.
TEST(LinkClassifier, ApexClassesDecidePipeOrCableByTheRunsProduct) {
  std::vector<SparsePoint> pts;
  const auto probabilities = [](float pipe, float cable) {
    return std::vector<float>{pipe, cable, (1 - pipe - cable) / 3, (1 - pipe - cable) / 3,
                              (1 - pipe - cable) / 3};
  };
  for (int l = 0; l < 4; ++l) {
    const double y = 0.4 + 0.4 * l;
    pts.push_back(at(0.9, y, -0.37, l, 0.08));  // a pipe by its radius, a cable by its apexes
    pts.back().class_probability =
        l == 0 ? probabilities(0.95f, 0.04f) : probabilities(0.35f - 0.1f * l, 0.6f + 0.1f * l);
    pts.push_back(at(2.7, y, -0.24, l, 0.015));  // a cable by its radius, no apex classes
  }
  EXPECT_EQ(classifyByLinking(pts, {}), 2);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(pts[2 * l].class_id, classId("cable"));
    EXPECT_EQ(pts[2 * l + 1].class_id, classId("cable"));
  }
  for (int l = 1; l < 4; ++l) pts[2 * l].class_probability = probabilities(0.7f, 0.2f);
  classifyByLinking(pts, {});
  EXPECT_EQ(pts[0].class_id, classId("pipe"));
}

// A group that is no run (too few lines crossed it) is a stone unless its apexes' classes call
// it a utility: p(pipe) + p(cable) against p(stone) + p(board) + p(void), multiplied over its
// apexes; then pipe or cable as a run would be. Stones, boards and voids stay stones.
TEST(LinkClassifier, GroupsTooSmallForARunAreUtilitiesWhereTheirApexesSaySo) {
  const auto probabilities = [](float pipe, float cable, float stone, float board, float cavity) {
    return std::vector<float>{pipe, cable, stone, board, cavity};
  };
  std::vector<SparsePoint> pts;
  pts.push_back(at(1.0, 0.0, -0.5, 0));  // a pipe crossed by two lines: a linked pair
  pts.push_back(at(1.0, 0.9, -0.5, 1));
  pts[0].class_probability = probabilities(0.6f, 0.2f, 0.1f, 0.05f, 0.05f);
  pts[1].class_probability = probabilities(0.3f, 0.3f, 0.2f, 0.1f, 0.1f);
  pts.push_back(at(3.0, 0.0, -0.3, 0));  // a cable seen once
  pts.back().class_probability = probabilities(0.2f, 0.5f, 0.2f, 0.05f, 0.05f);
  pts.push_back(at(5.0, 0.0, -0.4, 0));  // a stone: the other classes together outweigh utilities
  pts.back().class_probability = probabilities(0.3f, 0.1f, 0.3f, 0.2f, 0.1f);
  pts.push_back(at(7.0, 0.0, -0.4, 0));  // a board by its apex: still a stone (not trusted)
  pts.back().class_probability = probabilities(0.05f, 0.05f, 0.1f, 0.7f, 0.1f);
  pts.push_back(at(9.0, 0.0, -0.4, 0));  // no apex classes: a stone
  EXPECT_EQ(classifyByLinking(pts, {}), 0);
  EXPECT_EQ(pts[0].object, pts[1].object);
  EXPECT_EQ(pts[0].class_id, classId("pipe"));
  EXPECT_EQ(pts[1].class_id, classId("pipe"));
  EXPECT_EQ(pts[2].class_id, classId("cable"));
  for (std::size_t i = 3; i < pts.size(); ++i) EXPECT_EQ(pts[i].class_id, classId("stone")) << i;
}

// With apex_classes_for_all (surveys whose lines are far apart) a group that is no run takes
// the class its apexes' probabilities make most likely, a board or a void too; runs are as
// before.
TEST(LinkClassifier, AllApexClassesDecideGroupsThatAreNoRunWhereAsked) {
  const auto probabilities = [](float pipe, float cable, float stone, float board, float cavity) {
    return std::vector<float>{pipe, cable, stone, board, cavity};
  };
  std::vector<SparsePoint> pts;
  for (int l = 0; l < 3; ++l) {  // a run: a cable by its apexes' pipe-or-cable vote, a board
    pts.push_back(at(1.0, 0.5 * l, -0.4, l));  // by their most likely class, which runs ignore
    pts.back().class_probability = probabilities(0.25f, 0.3f, 0.05f, 0.35f, 0.05f);
  }
  pts.push_back(at(4.0, 0.0, -0.4, 0));  // a board by its apex
  pts.back().class_probability = probabilities(0.05f, 0.05f, 0.1f, 0.7f, 0.1f);
  pts.push_back(at(6.0, 0.0, -0.4, 0));  // a void
  pts.back().class_probability = probabilities(0.3f, 0.05f, 0.1f, 0.1f, 0.45f);
  pts.push_back(at(8.0, 0.0, -0.4, 0));  // no apex classes: a stone
  LinkClassifierOptions all;
  all.apex_classes_for_all = true;
  EXPECT_EQ(classifyByLinking(pts, all), 1);
  for (int l = 0; l < 3; ++l) EXPECT_EQ(pts[l].class_id, classId("cable"));
  EXPECT_EQ(pts[3].class_id, classId("board"));
  EXPECT_EQ(pts[4].class_id, classId("void"));
  EXPECT_EQ(pts[5].class_id, classId("stone"));
  classifyByLinking(pts, {});  // by default neither is a utility: stones
  EXPECT_EQ(pts[3].class_id, classId("stone"));
  EXPECT_EQ(pts[4].class_id, classId("stone"));
}

// A pipe crossing four lines 0.87 m apart obliquely, and a stone on line 2 a little nearer to the
// pipe's apex on line 1 than the pipe's own apex on line 2 is. Nearest neighbours alone link the
// stone into the pipe and split the pipe in two; tracked, the pipe's run predicts its crossing of
// line 2 and finds its own apex there.
TEST(LinkClassifier, ARunIsTrackedPastAnApexNearerThanItsNext) {
  std::vector<SparsePoint> pts;
  for (int l = 0; l < 4; ++l) pts.push_back(at(1.0 + 0.25 * l, 0.87 * l, -0.40, l));
  pts.push_back(at(1.2, 0.87 * 2, -0.45, 2));  // the stone
  std::vector<SparsePoint> untracked = pts;
  EXPECT_EQ(classifyByLinking(pts, {}), 1);
  for (int l = 1; l < 4; ++l) EXPECT_EQ(pts[l].object, pts[0].object) << l;
  for (int l = 0; l < 4; ++l) EXPECT_EQ(pts[l].class_id, classId("pipe")) << l;
  EXPECT_NE(pts[4].object, pts[0].object);
  EXPECT_EQ(pts[4].class_id, classId("stone"));
  LinkClassifierOptions nearest_only;
  nearest_only.track_runs = false;
  classifyByLinking(untracked, nearest_only);
  EXPECT_EQ(untracked[4].object, untracked[1].object);  // what tracking mends
  EXPECT_NE(untracked[2].object, untracked[1].object);
}

// A pipe over six lines 0.8 m apart that turns 30 degrees after the fourth: the straight run
// covers four apexes, and the two after the bend link on from the run's end, one pipe.
TEST(LinkClassifier, AUtilityThatBendsGoesOnFromItsRunsEnd) {
  std::vector<SparsePoint> pts;
  for (int l = 0; l < 6; ++l) {
    const double y = 0.8 * l, x = 1.0 + std::max(0.0, y - 2.4) * std::tan(30.0 * M_PI / 180.0);
    pts.push_back(at(x, y, -0.5, l));
  }
  EXPECT_EQ(classifyByLinking(pts, {}), 1);
  for (const SparsePoint& p : pts) {
    EXPECT_EQ(p.object, pts[0].object) << p.line;
    EXPECT_EQ(p.class_id, classId("pipe")) << p.line;
  }
}

// Two utilities crossing on line 2 at one apex, lines 0.45 m apart: V over six lines takes it,
// U's other four apexes (from lines 0, 1, 3, 4) are still one run, and a stone beside U's apex on
// line 1 stays alone, whatever order the apexes come in.
TEST(LinkClassifier, CrossingUtilitiesComeOutTheSameInAnyOrder) {
  std::vector<SparsePoint> pts;
  pts.push_back(at(1.0, 0.9, -0.5, 2));                                  // the crossing, shared
  for (int l : {0, 1, 3, 4}) pts.push_back(at(1.0, 0.45 * l, -0.5, l));  // U
  for (int l : {0, 1, 3, 4, 5}) pts.push_back(at(0.1 + 0.45 * l, 0.45 * l, -0.5, l));  // V
  pts.push_back(at(1.25, 0.45, -0.52, 1));                                             // the stone
  const auto objectsOf = [](std::vector<SparsePoint> p, const std::vector<std::size_t>& order) {
    std::vector<SparsePoint> shuffled;
    for (std::size_t k : order) shuffled.push_back(p[k]);
    classifyByLinking(shuffled, {});
    std::vector<int> object(p.size());
    for (std::size_t k = 0; k < order.size(); ++k) object[order[k]] = shuffled[k].object;
    return object;
  };
  std::vector<std::size_t> forward(pts.size()), backward;
  std::iota(forward.begin(), forward.end(), 0);
  backward.assign(forward.rbegin(), forward.rend());
  for (const auto& order : {forward, backward}) {
    const std::vector<int> object = objectsOf(pts, order);
    for (std::size_t k = 2; k <= 4; ++k) EXPECT_EQ(object[k], object[1]) << "U " << k;
    for (std::size_t k = 6; k <= 9; ++k) EXPECT_EQ(object[k], object[5]) << "V " << k;
    EXPECT_EQ(object[0], object[5]) << "the crossing goes to the longer V";
    EXPECT_NE(object[1], object[5]);
    EXPECT_NE(object[10], object[1]) << "the stone";
    EXPECT_NE(object[10], object[5]) << "the stone";
  }
}

// Three apexes in a row whose classes vote against a utility (stones lined up, as crowded grids
// make them) are no run; four are a run whatever they vote, and three voting for a utility too.
TEST(LinkClassifier, AShortRunVotedDownByItsApexesIsNoUtility) {
  const auto row = [](int apexes, std::vector<float> p) {
    std::vector<SparsePoint> pts;
    for (int l = 0; l < apexes; ++l) {
      pts.push_back(at(1.0 + 0.05 * l, 0.5 * l, -0.4, l));
      pts.back().class_probability = p;
    }
    return pts;
  };
  const std::vector<float> stone_like{0.1f, 0.1f, 0.6f, 0.1f, 0.1f};
  std::vector<SparsePoint> three = row(3, stone_like), four = row(4, stone_like),
                           utility = row(3, {0.5f, 0.2f, 0.2f, 0.05f, 0.05f});
  EXPECT_EQ(classifyByLinking(three, {}), 0);
  for (const SparsePoint& p : three) EXPECT_EQ(p.class_id, classId("stone"));
  EXPECT_EQ(three[0].object, three[2].object);  // still one object
  EXPECT_EQ(classifyByLinking(four, {}), 1);
  EXPECT_EQ(four[0].class_id, classId("pipe"));
  EXPECT_EQ(classifyByLinking(utility, {}), 1);
  EXPECT_EQ(utility[0].class_id, classId("pipe"));
}

// An apex without a place (a NaN coordinate) links to nothing and is in no run.
TEST(LinkClassifier, AnApexWithoutAPlaceLinksToNothing) {
  std::vector<SparsePoint> pts;
  for (int l = 0; l < 3; ++l) pts.push_back(at(1.0, 0.5 * l, -0.5, l));
  pts.push_back(at(std::nan(""), 1.5, -0.5, 3));
  for (const bool track : {true, false}) {
    LinkClassifierOptions o;
    o.track_runs = track;
    std::vector<SparsePoint> p = pts;
    EXPECT_EQ(classifyByLinking(p, o), 1) << track;
    EXPECT_NE(p[3].object, p[0].object) << track;
  }
}

TEST(LinkClassifier, ParallelPipesStayApartAndCompactGroupsAreStones) {
  std::vector<SparsePoint> pts;
  for (int l = 0; l < 3; ++l) {
    pts.push_back(at(1.0, 0.5 * l, -0.5, l));
    pts.push_back(at(1.6, 0.5 * l, -0.5, l));  // a second pipe 0.6 m away
  }
  // Two lines crossing one boulder: a compact pair, not a run.
  pts.push_back(at(3.0, 0.0, -0.4, 0));
  pts.push_back(at(3.05, 0.1, -0.42, 5));
  EXPECT_EQ(classifyByLinking(pts, {}), 2);
  EXPECT_NE(pts[0].object, pts[1].object);
  EXPECT_EQ(pts[0].object, pts[4].object);
  EXPECT_EQ(pts[6].class_id, classId("stone"));
  EXPECT_EQ(pts[7].class_id, classId("stone"));
  LinkClassifierOptions bad;
  bad.link_distance_m = 0;
  EXPECT_THROW(classifyByLinking(pts, bad), ConfigError);
}

}  // namespace
}  // namespace gprmap::survey
