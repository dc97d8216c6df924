#pragma once
// One LU factorization of a square sparse matrix by SuiteSparse KLU (Davis and Palamadai
// Natarajan, "Algorithm 907: KLU, a direct sparse solver for circuit simulation problems",
// ACM TOMS 37(3), 2010): block triangular form, AMD ordering of each block, partial
// pivoting. For the Newton steps of consistent initialization (engine/solve/Initialization),
// where Eigen's supernodal SparseLU, built for large matrices with dense blocks, took most
// of a chain's initialization: its analysis and factorization took about three times the
// instructions of KLU's on these matrices, whose blocks are a few unknowns each.
//
// The matrix is given in compressed columns (columnStart: n + 1 offsets, rowIndex and value:
// one per entry; rows within a column in any order, no duplicates).

#include <memory>
#include <vector>

namespace acausim {

class SparseLuFactorization {
 public:
  SparseLuFactorization();
  ~SparseLuFactorization();
  SparseLuFactorization(const SparseLuFactorization&) = delete;
  SparseLuFactorization& operator=(const SparseLuFactorization&) = delete;

  /// Orders and factors the n-by-n matrix; false when it is singular (or KLU fails), and
  /// then solve() must not be called.
  bool factor(int n, const std::vector<long>& columnStart, const std::vector<long>& rowIndex, const std::vector<double>& value);
  /// Overwrites `rightHandSide` (n values) with the solution of A x = rightHandSide; false
  /// when KLU reports a failure.
  bool solve(std::vector<double>& rightHandSide);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace acausim
