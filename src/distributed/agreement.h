// Stopping all ranks together when some fail at a point they all reach (loading the scene,
// planning the render): one message, from rank 0, naming the ranks that failed and why.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "distributed/cluster.h"

namespace pm {

/// Thrown on the ranks other than 0 when an agreement failed: rank 0 reports the failure, the
/// others end quietly with the same exit code.
struct ClusterStopped : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Thrown on rank 0 when an agreement failed: all ranks are stopping, this reports why.
struct ClusterFailure : Error {
    using Error::Error;
};

/// Collective: `error` is this rank's failure, empty for none. If any rank failed, throws on
/// every rank: on rank 0 a ClusterFailure "rank R of N: <reason>" (one line per distinct
/// reason), on the others ClusterStopped.
void agree(const Cluster& cluster, const std::string& error);

/// Runs step(), then agree()s on whether it threw. In a single process step()'s exception
/// passes through unchanged.
template <typename Step>
void agreeOn(const Cluster& cluster, Step&& step) {
    if (cluster.size() == 1) {
        step();
        return;
    }
    std::string error;
    try {
        step();
    } catch (const std::exception& e) {
        error = *e.what() ? e.what() : "unknown error";
    }
    agree(cluster, error);
}

}  // namespace pm
