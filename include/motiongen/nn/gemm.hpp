// Matrix products whose packing buffers live in a layer's workspace.
//
// Eigen's general matrix-matrix product packs blocks of both operands into scratch buffers. It
// puts them on the stack while each fits EIGEN_STACK_ALLOCATION_LIMIT (128 KiB by default) and
// calls malloc otherwise: a float 256 -> 256 Linear at batch 256 made four mallocs per forward and
// backward pass that way. GemmBuffers sizes Eigen's blocking for one product shape once, when the
// workspace is made, and owns its buffers; products of that shape then run Eigen's own kernel
// (internal::general_matrix_matrix_product, the routine behind `C.noalias() += A * B`) on them.
// Shapes whose buffers fit the stack keep the plain Eigen expression, which is allocation-free
// there and also takes Eigen's coefficient-wise and matrix-vector paths for small products.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::nn {

template <class S>
class GemmBuffers {
 public:
  GemmBuffers() = default;

  /// Buffers for C (rows x cols) += A (rows x depth) B (depth x cols).
  GemmBuffers(Index rows, Index cols, Index depth) {
    check(rows >= 0 && cols >= 0 && depth >= 0, "GemmBuffers: negative product shape ", rows, "x", cols, "x", depth);
    if (rows == 0 || cols == 0 || depth == 0) return;
    auto blocking = std::make_unique<Blocking>(rows, cols, depth, 1, true);
    const auto bytes = [](Index n) { return static_cast<std::size_t>(n) * sizeof(S); };
    const bool a_on_heap = bytes(blocking->mc() * blocking->kc()) > EIGEN_STACK_ALLOCATION_LIMIT;
    const bool b_on_heap = bytes(blocking->kc() * blocking->nc()) > EIGEN_STACK_ALLOCATION_LIMIT;
    // Eigen would take its GEMM path here (not GEMV or the coefficient-based product) and heap
    // buffers: own them.
    if ((a_on_heap || b_on_heap) && rows > 1 && cols > 1) {
      blocking->allocateAll();
      blocking_ = std::move(blocking);
    }
  }

  /// Whether products run on the owned buffers (false: the shape needs no heap in Eigen's own path).
  [[nodiscard]] bool owns_buffers() const { return blocking_ != nullptr; }

  /// C = A B (the same operand rules as accumulate).
  template <class DA, class DB, class DC>
  void assign(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, const Eigen::MatrixBase<DC>& C_) const {
    auto& C = const_cast<Eigen::MatrixBase<DC>&>(C_).derived();
    if (!blocking_) {
      C.noalias() = A.derived() * B.derived();
      return;
    }
    C.setZero();
    accumulate(A, B, C_);
  }

  /// C += alpha A B. A and B are column-major matrices, maps, refs or blocks, or transposes of
  /// them; C is column-major with unit inner stride. Allocation-free once the buffers exist.
  template <class DA, class DB, class DC>
  void accumulate(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, const Eigen::MatrixBase<DC>& C_,
                  S alpha = S(1)) const {
    auto& C = const_cast<Eigen::MatrixBase<DC>&>(C_).derived();  // Eigen's idiom for writable temporaries
    if (!blocking_) {
      C.noalias() += alpha * A.derived() * B.derived();
      return;
    }
    constexpr int kA = (int(DA::Flags) & Eigen::RowMajorBit) ? Eigen::RowMajor : Eigen::ColMajor;
    constexpr int kB = (int(DB::Flags) & Eigen::RowMajorBit) ? Eigen::RowMajor : Eigen::ColMajor;
    static_assert(!(int(DC::Flags) & Eigen::RowMajorBit), "GemmBuffers: the result must be column-major");
    check(A.cols() == B.rows() && C.rows() == A.rows() && C.cols() == B.cols(), "GemmBuffers::accumulate: ",
          C.rows(), "x", C.cols(), " += ", A.rows(), "x", A.cols(), " * ", B.rows(), "x", B.cols(), " does not match");
    check(A.derived().innerStride() == 1 && B.derived().innerStride() == 1 && C.innerStride() == 1,
          "GemmBuffers::accumulate: operands need unit inner stride");
    Eigen::internal::general_matrix_matrix_product<Index, S, kA, false, S, kB, false, Eigen::ColMajor, 1>::run(
        C.rows(), C.cols(), A.cols(), A.derived().data(), A.derived().outerStride(), B.derived().data(),
        B.derived().outerStride(), C.data(), 1, C.outerStride(), alpha, *blocking_);
  }

 private:
  using Blocking = Eigen::internal::gemm_blocking_space<Eigen::ColMajor, S, S, Eigen::Dynamic, Eigen::Dynamic,
                                                        Eigen::Dynamic, 1, false>;
  std::unique_ptr<Blocking> blocking_;  // a unique_ptr: Eigen's blocking object must not be copied
};

}  // namespace motiongen::nn
