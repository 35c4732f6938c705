// Conversions between Eigen and Bullet (double precision build).
#pragma once

#include <LinearMath/btMatrix3x3.h>
#include <LinearMath/btQuaternion.h>
#include <LinearMath/btVector3.h>

#include "core/rotation.hpp"

namespace zerog {

inline btVector3 ToBt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Vec3 FromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
inline Quat FromBt(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }
inline btQuaternion ToBt(const Quat& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }

}  // namespace zerog
