#include "core/geometry/rotation.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "core/geometry/rigid3.h"

namespace sfsat {
namespace {

Eigen::Vector3d RandomAngleAxis(std::mt19937* rng, double max_angle) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> angle(0.0, max_angle);
  return Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng)).normalized() * angle(*rng);
}

TEST(RotationTest, AngleAxisQuaternionRoundTrip) {
  std::mt19937 rng(1);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d aa = RandomAngleAxis(&rng, kPi - 1e-6);
    const Eigen::Quaterniond q = QuaternionFromAngleAxis(aa);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_LT((AngleAxisFromQuaternion(q) - aa).norm(), 1e-12);
    // Agrees with Eigen's own angle-axis.
    const Eigen::Quaterniond eigen_q(Eigen::AngleAxisd(aa.norm(), aa.normalized()));
    EXPECT_LT(GeodesicAngleRad(q, eigen_q), 1e-7);
    EXPECT_LT((q.toRotationMatrix() - eigen_q.toRotationMatrix()).norm(), 1e-12);
  }
}

TEST(RotationTest, LogOfQuaternionRoundTrip) {
  std::mt19937 rng(2);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Quaterniond back = QuaternionFromAngleAxis(AngleAxisFromQuaternion(q));
    EXPECT_LT((back.toRotationMatrix() - q.toRotationMatrix()).norm(), 1e-12);
    EXPECT_LE(AngleAxisFromQuaternion(q).norm(), kPi + 1e-12);
  }
}

TEST(RotationTest, SmallAnglesAndIdentity) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_LT(
      (QuaternionFromAngleAxis(zero).coeffs() - Eigen::Quaterniond::Identity().coeffs()).norm(),
      1e-15);
  const Eigen::Vector3d tiny(1e-18, -2e-18, 3e-18);
  EXPECT_LT((AngleAxisFromQuaternion(QuaternionFromAngleAxis(tiny)) - tiny).norm(), 1e-30);
  EXPECT_NEAR(GeodesicAngleRad(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity()), 0,
              1e-15);
  // q and -q are the same rotation.
  const Eigen::Quaterniond q = QuaternionFromAngleAxis(Eigen::Vector3d(0.3, -0.2, 0.1));
  Eigen::Quaterniond minus_q = q;
  minus_q.coeffs() = -q.coeffs();
  EXPECT_NEAR(GeodesicAngleRad(q, minus_q), 0, 1e-7);
  EXPECT_NEAR(DegToRad(180.0), kPi, 1e-15);
  EXPECT_NEAR(RadToDeg(kPi / 2), 90.0, 1e-12);
}

TEST(RotationTest, QuaternionProductAndRotationMatchEigen) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Quaterniond a = QuaternionFromAngleAxis(RandomAngleAxis(&rng, kPi));
    const Eigen::Quaterniond b = QuaternionFromAngleAxis(RandomAngleAxis(&rng, kPi));
    double qa[4], qb[4], qab[4];
    QuaternionToArray(a, qa);
    QuaternionToArray(b, qb);
    QuaternionProduct(qa, qb, qab);
    EXPECT_LT((ArrayToQuaternion(qab).coeffs() - (a * b).coeffs()).norm(), 1e-14);
    const Eigen::Vector3d p(normal(rng), normal(rng), normal(rng));
    Eigen::Vector3d rotated, rotated_aa;
    QuaternionRotatePoint(qa, p.data(), rotated.data());
    EXPECT_LT((rotated - a * p).norm(), 1e-13);
    const Eigen::Vector3d aa = AngleAxisFromQuaternion(a);
    AngleAxisRotatePoint(aa.data(), p.data(), rotated_aa.data());
    EXPECT_LT((rotated_aa - a * p).norm(), 1e-12);
  }
}

TEST(RotationTest, RigidComposeAndInverse) {
  std::mt19937 rng(4);
  const Rigid3d a(QuaternionFromAngleAxis(RandomAngleAxis(&rng, 3.0)), Eigen::Vector3d(1, 2, 3));
  const Rigid3d b(QuaternionFromAngleAxis(RandomAngleAxis(&rng, 3.0)), Eigen::Vector3d(-1, 0.5, 2));
  const Eigen::Vector3d p(0.3, -0.4, 0.5);
  EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-13);
  EXPECT_LT((a.Inverse() * (a * p) - p).norm(), 1e-13);
  EXPECT_LT((Rigid3d::FromMatrix(a.ToMatrix()).ToMatrix() - a.ToMatrix()).norm(), 1e-13);
}

