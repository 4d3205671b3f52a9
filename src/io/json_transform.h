// The "transform" of a JSON scene's mesh shape or instance: one operation or an array of them
// ({"translate": v}, {"scale": s or v}, {"rotate": {"axis": v, "angle": degrees}},
// {"matrix": 16 numbers, row by row}), the first listed applied to the shape first.
#pragma once

#include "io/json_reader.h"
#include "io/pbrt/transform.h"

namespace pm {

/// The transform `v` describes. Throws pm::Error at the offending value for an unknown
/// operation, a wrong count of numbers, a zero rotation axis or scale, a matrix whose last row
/// is not 0 0 0 1, or a product that is singular or beyond float range.
pbrt::Transform jsonTransform(const JsonValue& v);

/// A rotation: {"axis": v, "angle": degrees}, or an array of them (the first applied first).
/// Throws pm::Error at the offending value for a zero axis or a malformed entry.
pbrt::Transform jsonRotation(const JsonValue& v);

}  // namespace pm
