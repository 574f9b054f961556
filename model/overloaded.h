#pragma once
/// @file
/// `std::visit(Overloaded{[](const Sphere&) {...}, [](const Box&) {...}}, shape)`: one lambda per
/// alternative of a variant.

namespace model {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace model
