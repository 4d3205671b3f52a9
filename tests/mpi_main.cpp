// main of photonmap_mpi_tests: joins the MPI job, then runs the tests on every rank (a test
// failing on any rank fails the job's exit code).
#include <gtest/gtest.h>

#include "mpi_test_cluster.h"

namespace pm::test {
namespace {
const Cluster* gCluster = nullptr;
}
const Cluster& cluster() { return *gCluster; }
}  // namespace pm::test

int main(int argc, char** argv) {
    const std::unique_ptr<pm::Cluster> cluster = pm::joinCluster(argc, argv);
    pm::test::gCluster = cluster.get();
    // Rank 0 prints the progress; the others only their failures.
    if (!cluster->isRoot()) GTEST_FLAG_SET(brief, true);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
