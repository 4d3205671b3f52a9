#include "distributed/agreement.h"

#include <map>
#include <vector>

namespace pm {

std::vector<std::string> allgatherText(const Cluster& cluster, const std::string& text) {
    const std::vector<int64_t> lengths =
        allgather(cluster, std::vector<int64_t>{static_cast<int64_t>(text.size())});
    const std::vector<char> chars = allgather(cluster, std::vector<char>(text.begin(), text.end()));
    std::vector<std::string> texts;
    size_t at = 0;
    for (int64_t l : lengths) {
        texts.emplace_back(chars.data() + at, static_cast<size_t>(l));
        at += static_cast<size_t>(l);
    }
    return texts;
}

void agree(const Cluster& cluster, const std::string& error) {
    const std::vector<std::string> errors = allgatherText(cluster, error);
    // The failed ranks, grouped by reason (a scene file every rank fails to parse is one line).
    std::map<std::string, std::vector<int>> ranksBy;
    for (size_t r = 0; r < errors.size(); ++r)
        if (!errors[r].empty()) ranksBy[errors[r]].push_back(static_cast<int>(r));
    if (ranksBy.empty()) return;
    if (!cluster.isRoot()) throw ClusterStopped("stopped: rank 0 reports the failure");
    std::string message;
    for (const auto& [reason, ranks] : ranksBy) {
        if (!message.empty()) message += "\n";
        message += ranks.size() == 1 ? "rank " : "ranks ";
        for (size_t i = 0; i < ranks.size(); ++i)
            message += (i ? ", " : "") + std::to_string(ranks[i]);
        message += " of " + std::to_string(cluster.size()) + ": " + reason;
    }
    throw ClusterFailure(message);
}

}  // namespace pm
