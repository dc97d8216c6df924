#include "acausim/engine/solve/SparseLuFactorization.h"

#include <klu.h>

#include <stdexcept>

namespace acausim {

static_assert(sizeof(long) == sizeof(SuiteSparse_long), "KLU's long interface takes the arrays as they are");

struct SparseLuFactorization::State {
  klu_l_common common;
  klu_l_symbolic* symbolic = nullptr;
  klu_l_numeric* numeric = nullptr;
  int n = 0;
  // The pattern in KLU's own index type (its interface takes non-const pointers).
  std::vector<SuiteSparse_long> columnStart, rowIndex;

  void release() {
    if (numeric) klu_l_free_numeric(&numeric, &common);
    if (symbolic) klu_l_free_symbolic(&symbolic, &common);
  }
};

SparseLuFactorization::SparseLuFactorization() : state_(std::make_unique<State>()) {
  klu_l_defaults(&state_->common);
  // Plain partial pivoting (the largest entry of the column), not KLU's default preference
  // for the diagonal (tol 0.001): initialization meets badly scaled matrices (a circuit's
  // conductances and capacitances six orders apart), where that preference costs digits.
  state_->common.tol = 1.0;
}

SparseLuFactorization::~SparseLuFactorization() { state_->release(); }

bool SparseLuFactorization::factor(int n, const std::vector<long>& columnStart, const std::vector<long>& rowIndex,
                                   const std::vector<double>& value) {
  State& s = *state_;
  s.release();
  s.n = n;
  s.columnStart.assign(columnStart.begin(), columnStart.end());
  s.rowIndex.assign(rowIndex.begin(), rowIndex.end());
  s.symbolic = klu_l_analyze(n, s.columnStart.data(), s.rowIndex.data(), &s.common);
  if (!s.symbolic) return false;
  s.numeric = klu_l_factor(s.columnStart.data(), s.rowIndex.data(), const_cast<double*>(value.data()), s.symbolic, &s.common);
  return s.numeric != nullptr && s.common.status == KLU_OK;
}

bool SparseLuFactorization::solve(std::vector<double>& rightHandSide) {
  State& s = *state_;
  if (!s.numeric || static_cast<int>(rightHandSide.size()) != s.n) throw std::logic_error("SparseLuFactorization::solve without a factorization of that size");
  return klu_l_solve(s.symbolic, s.numeric, s.n, 1, rightHandSide.data(), &s.common) != 0 && s.common.status == KLU_OK;
}

}  // namespace acausim
