// Templated forward kinematics of a joint chain, for double and ceres::Jet.
//
// One link of a chain maps the child's frame into the parent's:
//   parent_from_child = parent_from_child_rest * R(local)
// where R(local) is given as angle-axis (radians) in the child's rest frame.
// Rigid transforms are passed as raw arrays: quaternion [w, x, y, z] + translation.
#pragma once

#include "core/geometry/rotation.h"

namespace sfsat {

template <typename T>
struct RigidArray {
  T q[4];  // [w, x, y, z]
  T t[3];
};

// out = a * b
template <typename T>
RigidArray<T> ComposeRigid(const RigidArray<T>& a, const RigidArray<T>& b) {
  RigidArray<T> out;
  QuaternionProduct(a.q, b.q, out.q);
  T rt[3];
  QuaternionRotatePoint(a.q, b.t, rt);
  for (int i = 0; i < 3; ++i) out.t[i] = rt[i] + a.t[i];
  return out;
}

template <typename T>
void TransformPoint(const RigidArray<T>& a, const T p[3], T out[3]) {
  QuaternionRotatePoint(a.q, p, out);
  for (int i = 0; i < 3; ++i) out[i] += a.t[i];
}

template <typename T>
RigidArray<T> InverseRigid(const RigidArray<T>& a) {
  RigidArray<T> out;
  out.q[0] = a.q[0];
  out.q[1] = -a.q[1];
  out.q[2] = -a.q[2];
  out.q[3] = -a.q[3];
  T rt[3];
  QuaternionRotatePoint(out.q, a.t, rt);
  for (int i = 0; i < 3; ++i) out.t[i] = -rt[i];
  return out;
}

// A rigid transform from angle-axis rotation (radians) and translation.
template <typename T>
RigidArray<T> RigidFromAngleAxis(const T aa[3], const T t[3]) {
  RigidArray<T> out;
  AngleAxisToQuaternion(aa, out.q);
  for (int i = 0; i < 3; ++i) out.t[i] = t[i];
  return out;
}

// Lifts a double transform into scalar T (e.g. Jet with zero derivative).
template <typename T>
RigidArray<T> CastRigid(const RigidArray<double>& a) {
  RigidArray<T> out;
  for (int i = 0; i < 4; ++i) out.q[i] = T(a.q[i]);
  for (int i = 0; i < 3; ++i) out.t[i] = T(a.t[i]);
  return out;
}

// parent_from_child = parent_from_child_rest * R(aa)
template <typename T>
RigidArray<T> ChainLink(const RigidArray<double>& parent_from_child_rest, const T local_aa[3]) {
  RigidArray<T> rot;
  AngleAxisToQuaternion(local_aa, rot.q);
  rot.t[0] = rot.t[1] = rot.t[2] = T(0.0);
  return ComposeRigid(CastRigid<T>(parent_from_child_rest), rot);
}

}  // namespace sfsat
