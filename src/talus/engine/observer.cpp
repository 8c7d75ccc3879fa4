#include "talus/engine/observer.hpp"

#include <algorithm>
#include <vector>

namespace talus::engine {

void save_observers(core::ArchiveWriter& out, std::span<const Observer* const> observers) {
  out.section("observers");
  out.put<std::uint64_t>(observers.size());
  for (const Observer* o : observers) {
    core::ArchiveWriter state;
    o->trigger().save(state);
    state.put(o->time_origin());
    o->save(state);
    out.put_string(o->name());
    out.put_string(state.data());
  }
}

void restore_observers(core::ArchiveReader& in, std::span<Observer* const> observers) {
  in.expect_section("observers");
  const auto n = in.get<std::uint64_t>();
  std::vector<char> restored(observers.size(), 0);
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::string name = in.get_string();
    const std::string state = in.get_string();
    const auto it = std::find_if(observers.begin(), observers.end(),
                                 [&](const Observer* o) { return o->name() == name; });
    if (it == observers.end())
      throw core::ArchiveError("saved with the output '" + name.substr(0, 40) +
                               "', which this run does not have");
    const auto at = static_cast<std::size_t>(it - observers.begin());
    if (restored[at]) throw core::ArchiveError("the output '" + name + "' saved twice");
    core::ArchiveReader r(state);
    (*it)->trigger().restore(r);
    (*it)->set_time_origin(r.get<double>());
    (*it)->restore(r);
    if (!r.at_end()) throw core::ArchiveError("trailing data after the output '" + name + "'");
    restored[at] = 1;
  }
  for (std::size_t i = 0; i < observers.size(); ++i) {
    if (!restored[i])
      throw core::ArchiveError("no saved state for the output '" + observers[i]->name() + "'");
  }
}

}  // namespace talus::engine
