// Two scenes that should hold the same surfaces (an instanced one and its hand-flattened copy):
// one ray's hits compared.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "scene/scene.h"

namespace pm::test {

/// The hits agree to float rounding (1e-3, relative 1e-4 of the test scenes' size): distance,
/// point, both normals as wound (not flipped toward the ray: a mirrored instance keeps its
/// facing) and the material's coefficients. `what` names the ray in a failure.
inline void expectSameHit(const Scene& a, const SurfaceHit& ha, const Scene& b,
                          const SurfaceHit& hb, const std::string& what) {
    EXPECT_NEAR(ha.t, hb.t, 1e-3f) << what;
    EXPECT_LT(length(ha.p - hb.p), 1e-3f) << what;
    EXPECT_LT(length(ha.ng - hb.ng), 1e-3f) << what;
    EXPECT_LT(length(ha.ns - hb.ns), 1e-3f) << what;
    const Material &ma = a.materials()[size_t(ha.material)],
                   &mb = b.materials()[size_t(hb.material)];
    ASSERT_EQ(ma.model.index(), mb.model.index()) << what;
    if (const JensenModel* ja = ma.jensen(), *jb = mb.jensen(); ja) {
        EXPECT_EQ(ja->diffuse.value, jb->diffuse.value) << what;
        EXPECT_EQ(ja->specular.value, jb->specular.value) << what;
        EXPECT_EQ(ja->transmission.value, jb->transmission.value) << what;
    }
    EXPECT_EQ(ha.emitter, hb.emitter) << what;
}

}  // namespace pm::test
