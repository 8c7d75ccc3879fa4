#pragma once
// The contact models a case can choose, by name ([[contacts]] model = "..."). A model is a
// struct with its name, its Params (doubles only, mixed once per material pair), its touch
// distance, whether given Params have rolling friction, its contact time for `talus check`,
// and its pure force function (hertz_mindlin.hpp is the example). The force loops are
// compiled for each model listed here and choose one once per call, never per contact.
//
// A new model: one header, one entry in this list, and its keys in the case-file reader
// (config/case_file.cpp, read_contact).

#include <array>
#include <cstddef>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>

#include "talus/contact/hertz_mindlin.hpp"
#include "talus/contact/hooke.hpp"

namespace talus::contact {

using Models = std::tuple<HertzMindlin, Hooke>;

template <class List>
struct ParamsOf;
template <class... M>
struct ParamsOf<std::tuple<M...>> {
  using type = std::variant<typename M::Params...>;
};
// One material pair's parameters, of whichever model it uses (in the order of Models).
using ModelParams = ParamsOf<Models>::type;

inline constexpr std::size_t kModelCount = std::tuple_size_v<Models>;

// The models' names, in the order of Models.
inline constexpr std::array<std::string_view, kModelCount> kModelNames =
    []<std::size_t... I>(std::index_sequence<I...>) {
  return std::array<std::string_view, kModelCount>{std::tuple_element_t<I, Models>::kName...};
}
(std::make_index_sequence<kModelCount>{});

// Calls f(Model{}) for the model at `index` in Models (an index past the list: the last), and
// returns what it returns.
template <std::size_t I = 0, class F>
decltype(auto) with_model(std::size_t index, F&& f) {
  if constexpr (I + 1 == kModelCount) {
    return f(std::tuple_element_t<I, Models>{});
  } else {
    if (index == I) return f(std::tuple_element_t<I, Models>{});
    return with_model<I + 1>(index, std::forward<F>(f));
  }
}

}  // namespace talus::contact
