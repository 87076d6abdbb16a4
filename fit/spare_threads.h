// Threads that a fit's workers hand over when they run out of work, for a Jacobian's
// second chunk of directions (fit/experiment_cost.h). A multi-start runs one start per
// thread, each solve on one thread; without this, the core whose worker finished its
// last start idles while the other works through the longest one. Borrowing never
// changes a result: the two chunks give the same Jacobian, bit for bit, as one pass.
#pragma once

#include <atomic>
#include <utility>

namespace cablefit {

class SpareThreads {
 public:
  // A borrowed thread, given back when the loan ends.
  class Loan {
   public:
    Loan() = default;
    explicit Loan(SpareThreads* lender) : lender_(lender) {}
    Loan(Loan&& other) noexcept : lender_(other.lender_) { other.lender_ = nullptr; }
    Loan& operator=(Loan&& other) noexcept {
      std::swap(lender_, other.lender_);
      return *this;
    }
    Loan(const Loan&) = delete;
    Loan& operator=(const Loan&) = delete;
    ~Loan() {
      if (lender_ != nullptr) lender_->Give();
    }
    explicit operator bool() const { return lender_ != nullptr; }

   private:
    SpareThreads* lender_ = nullptr;
  };

  // A worker with nothing left to do offers its thread.
  void Give() { count_.fetch_add(1, std::memory_order_release); }
  // One thread if one is spare, else an empty loan.
  Loan Borrow() {
    int n = count_.load(std::memory_order_acquire);
    while (n > 0)
      if (count_.compare_exchange_weak(n, n - 1, std::memory_order_acq_rel)) return Loan(this);
    return Loan();
  }
  // Once the workers are done and every loan has ended: n threads are spare from now on.
  void Reset(int n) { count_.store(n, std::memory_order_release); }
  int spare() const { return count_.load(std::memory_order_acquire); }

 private:
  std::atomic<int> count_{0};
};

}  // namespace cablefit
