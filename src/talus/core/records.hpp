#pragma once
// Records of beads taken out of a run (a chute's exit, an outlet), each with a time and a bead
// id: a split run gathers every rank's and puts them in the order one process records them.

#include <algorithm>
#include <cstdint>
#include <unordered_set>
#include <vector>

namespace talus::core {

// In time order, ties by id.
template <class Record>
void sort_by_time(std::vector<Record>& records) {
  std::sort(records.begin(), records.end(), [](const Record& a, const Record& b) {
    return a.time != b.time ? a.time < b.time : a.id < b.id;
  });
}

// In time order, with only the first record of each bead (a bead recorded by two ranks, or
// kept by every rank from an earlier gather).
template <class Record>
void first_of_each_bead(std::vector<Record>& records) {
  sort_by_time(records);
  std::unordered_set<std::uint32_t> seen;
  std::erase_if(records, [&](const Record& r) { return !seen.insert(r.id).second; });
}

}  // namespace talus::core
