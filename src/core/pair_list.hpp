#pragma once
// The pair list of a State, with an identity: every change to the list gives it a new id (one
// process-wide counter), and a copy keeps the id of what it copied. Two lists with the same id
// hold the same pairs, so whatever was built for a list (its per-disk index, src/core/
// pair_index.hpp) is known to be current by comparing one integer: the pair loop never sums
// with an index built for other pairs, and pays O(1) per evaluation to know it.
#include <atomic>
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace granudiff {

// One listed pair, i < j.
struct Pair {
  std::int32_t i, j;
};

class PairList {
public:
  PairList() = default;
  PairList(std::vector<Pair> pairs) : pairs_(std::move(pairs)), id_(next_id()) {}
  PairList(std::initializer_list<Pair> pairs) : pairs_(pairs), id_(next_id()) {}
  PairList(const PairList&) = default;
  PairList& operator=(const PairList&) = default;
  // A moved-from list is empty and gets an id of its own (it no longer holds what the id named).
  PairList(PairList&& other) noexcept : pairs_(std::move(other.pairs_)), id_(other.id_) {
    other.pairs_.clear();
    other.id_ = next_id();
  }
  PairList& operator=(PairList&& other) noexcept {
    if (this != &other) {
      pairs_ = std::move(other.pairs_);
      id_ = other.id_;
      other.pairs_.clear();
      other.id_ = next_id();
    }
    return *this;
  }
  PairList& operator=(std::vector<Pair> pairs) {
    pairs_ = std::move(pairs);
    id_ = next_id();
    return *this;
  }

  // Changes (each gives a new id).
  // Takes `pairs` as the list and returns the vector of the list it replaces (its buffer, for
  // a caller that reuses it).
  std::vector<Pair> exchange(std::vector<Pair> pairs) {
    pairs_.swap(pairs);
    id_ = next_id();
    return pairs;
  }
  void push_back(const Pair& p) {
    pairs_.push_back(p);
    id_ = next_id();
  }
  void clear() {
    pairs_.clear();
    id_ = next_id();
  }
  void reserve(std::size_t n) { pairs_.reserve(n); }

  // Read access only: no reference into the list can change it behind the id.
  std::size_t size() const { return pairs_.size(); }
  bool empty() const { return pairs_.empty(); }
  const Pair* data() const { return pairs_.data(); }
  const Pair& operator[](std::size_t k) const { return pairs_[k]; }
  const Pair& at(std::size_t k) const { return pairs_.at(k); }
  const Pair& front() const { return pairs_.front(); }
  const Pair& back() const { return pairs_.back(); }
  std::vector<Pair>::const_iterator begin() const { return pairs_.begin(); }
  std::vector<Pair>::const_iterator end() const { return pairs_.end(); }
  const std::vector<Pair>& list() const { return pairs_; }
  operator const std::vector<Pair>&() const { return pairs_; }
  std::uint64_t id() const { return id_; }

private:
  static std::uint64_t next_id() {
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
  }
  std::vector<Pair> pairs_;
  std::uint64_t id_ = 0; // 0: the empty list never changed
};

} // namespace granudiff
