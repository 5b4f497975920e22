#pragma once
/// \file
/// The one "compute once" rule of seqsim: a product is identified by its type and a key that its
/// options produce, made once however many callers ask for it, from any thread.
///
/// Waiting callers help with the maker's parallel work (tbb::collaborative_call_once) instead
/// of blocking, so a TBB task that asks for a product while another task on the same thread is
/// making it cannot deadlock. A maker's exception is stored and rethrown to every caller of that
/// product: makers are deterministic, so a retry would fail the same way at the same cost.
/// Used per frame (FrameContext::product) and per run (RunContext::product).

#include <tbb/collaborative_call_once.h>

#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>
#include <utility>
#include <vector>

namespace seqsim {

class ProductCache {
 public:
  /// The product of type T for \p key, made by \p make() (returning a T) on first request.
  template <class T, class Make>
  const T& get(const std::string& key, Make&& make) const {
    std::shared_ptr<Slot> slot;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& entry = slots_[{std::type_index(typeid(T)), key}];
      if (!entry) entry = std::make_shared<Slot>();
      slot = entry;
    }
    tbb::collaborative_call_once(slot->once, [&] {
      try {
        slot->value = std::make_shared<const T>(make());
      } catch (...) {
        slot->error = std::current_exception();
      }
    });
    if (slot->error) std::rethrow_exception(slot->error);
    return *static_cast<const T*>(slot->value.get());
  }

  /// The products of type T made so far (not those whose maker threw), with their keys, in key
  /// order. Call when no product is being made.
  template <class T>
  std::vector<std::pair<std::string, std::shared_ptr<const T>>> made() const {
    std::vector<std::pair<std::string, std::shared_ptr<const T>>> products;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, slot] : slots_)
      if (id.first == std::type_index(typeid(T)) && slot->value)
        products.emplace_back(id.second, std::static_pointer_cast<const T>(slot->value));
    return products;
  }

  /// Makes \p value the product of type T for \p key, as if make() had returned it; a product
  /// made before is kept (makers are deterministic: it is the same).
  template <class T>
  void provide(const std::string& key, T value) const {
    get<T>(key, [&]() -> T { return std::move(value); });
  }

 private:
  struct Slot {
    tbb::collaborative_once_flag once;
    std::shared_ptr<const void> value;
    std::exception_ptr error;
  };
  mutable std::mutex mutex_;
  mutable std::map<std::pair<std::type_index, std::string>, std::shared_ptr<Slot>> slots_;
};

}  // namespace seqsim