// d/daa of R(aa) p, with Jets, against central differences; includes aa = 0 where
// the Taylor branch must give the exact derivative -[p]x.
TEST(RotationTest, JetDerivativesOfAngleAxisRotatePoint) {
  using Jet = ceres::Jet<double, 3>;
  const double p[3] = {0.4, -1.1, 0.7};
  for (const Eigen::Vector3d& aa : {Eigen::Vector3d(0.3, -0.8, 1.2), Eigen::Vector3d(0, 0, 0),
                                    Eigen::Vector3d(1e-9, 0, 0), Eigen::Vector3d(2.9, 0.4, -0.3)}) {
    Jet aa_jet[3], p_jet[3], out[3];
    for (int i = 0; i < 3; ++i) {
      aa_jet[i] = Jet(aa[i], i);
      p_jet[i] = Jet(p[i]);
    }
    AngleAxisRotatePoint(aa_jet, p_jet, out);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d plus = aa, minus = aa;
      plus[i] += h;
      minus[i] -= h;
      double out_plus[3], out_minus[3];
      AngleAxisRotatePoint(plus.data(), p, out_plus);
      AngleAxisRotatePoint(minus.data(), p, out_minus);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(out[k].v[i], (out_plus[k] - out_minus[k]) / (2 * h), 1e-6)
            << "aa " << aa.transpose() << " d out[" << k << "] / d aa[" << i << "]";
      }
    }
  }
}

TEST(RotationTest, JetDerivativesOfQuaternionChain) {
  // f(aa) = QuaternionRotatePoint(q0 * q(aa), p): the kind of expression FK builds.
  using Jet = ceres::Jet<double, 3>;
  const Eigen::Quaterniond q0 = QuaternionFromAngleAxis(Eigen::Vector3d(0.2, 0.5, -0.4));
  const double p[3] = {0.1, 0.25, -0.6};
  const Eigen::Vector3d aa(-0.4, 0.9, 0.15);
  auto f = [&](const auto* a, auto* out) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(a)>>;
    T q[4], q0t[4] = {T(q0.w()), T(q0.x()), T(q0.y()), T(q0.z())}, qq[4];
    AngleAxisToQuaternion(a, q);
    QuaternionProduct(q0t, q, qq);
    const T pt[3] = {T(p[0]), T(p[1]), T(p[2])};
    QuaternionRotatePoint(qq, pt, out);
  };
  Jet a[3], out[3];
  for (int i = 0; i < 3; ++i) a[i] = Jet(aa[i], i);
  f(a, out);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    double plus[3] = {aa[0], aa[1], aa[2]}, minus[3] = {aa[0], aa[1], aa[2]};
    plus[i] += h;
    minus[i] -= h;
    double op[3], om[3];
    f(plus, op);
    f(minus, om);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[k].v[i], (op[k] - om[k]) / (2 * h), 1e-7);
  }
  // And the Jet value equals the double evaluation.
  double value[3];
  f(aa.data(), value);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[k].a, value[k], 1e-15);
}

TEST(RotationTest, QuaternionToAngleAxisJetDerivative) {
  using Jet = ceres::Jet<double, 4>;
  const Eigen::Quaterniond q = QuaternionFromAngleAxis(Eigen::Vector3d(0.7, -0.3, 0.2));
  const double qa[4] = {q.w(), q.x(), q.y(), q.z()};
  Jet qj[4], aa[3];
  for (int i = 0; i < 4; ++i) qj[i] = Jet(qa[i], i);
  QuaternionToAngleAxis(qj, aa);
  const double h = 1e-7;
  for (int i = 0; i < 4; ++i) {
    double plus[4] = {qa[0], qa[1], qa[2], qa[3]}, minus[4] = {qa[0], qa[1], qa[2], qa[3]};
    plus[i] += h;
    minus[i] -= h;
    double ap[3], am[3];
    QuaternionToAngleAxis(plus, ap);
    QuaternionToAngleAxis(minus, am);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(aa[k].v[i], (ap[k] - am[k]) / (2 * h), 1e-6);
  }
}

}  // namespace
}  // namespace sfsat
