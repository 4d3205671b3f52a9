// The processes of one render (MPI ranks, or this process alone) and the few collective
// operations the renderer needs between them. The renderer calls this interface, never MPI:
// the plain build has no MPI at all, and a single process is the cluster of size 1.
// Every operation is collective: all ranks call it, in the same order, with the same sizes
// where a size is asked for.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace pm {

class Cluster {
  public:
    virtual ~Cluster() = default;

    virtual int rank() const = 0;
    virtual int size() const = 0;
    /// Rank 0 alone writes files and prints progress.
    bool isRoot() const { return rank() == 0; }

    /// Every rank's `local` bytes, concatenated in rank order, on every rank (MPI_Allgatherv).
    /// `elementSize` divides every rank's byte count: counts travel in elements.
    virtual std::vector<std::byte> allgather(std::span<const std::byte> local,
                                             size_t elementSize) const = 0;
    /// Element-wise sums over the ranks, on every rank (MPI_Allreduce). Integer sums are exact,
    /// so the result does not depend on the order the ranks' values are added in.
    virtual void allreduceSum(std::span<int64_t> values) const = 0;
    /// Element-wise maximum over the ranks, on every rank.
    virtual void allreduceMax(std::span<double> values) const = 0;
    /// Element-wise sums over the ranks, into rank 0's `values` (MPI_Reduce); the other ranks'
    /// values are left unspecified.
    virtual void reduceSumToRoot(std::span<float> values) const = 0;
    /// Ends every rank at once, after printing `message` on stderr: for an error on one rank
    /// while the others may be waiting in a collective (MPI_Abort). A single process returns
    /// (its caller reports the error the ordinary way).
    virtual void abort(const std::string& message) const = 0;
};

/// This process alone: every collective is the identity.
class LocalCluster final : public Cluster {
  public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    std::vector<std::byte> allgather(std::span<const std::byte> local, size_t) const override {
        return {local.begin(), local.end()};
    }
    void allreduceSum(std::span<int64_t>) const override {}
    void allreduceMax(std::span<double>) const override {}
    void reduceSumToRoot(std::span<float>) const override {}
    void abort(const std::string&) const override {}
};

/// The cluster this process belongs to: the MPI ranks when the build has PHOTONMAP_MPI and an
/// MPI launcher (mpirun) started the process, else this process alone. MPI is initialised
/// here and finalised when the returned object is destroyed; call once, from main.
std::unique_ptr<Cluster> joinCluster(int& argc, char**& argv);

/// allgather() of trivially copyable values.
template <typename T>
std::vector<T> allgather(const Cluster& cluster, const std::vector<T>& local) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<std::byte> bytes = cluster.allgather(std::as_bytes(std::span(local)), sizeof(T));
    std::vector<T> all(bytes.size() / sizeof(T));
    if (!all.empty()) std::memcpy(all.data(), bytes.data(), bytes.size());
    return all;
}

/// Every rank's text, in rank order, on every rank.
std::vector<std::string> allgatherText(const Cluster& cluster, const std::string& text);

/// The contiguous share [begin, end) of `n` work items that rank r of `ranks` takes: ranks in
/// order cover 0..n, shares differ by at most one item.
struct Share {
    size_t begin, end;
};
inline Share shareOf(size_t n, int rank, int ranks) {
    const auto r = static_cast<size_t>(rank), k = static_cast<size_t>(ranks);
    return {n * r / k, n * (r + 1) / k};
}

}  // namespace pm
