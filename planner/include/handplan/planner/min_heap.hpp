// A fixed-capacity binary min-heap of items 0..Capacity-1 keyed by doubles,
// with decrease-key (an index from item to heap slot). Each item is in the
// heap at most once, so Capacity items always fit; push() returns false only
// for an item outside 0..Capacity-1. Ties are broken by the smaller item, so
// the pop order is fully determined by the keys and items.
#pragma once

#include <array>
#include <cstdint>

namespace handplan {

template <int Capacity>
class IndexedMinHeap {
  static_assert(Capacity > 0, "heap capacity must be positive");

 public:
  struct Entry {
    double key;
    std::int32_t item;
  };

  IndexedMinHeap() noexcept { reset(Capacity); }

  // Empties the heap and forgets items 0..item_count-1 (the only ones used
  // since the last reset). O(item_count).
  void reset(int item_count) noexcept {
    if (item_count > Capacity) item_count = Capacity;
    for (int i = 0; i < item_count; ++i) slot_[static_cast<std::size_t>(i)] = -1;
    size_ = 0;
  }

  bool empty() const noexcept { return size_ == 0; }
  int size() const noexcept { return size_; }
  static constexpr int capacity() noexcept { return Capacity; }
  bool contains(std::int32_t item) const noexcept { return in_range(item) && slot_[idx(item)] >= 0; }
  double key_of(std::int32_t item) const noexcept { return heap_[idx(slot_[idx(item)])].key; }

  // Inserts `item` with `key`, or lowers its key if it is already in the
  // heap and `key` is smaller (a larger key leaves it unchanged).
  bool push(std::int32_t item, double key) noexcept {
    if (!in_range(item)) return false;
    int s = slot_[idx(item)];
    if (s < 0) {
      if (size_ >= Capacity) return false;  // unreachable: each item once
      s = size_++;
      heap_[idx(s)] = Entry{key, item};
      slot_[idx(item)] = s;
    } else if (less(Entry{key, item}, heap_[idx(s)])) {
      heap_[idx(s)].key = key;
    } else {
      return true;
    }
    sift_up(s);
    return true;
  }

  // Removes and returns the smallest entry; the heap must not be empty.
  Entry pop() noexcept {
    const Entry top = heap_[0];
    slot_[idx(top.item)] = -1;
    --size_;
    if (size_ > 0) {
      heap_[0] = heap_[idx(size_)];
      slot_[idx(heap_[0].item)] = 0;
      sift_down(0);
    }
    return top;
  }

 private:
  static constexpr std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }
  static constexpr bool in_range(std::int32_t item) noexcept { return item >= 0 && item < Capacity; }
  static bool less(const Entry& a, const Entry& b) noexcept {
    return a.key < b.key || (a.key == b.key && a.item < b.item);
  }
  void place(int s, const Entry& e) noexcept {
    heap_[idx(s)] = e;
    slot_[idx(e.item)] = s;
  }
  void sift_up(int s) noexcept {
    const Entry e = heap_[idx(s)];
    while (s > 0) {
      const int parent = (s - 1) / 2;
      if (!less(e, heap_[idx(parent)])) break;
      place(s, heap_[idx(parent)]);
      s = parent;
    }
    place(s, e);
  }
  void sift_down(int s) noexcept {
    const Entry e = heap_[idx(s)];
    for (;;) {
      int child = 2 * s + 1;
      if (child >= size_) break;
      if (child + 1 < size_ && less(heap_[idx(child + 1)], heap_[idx(child)])) ++child;
      if (!less(heap_[idx(child)], e)) break;
      place(s, heap_[idx(child)]);
      s = child;
    }
    place(s, e);
  }

  std::array<Entry, Capacity> heap_{};
  std::array<std::int32_t, Capacity> slot_{};
  int size_ = 0;
};

}  // namespace handplan
