// For testing the fault handling only (photonmap's hidden --fail-rank / --fail-at options): a
// cluster that makes one rank fail instead of entering its k-th collective, as a rank that
// throws midway (out of memory, a bad write) would, while the others wait in that collective.
#pragma once

#include <string>

#include "core/error.h"
#include "distributed/cluster.h"

namespace pm {

class FaultInjectingCluster final : public Cluster {
  public:
    /// Rank `failRank` throws pm::Error at its `failAt`-th collective (counted from 1).
    FaultInjectingCluster(const Cluster& inner, int failRank, int failAt)
        : inner_(inner), failRank_(failRank), failAt_(failAt) {}

    int rank() const override { return inner_.rank(); }
    int size() const override { return inner_.size(); }
    std::vector<std::byte> allgather(std::span<const std::byte> local,
                                     size_t elementSize) const override {
        count();
        return inner_.allgather(local, elementSize);
    }
    void allreduceSum(std::span<int64_t> values) const override {
        count();
        inner_.allreduceSum(values);
    }
    void allreduceMax(std::span<double> values) const override {
        count();
        inner_.allreduceMax(values);
    }
    void reduceSumToRoot(std::span<float> values) const override {
        count();
        inner_.reduceSumToRoot(values);
    }
    void abort(const std::string& message) const override { inner_.abort(message); }

  private:
    void count() const {
        if (++calls_ == failAt_ && rank() == failRank_)
            throw Error("failure injected for testing at collective " + std::to_string(failAt_) +
                        " (--fail-at)");
    }

    const Cluster& inner_;
    int failRank_, failAt_;
    mutable int calls_ = 0;
};

}  // namespace pm
