#pragma once
// A SUNDIALS linear solver (SUNLinearSolver, "direct" type) on SuiteSparse KLU that orders
// once and factors afresh for every new matrix.
//
// SUNDIALS' own KLU module (SUNLinSol_KLU) analyses the pattern once and then refactors
// every new matrix with the first factorization's pivot sequence. That fails for good when
// a pivot of the old sequence becomes exactly zero (a one-sided damper whose speed changed
// sign, a contact switching on): klu_refactor cannot pivot, every retry fails the same way
// and IDA shrinks the step without end. Re-initializing that module for every matrix avoids
// it but also repeats the fill-reducing ordering (BTF + COLAMD), which for the chain models
// costs more than the factorization itself. Here the ordering (klu_analyze) is done once per
// pattern and every setup calls klu_factor, which keeps the ordering and chooses its own
// pivots (threshold partial pivoting): the robustness of a fresh factorization at the cost
// of a numeric one.
//
// The matrix must be a CSC SUNSparseMatrix whose pattern stays fixed for the solver's life
// (IDA + acausim: one solver per integrator session, one pattern per state selection).

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace acausim {

/// A new solver (sized by the first matrix it sets up); free it with SUNLinSolFree.
/// Returns nullptr if memory cannot be allocated.
SUNLinearSolver makeKluLinearSolver(SUNContext context);

}  // namespace acausim
