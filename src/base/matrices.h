// The lecture's matrices that need nothing but numbers: E2-E4 build a model's transform, E7 and
// E8 carry its normals. The scene's own matrices (E5, E6, E10) are in scene/transforms.h.
#pragma once
#include "base/vec.h"

namespace pt {

dmat4 translation(dvec3 t);                 // E2
dmat4 scaling(dvec3 s);                     // E3
dmat4 rotation(char axis, double degrees);  // E4, axis 'x', 'y' or 'z'

// E8: the inverse of a 3x3 matrix from cross products of its columns, and E7's normal matrix.
dmat3 inverse_by_cross_products(const dmat3& m);
dmat3 normal_matrix(const dmat4& m);  // (M3^-1)^T

}  // namespace pt
