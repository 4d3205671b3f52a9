// The MPI tests' cluster: every rank of the mpirun job runs the same tests (tests/mpi_main.cpp).
#pragma once

#include "distributed/cluster.h"

namespace pm::test {

/// The ranks of this test job (set by main before the tests run).
const Cluster& cluster();

}  // namespace pm::test
