// ns per shapes_intersect call for each shape-pair type, with each libccd
// algorithm where libccd decides the pair.
//
//   bench_collision [--benchmark_filter=...] [google benchmark options]
//
// Each benchmark cycles through 512 seeded random hand-sized pairs (the
// shapes of tests/geometry/test_collision.cpp) whose centres lie within
// `spread` times the pair's combined bounding radius: "near" (0.3 .. 1.0,
// mostly past the bounding test, about half intersecting) and "touch" (placed
// 1e-5 of that radius apart or overlapping, libccd's slowest case).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "handplan/geometry/collision.hpp"

using namespace handplan;

namespace {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Vec3 random_unit(Rng& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

Mat3 random_rotation(Rng& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Shape random_shape(Rng& rng, ShapeType type) {
  Shape s;
  s.type = type;
  switch (type) {
    case ShapeType::Sphere: s.radius = uniform(rng, 0.005, 0.04); break;
    case ShapeType::Capsule:
      s.radius = uniform(rng, 0.003, 0.02);
      s.half_length = uniform(rng, 0.002, 0.05);
      break;
    case ShapeType::Cylinder:
      s.radius = uniform(rng, 0.003, 0.03);
      s.half_length = uniform(rng, 0.002, 0.05);
      break;
    case ShapeType::Box:
      s.half_extents = Vec3(uniform(rng, 0.002, 0.05), uniform(rng, 0.002, 0.05), uniform(rng, 0.002, 0.05));
      break;
    case ShapeType::Convex: {
      // 16 points on an ellipsoid: a typical fitted link hull is 12-32 vertices.
      const Vec3 axes(uniform(rng, 0.005, 0.04), uniform(rng, 0.005, 0.04), uniform(rng, 0.005, 0.04));
      s.vertex_count = 16;
      for (int i = 0; i < s.vertex_count; ++i)
        s.vertices[static_cast<std::size_t>(i)] = random_unit(rng).cwiseProduct(axes);
      break;
    }
  }
  return s;
}

double margin(Rng& rng) { return uniform(rng, 0.0, 1.0) < 0.5 ? 0.0 : uniform(rng, 0.0, 0.008); }

struct PairSet {
  std::vector<Shape> a, b;  // stable storage: PlacedShape points into these
  std::vector<PlacedShape> pa, pb;
};

PairSet make_pairs(ShapeType ta, ShapeType tb, bool touching, std::uint64_t seed) {
  Rng rng(seed);
  const int n = 512;
  PairSet set;
  set.a.reserve(n);
  set.b.reserve(n);
  for (int i = 0; i < n; ++i) {
    set.a.push_back(random_shape(rng, ta));
    set.b.push_back(random_shape(rng, tb));
  }
  for (int i = 0; i < n; ++i) {
    PlacedShape pa{&set.a[static_cast<std::size_t>(i)], Pose{random_rotation(rng), Vec3::Zero()}, margin(rng)};
    PlacedShape pb{&set.b[static_cast<std::size_t>(i)], Pose{random_rotation(rng), Vec3::Zero()}, margin(rng)};
    const BoundingSphere ba = bounding_sphere(*pa.shape), bb = bounding_sphere(*pb.shape);
    const double reach = ba.radius + bb.radius + pa.margin + pb.margin;
    const Vec3 dir = random_unit(rng);
    if (!touching) {
      pb.pose.t = pa.pose.apply(ba.center) + dir * uniform(rng, 0.3, 1.0) * reach - pb.pose.R * bb.center;
    } else {
      // Bisect the distance along dir to the touching contact, then offset
      // by +-1e-5 reach: libccd's hardest, slowest configurations.
      double lo = 0.0, hi = reach;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        pb.pose.t = pa.pose.apply(ba.center) + dir * mid - pb.pose.R * bb.center;
        if (shapes_intersect(pa, pb)) lo = mid; else hi = mid;
      }
      const double offset = (i % 2 == 0 ? 1e-5 : -1e-5) * reach;
      pb.pose.t = pa.pose.apply(ba.center) + dir * (0.5 * (lo + hi) + offset) - pb.pose.R * bb.center;
    }
    set.pa.push_back(pa);
    set.pb.push_back(pb);
  }
  return set;
}

bool uses_libccd(ShapeType ta, ShapeType tb) {
  const int lo = std::min(static_cast<int>(ta), static_cast<int>(tb));
  const int hi = std::max(static_cast<int>(ta), static_cast<int>(tb));
  if (lo == static_cast<int>(ShapeType::Sphere)) return hi == static_cast<int>(ShapeType::Convex);
  return !(lo == static_cast<int>(ShapeType::Capsule) && hi == static_cast<int>(ShapeType::Capsule));
}

void run(benchmark::State& state, const PairSet* set, CcdSettings settings) {
  CollisionStats stats;
  std::size_t i = 0;
  long hits = 0;
  const std::size_t n = set->pa.size();
  for (auto _ : state) {
    hits += shapes_intersect(set->pa[i], set->pb[i], settings, &stats) ? 1 : 0;
    i = i + 1 == n ? 0 : i + 1;
  }
  benchmark::DoNotOptimize(hits);
  const double tests = static_cast<double>(stats.tests);
  state.counters["hit_rate"] = static_cast<double>(hits) / tests;
  state.counters["ccd_share"] = static_cast<double>(stats.ccd_calls) / tests;
  state.counters["supports"] =
      stats.ccd_calls > 0 ? static_cast<double>(stats.support_calls) / static_cast<double>(stats.ccd_calls) : 0.0;
  state.counters["caps"] = static_cast<double>(stats.iteration_caps);
}

}  // namespace

int main(int argc, char** argv) {
  constexpr std::array<ShapeType, 5> types = {ShapeType::Sphere, ShapeType::Capsule, ShapeType::Cylinder,
                                              ShapeType::Box, ShapeType::Convex};
  static std::vector<PairSet> sets;  // kept alive for the benchmarks
  sets.reserve(64);
  std::uint64_t seed = 1;
  for (std::size_t i = 0; i < types.size(); ++i) {
    for (std::size_t j = i; j < types.size(); ++j) {
      for (bool touching : {false, true}) {
        sets.push_back(make_pairs(types[i], types[j], touching, seed++));
        const PairSet* set = &sets.back();
        const std::string base = std::string(shape_type_name(types[i])) + "-" + shape_type_name(types[j]) +
                                 (touching ? "/touch" : "/near");
        if (!uses_libccd(types[i], types[j])) {
          benchmark::RegisterBenchmark((base + "/closed").c_str(), run, set, CcdSettings{});
          continue;
        }
        for (CcdAlgorithm alg : {CcdAlgorithm::Mpr, CcdAlgorithm::Gjk}) {
          CcdSettings settings;
          settings.algorithm = alg;
          benchmark::RegisterBenchmark((base + (alg == CcdAlgorithm::Mpr ? "/mpr" : "/gjk")).c_str(), run, set,
                                       settings);
        }
        if (touching) {  // what a looser MPR tolerance would save
          CcdSettings loose;
          loose.mpr_tolerance = 1e-6;
          benchmark::RegisterBenchmark((base + "/mpr-tol1e-6").c_str(), run, set, loose);
        }
      }
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
