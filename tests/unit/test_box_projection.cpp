// Projection of (3.39) on a box: identity inside, bounds respected, and Property 5 (3.40).
#include <gtest/gtest.h>

#include <random>

#include "teleop/control/box_projection.hpp"

using V3 = Eigen::Matrix<double, 3, 1>;
using M3 = Eigen::Matrix<double, 3, 3>;
using teleop::ParamBox;

namespace {
const ParamBox<3> kBox{V3(0, 0, -10), V3(20, 200, 10)};

M3 random_spd(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  M3 A;
  for (int i = 0; i < 9; ++i) A(i) = n(rng);
  return A * A.transpose() + 0.1 * M3::Identity();
}
V3 random_in_box(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return kBox.lo + (kBox.hi - kBox.lo).cwiseProduct(V3(u(rng), u(rng), u(rng)));
}
}  // namespace

TEST(BoxProjection, IdentityInTheInterior) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 200; ++k) {
    const V3 th = random_in_box(rng), z = random_spd(rng) * V3::Random();
    EXPECT_EQ(teleop::project_box<3>(th, z, random_spd(rng), kBox), z);
  }
}

TEST(BoxProjection, RemovesOutwardComponentOnOneFaceAndSatisfiesProperty5) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const M3 G = random_spd(rng);
    V3 th_hat = random_in_box(rng);
    const int face = k % 3;
    const bool upper = (k / 3) % 2;
    th_hat(face) = upper ? kBox.hi(face) : kBox.lo(face);
    const V3 s(n(rng), n(rng), n(rng));
    const V3 p = teleop::project_box<3>(th_hat, G * s, G, kBox);
    const double out = upper ? 1.0 : -1.0;
    EXPECT_LE(out * p(face), 1e-9);  // never points outward at the active face
    // Property 5: for any theta in the box, (theta_hat - theta)^T (Gamma^-1 Proj(Gamma s) - s) <= 0.
    const V3 th = random_in_box(rng);
    EXPECT_LE((th_hat - th).dot(G.ldlt().solve(p) - s), 1e-9);
  }
}

TEST(BoxProjection, CornerWithSeveralActiveFaces) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const M3 G = random_spd(rng);
    const V3 th_hat = kBox.hi;  // all three upper faces active
    const V3 s(n(rng), n(rng), n(rng));
    const V3 p = teleop::project_box<3>(th_hat, G * s, G, kBox);
    for (int i = 0; i < 3; ++i) EXPECT_LE(p(i), 1e-9);
  }
}

TEST(BoxProjection, ClipKeepsInside) {
  V3 th(25, -1, 3);
  teleop::clip_to_box<3>(th, kBox);
  EXPECT_TRUE(kBox.contains(th));
  EXPECT_EQ(th, V3(20, 0, 3));
}
