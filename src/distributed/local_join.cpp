// joinCluster() of the plain build (PHOTONMAP_MPI off): this process alone.
#include "distributed/cluster.h"

namespace pm {

std::unique_ptr<Cluster> joinCluster(int&, char**&) { return std::make_unique<LocalCluster>(); }

}  // namespace pm
