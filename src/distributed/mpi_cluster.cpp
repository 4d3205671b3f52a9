// The MPI ranks of MPI_COMM_WORLD (built with PHOTONMAP_MPI only). MPI is called from the main
// thread alone (MPI_THREAD_FUNNELED): TBB's workers never communicate.
#include <mpi.h>

#include <climits>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "distributed/cluster.h"

namespace pm {
namespace {

void check(int code, const char* what) {
    if (code == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    throw Error(std::string("MPI: ") + what + ": " + std::string(text, length));
}

int intCount(size_t n, const char* what) {
    if (n > static_cast<size_t>(INT_MAX))
        throw Error(std::string("MPI: ") + what + ": more than 2^31 elements in one message");
    return static_cast<int>(n);
}

/// Displacements of `counts` laid end to end.
std::vector<int> displacements(const std::vector<int>& counts) {
    std::vector<int> d(counts.size(), 0);
    int64_t at = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        d[i] = intCount(static_cast<size_t>(at), "allgather");
        at += counts[i];
    }
    intCount(static_cast<size_t>(at), "allgather");
    return d;
}

class MpiCluster final : public Cluster {
  public:
    MpiCluster(int& argc, char**& argv) {
        int provided = 0;
        MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
        // Errors come back as codes (check() turns them into pm::Error) instead of aborting.
        MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
    }
    ~MpiCluster() override { MPI_Finalize(); }
    MpiCluster(const MpiCluster&) = delete;
    MpiCluster& operator=(const MpiCluster&) = delete;

    int rank() const override { return rank_; }
    int size() const override { return size_; }

    std::vector<std::byte> allgather(std::span<const std::byte> local,
                                     size_t elementSize) const override {
        // Counts in elements of a contiguous type: 2^31 photons per rank, not 2^31 bytes.
        MPI_Datatype type;
        check(MPI_Type_contiguous(intCount(elementSize, "allgather"), MPI_BYTE, &type),
              "allgather");
        MPI_Type_commit(&type);
        const int mine = intCount(local.size() / elementSize, "allgather");
        std::vector<int> counts(static_cast<size_t>(size_));
        std::vector<std::byte> all;
        try {
            check(MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
                  "allgather");
            const std::vector<int> at = displacements(counts);
            size_t total = 0;
            for (int c : counts) total += static_cast<size_t>(c);
            all.resize(total * elementSize);
            check(MPI_Allgatherv(local.data(), mine, type, all.data(), counts.data(), at.data(),
                                 type, MPI_COMM_WORLD),
                  "allgather");
        } catch (...) {
            MPI_Type_free(&type);
            throw;
        }
        MPI_Type_free(&type);
        return all;
    }

    void allreduceSum(std::span<int64_t> values) const override {
        check(MPI_Allreduce(MPI_IN_PLACE, values.data(), intCount(values.size(), "allreduce"),
                            MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD),
              "allreduce");
    }

    void allreduceMax(std::span<double> values) const override {
        check(MPI_Allreduce(MPI_IN_PLACE, values.data(), intCount(values.size(), "allreduce"),
                            MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD),
              "allreduce");
    }

    void reduceSumToRoot(std::span<float> values) const override {
        const int n = intCount(values.size(), "reduce");
        if (rank_ == 0)
            check(MPI_Reduce(MPI_IN_PLACE, values.data(), n, MPI_FLOAT, MPI_SUM, 0, MPI_COMM_WORLD),
                  "reduce");
        else
            check(MPI_Reduce(values.data(), nullptr, n, MPI_FLOAT, MPI_SUM, 0, MPI_COMM_WORLD),
                  "reduce");
    }

    void abort(const std::string& message) const override {
        std::fprintf(stderr, "%s\n", message.c_str());
        std::fflush(stderr);
        MPI_Abort(MPI_COMM_WORLD, 1);
        std::_Exit(1);  // MPI_Abort does not return; should it, this rank still ends
    }

  private:
    int rank_ = 0, size_ = 1;
};

/// True when an MPI launcher started this process (Open MPI's mpirun, Hydra, PMIx). Without
/// one, MPI_Init would start a singleton run time (close to a second): a plain invocation of an
/// MPI build runs as one process without it.
bool launchedByMpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
        if (std::getenv(v)) return true;
    return false;
}

}  // namespace

std::unique_ptr<Cluster> joinCluster(int& argc, char**& argv) {
    if (!launchedByMpi()) return std::make_unique<LocalCluster>();
    return std::make_unique<MpiCluster>(argc, argv);
}

}  // namespace pm
