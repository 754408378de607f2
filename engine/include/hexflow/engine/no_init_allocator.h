/// An allocator for big arrays that are filled in parallel right after they are sized: sizing
/// leaves the elements as allocated instead of value-initializing them one after the other, so
/// the pages are first touched (and zeroed by the kernel) by the threads that fill them.
#pragma once
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace hexflow {

template <class T>
struct NoInitAllocator : std::allocator<T> {
  // Scalars and plain aggregates only: their objects begin with the allocation (implicit
  // lifetime), so assigning to an element that no constructor ran on is well defined.
  static_assert((std::is_scalar_v<T> || std::is_aggregate_v<T>) && std::is_trivially_copyable_v<T> &&
                std::is_trivially_destructible_v<T>);

  using value_type = T;
  NoInitAllocator() = default;
  template <class U>
  NoInitAllocator(const NoInitAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };

  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) != 0) ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T, class U>
bool operator==(const NoInitAllocator<T>&, const NoInitAllocator<U>&) noexcept {
  return true;
}

template <class T>
using NoInitVector = std::vector<T, NoInitAllocator<T>>;

}  // namespace hexflow
