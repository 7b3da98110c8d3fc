#include <mambosim/trajectory/reference_types.h>

#include <stdexcept>
#include <utility>

namespace mambosim {
namespace {

constexpr std::size_t kTypeCount = std::tuple_size_v<std::remove_const_t<decltype(kReferenceTypes)>>;
static_assert(kTypeCount == std::variant_size_v<ReferenceParams>);

/// The registration of alternative P (each struct is registered once, so P names its entry).
template <class P>
const ReferenceType<P>& EntryOf() {
  return std::get<ReferenceType<P>>(kReferenceTypes);
}

template <std::size_t... I>
ReferenceParams DefaultAt(std::size_t index, std::index_sequence<I...>) {
  ReferenceParams p;
  ((index == I ? (p.emplace<I>(), 0) : 0), ...);
  return p;
}

}  // namespace

const std::vector<const char*>& ReferenceTypeNames() {
  static const std::vector<const char*> names = std::apply(
      [](const auto&... type) { return std::vector<const char*>{type.name...}; }, kReferenceTypes);
  return names;
}

const char* ReferenceTypeDoc(std::size_t index) {
  static const std::vector<const char*> docs =
      std::apply([](const auto&... type) { return std::vector<const char*>{type.doc...}; }, kReferenceTypes);
  return docs.at(index);
}

const char* ReferenceTypeName(const ReferenceParams& p) {
  return std::visit([](const auto& alternative) { return EntryOf<std::decay_t<decltype(alternative)>>().name; }, p);
}

ReferenceParams DefaultReferenceParams(std::size_t index) {
  if (index >= kTypeCount) throw std::out_of_range("DefaultReferenceParams: no reference type " + std::to_string(index));
  return DefaultAt(index, std::make_index_sequence<kTypeCount>());
}

void VisitReferenceParams(Archive& a, ReferenceParams& p) {
  std::size_t index = p.index();
  a.Choice("type", index, ReferenceTypeNames(), true, {"", "the reference trajectory"});
  if (index != p.index()) p = DefaultReferenceParams(index);
  std::visit([&a](auto& alternative) { EntryOf<std::decay_t<decltype(alternative)>>().visit(a, alternative); }, p);
}

std::unique_ptr<Reference> MakeReference(const ReferenceParams& p) {
  return std::visit([](const auto& alternative) { return EntryOf<std::decay_t<decltype(alternative)>>().make(alternative); },
                    p);
}

}  // namespace mambosim
