// Generators: determinism (byte-identical files), protocol statistics, keep-out, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rmpbench/core/error.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string savedText(const GeneratorConfig& c, const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name;
  saveWorld(path, generateWorld(c));
  return readFile(path);
}

TEST(Generator, SameSeedGivesByteIdenticalFile) {
  for (const char* kind : {"reference", "csg"}) {
    GeneratorConfig c;
    c.kind = kind;
    c.obstacles = 120;
    c.seed = 2024;
    const std::string a = savedText(c, std::string("gen_a_") + kind + ".json");
    const std::string b = savedText(c, std::string("gen_b_") + kind + ".json");
    EXPECT_EQ(a, b) << kind;
    EXPECT_GT(a.size(), 10000u);
    c.seed = 2025;
    EXPECT_NE(savedText(c, std::string("gen_c_") + kind + ".json"), a) << kind;
  }
}

TEST(Generator, ReferenceProtocolDefaults) {
  GeneratorConfig c;
  c.obstacles = 200;
  c.seed = 1;
  GeneratorStats st;
  const World w = generateWorld(c, &st);
  EXPECT_EQ(w.bounds.min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(w.bounds.max, Eigen::Vector3d(10.4, 10.4, 10.4));
  EXPECT_EQ(w.wall_thickness_m, 0.2);
  EXPECT_EQ(w.start_m, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(w.goal_m, Eigen::Vector3d(9, 9, 9));
  EXPECT_EQ(w.geometry.op, CsgOp::Union);
  EXPECT_EQ(w.geometry.children.size(), 200u);  // exact count
  EXPECT_EQ(st.spheres + st.boxes, 200);
  EXPECT_EQ(st.csg_nodes, 0);
  EXPECT_GT(st.rejected, 0);  // the keep-out rejects some draws at this density
  EXPECT_TRUE(w.geometry.isUnionOfPrimitives());
  // Keep-out: every obstacle's surface at least 1 m from start and goal.
  for (const CsgNode& n : w.geometry.children) {
    EXPECT_GE(n.signedDistance(w.start_m), 1.0);
    EXPECT_GE(n.signedDistance(w.goal_m), 1.0);
    EXPECT_TRUE(w.bounds.contains(n.center_m));  // centres uniform over the bounds
  }
  EXPECT_FALSE(w.isOccupied(w.start_m));
  EXPECT_NEAR(w.signedDistance(w.start_m), 0.8, 1e-12);  // the floor is nearer than 1 m
}

TEST(Generator, ReferenceStatistics) {
  // 200 worlds x 50 obstacles = 10000 obstacles, keepout 0 (rejects only obstacles that contain
  // start/goal, ~1 % of draws, so acceptance barely biases type or size).
  // Spheres: binomial(10000, 0.5), sigma = 50: within 4 sigma = 200 of 5000.
  // Radii: n ~ 5000, mean 1.0 +- 4 * 0.2 / sqrt(5000) = 0.0113, std 0.2 +- 4 * 0.2 / sqrt(2n)
  // = 0.008. Box sides: n ~ 15000: mean 2.0 +- 0.0065, std 0.2 +- 0.0046; we allow 0.012 and
  // 0.008 for both to cover the small acceptance bias. Centres: uniform mean 5.2 per axis.
  long long spheres = 0, boxes = 0;
  double r = 0, r2 = 0, s = 0, s2 = 0, cx = 0;
  long long nr = 0, ns = 0, nc = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    GeneratorConfig c;
    c.obstacles = 50;
    c.seed = seed;
    c.keepout_m = 0.0;
    GeneratorStats st;
    const World w = generateWorld(c, &st);
    ASSERT_EQ(w.geometry.children.size(), 50u);
    spheres += st.spheres;
    boxes += st.boxes;
    for (const CsgNode& n : w.geometry.children) {
      if (n.op == CsgOp::Sphere) {
        r += n.radius_m;
        r2 += n.radius_m * n.radius_m;
        ++nr;
      } else {
        ASSERT_EQ(n.op, CsgOp::Box);
        for (int i = 0; i < 3; ++i) {
          s += n.size_m[i];
          s2 += n.size_m[i] * n.size_m[i];
          ++ns;
        }
      }
      cx += n.center_m.sum();
      nc += 3;
    }
  }
  EXPECT_EQ(spheres + boxes, 10000);
  EXPECT_EQ(spheres, nr);
  EXPECT_NEAR(static_cast<double>(spheres), 5000.0, 200.0);
  const double rm = r / nr, rs = std::sqrt(r2 / nr - rm * rm);
  const double sm = s / ns, ss = std::sqrt(s2 / ns - sm * sm);
  EXPECT_NEAR(rm, 1.0, 0.012);
  EXPECT_NEAR(rs, 0.2, 0.008);
  EXPECT_NEAR(sm, 2.0, 0.012);
  EXPECT_NEAR(ss, 0.2, 0.008);
  // Uniform over [0, 10.4]: sd 3.0 per coordinate, n = 30000 -> 4 sigma = 0.07.
  EXPECT_NEAR(cx / nc, 5.2, 0.07);
}

TEST(Generator, KeepOutHoldsForAllAcceptedObstacles) {
  for (const char* kind : {"reference", "csg"}) {
    for (uint64_t seed = 0; seed < 20; ++seed) {
      GeneratorConfig c;
      c.kind = kind;
      c.obstacles = 150;
      c.seed = seed;
      c.keepout_m = 1.5;
      const World w = generateWorld(c);
      for (const CsgNode& n : w.geometry.children) {
        ASSERT_GE(n.signedDistance(c.start_m), 1.5);
        ASSERT_GE(n.signedDistance(c.goal_m), 1.5);
      }
      // The whole geometry too (walls excluded): the union's distance is the minimum.
      ASSERT_GE(w.geometry.signedDistance(c.start_m), 1.5);
    }
  }
}

TEST(Generator, CsgNodesAppearWithProbabilityPcsg) {
  // 100 worlds x 40 obstacles, p_csg 0.3 among accepted: binomial sigma = sqrt(4000 * .21) = 29;
  // CSG nodes are rejected a little more (bigger, plus the emptiness check), so allow 4 sigma
  // below and 4 sigma above 0.3 * 4000 = 1200 minus a 60 allowance for that bias.
  long long csg = 0, plain = 0, difference = 0, intersection = 0;
  for (uint64_t seed = 0; seed < 100; ++seed) {
    GeneratorConfig c;
    c.kind = "csg";
    c.obstacles = 40;
    c.seed = seed;
    c.p_csg = 0.3;
    GeneratorStats st;
    const World w = generateWorld(c, &st);
    ASSERT_EQ(w.geometry.children.size(), 40u);
    csg += st.csg_nodes;
    plain += st.spheres + st.boxes;
    for (const CsgNode& n : w.geometry.children) {
      if (n.isPrimitive()) continue;
      ASSERT_GE(n.children.size(), 2u);
      ASSERT_LE(n.children.size(), 3u);
      difference += n.op == CsgOp::Difference;
      intersection += n.op == CsgOp::Intersection;
    }
  }
  EXPECT_EQ(csg + plain, 4000);
  EXPECT_EQ(csg, difference + intersection);
  EXPECT_GT(csg, 1200 - 116 - 60);
  EXPECT_LT(csg, 1200 + 116);
  EXPECT_GT(difference, csg / 3);
  EXPECT_GT(intersection, csg / 3);
}

TEST(Generator, ZeroObstaclesAndNoWalls) {
  GeneratorConfig c;
  c.obstacles = 0;
  c.wall_thickness_m = 0.0;
  const World w = generateWorld(c);
  EXPECT_EQ(w.geometry.children.size(), 0u);
  EXPECT_FALSE(w.hasWalls());
  EXPECT_FALSE(w.isOccupied(Eigen::Vector3d(0.1, 0.1, 0.1)));
}

std::string generatorError(const GeneratorConfig& c) {
  try {
    generateWorld(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(GeneratorErrors, EachNamesTheField) {
  GeneratorConfig c;
  c.obstacles = -1;
  EXPECT_EQ(generatorError(c), "generator: obstacles: must be >= 0, got -1");
  c = GeneratorConfig();
  c.kind = "fractal";
  EXPECT_EQ(generatorError(c).rfind("generator: kind: unknown generator", 0), 0u);
  c = GeneratorConfig();
  c.p_sphere = 1.5;
  EXPECT_EQ(generatorError(c), "generator: p_sphere: must be in [0, 1], got 1.5");
  c = GeneratorConfig();
  c.p_csg = -0.1;
  EXPECT_EQ(generatorError(c).rfind("generator: p_csg: must be in [0, 1]", 0), 0u);
  c = GeneratorConfig();
  c.keepout_m = -1;
  EXPECT_EQ(generatorError(c), "generator: keepout_m: must be >= 0, got -1");
  c = GeneratorConfig();
  c.sphere_radius_mean_m = std::nan("");
  EXPECT_EQ(generatorError(c), "generator: sphere_radius_mean_m: must be finite, got nan");
  c = GeneratorConfig();
  c.box_side_std_m = -0.2;
  EXPECT_EQ(generatorError(c).rfind("generator: box_side_std_m: must be >= 0", 0), 0u);
  c = GeneratorConfig();
  c.wall_thickness_m = 6.0;
  // The value and the bound (once "walls too thick for the bounds: 6").
  EXPECT_EQ(generatorError(c),
            "generator: wall_thickness_m: 6 m walls leave no room: must be < 5.2 m (half the "
            "shortest side of the bounds, 10.4 m)");
  c = GeneratorConfig();
  c.start_m = Eigen::Vector3d(-1, 1, 1);
  EXPECT_EQ(generatorError(c).rfind("generator: start_m:", 0), 0u);
  c = GeneratorConfig();
  c.bounds.max.x() = 0.0;
  EXPECT_EQ(generatorError(c).rfind("generator: bounds:", 0), 0u);
}

// Values in the %g style of the other messages, exact (once %.17g: "got -0.10000000000000001"),
// and the moving speeds with both values (once "must be >= moving_speed_min_mps" alone).
TEST(GeneratorErrors, ValuesReadAsTheOtherMessages) {
  GeneratorConfig c;
  c.box_side_std_m = -0.1;
  EXPECT_EQ(generatorError(c), "generator: box_side_std_m: must be >= 0, got -0.1");
  c = GeneratorConfig();
  c.moving_range_m = 1000000.5;  // next to its bound: not "got 1e+06"
  EXPECT_EQ(generatorError(c), "generator: moving_range_m: must be <= 1e6, got 1000000.5");
  c = GeneratorConfig();
  c.moving_speed_min_mps = 2.5;
  c.moving_speed_max_mps = 0.3;
  EXPECT_EQ(generatorError(c),
            "generator: moving_speed_max_mps: 0.3 m/s is below moving_speed_min_mps 2.5 m/s");
  c = GeneratorConfig();
  c.obstacles = 1;
  c.keepout_m = 50.0;
  EXPECT_EQ(generatorError(c).rfind("generator: keepout_m: cannot place 1 obstacle: 0 accepted", 0),
            0u)
      << generatorError(c);
}

TEST(GeneratorErrors, ImpossiblePlacementTerminates) {
  GeneratorConfig c;
  c.obstacles = 5;
  c.keepout_m = 50.0;  // nothing fits anywhere
  // The field, the values and the bound (once "generator: cannot place 5 obstacles: ...
  // (keepout_m too large for the bounds?)"): the point of the bounds farthest from both start
  // (1, 1, 1) and goal (9, 9, 9) is 10.12 m from both (near (0, 4.6, 10.4)): stated as 10.2 m,
  // an upper bound.
  const std::string e = generatorError(c);
  EXPECT_EQ(e.rfind("generator: keepout_m: cannot place 5 obstacles: 0 accepted after 15000 "
                    "attempts; each must keep 50 m from start and goal, and no point of the bounds "
                    "is more than 10.2 m from both (keepout_m must be < 10.2 m)",
                    0),
            0u)
      << e;
  try {
    c.keepout_m = 9.0;  // below the bound, too large for 60 obstacles
    c.obstacles = 60;
    (void)generateWorld(c);
    ADD_FAILURE() << "placed 60 obstacles keeping 9 m from start and goal";
  } catch (const GeneratorError& g) {
    EXPECT_EQ(g.field(), "keepout_m");
    EXPECT_NE(g.detail().find("(a smaller keepout_m or fewer obstacles)"), std::string::npos)
        << g.detail();
  }
  c = GeneratorConfig();
  c.sphere_radius_mean_m = 0.001;  // draws essentially never reach min_size_m
  c.sphere_radius_std_m = 0.001;
  c.p_sphere = 1.0;
  EXPECT_EQ(generatorError(c).rfind("generator: sphere_radius:", 0), 0u);
}

}  // namespace
}  // namespace rmpbench
