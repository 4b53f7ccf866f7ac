// The allocation-free claims of the training loop's parts (optimizer steps, mini-batches, batch
// packing, losses), checked with the C-allocator counter. Forward and backward of every layer kind
// are checked in test_layers, test_lti and test_models.
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "motiongen/nn/loss.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/training.hpp"

namespace motiongen::nn {
namespace {

TEST(AllocationFree, OptimizerSteps) {
  const Index n = 13380;
  VectorX<float> p = VectorX<float>::Random(n), g = VectorX<float>::Random(n), mask = VectorX<float>::Ones(n);
  Adam<float> adam(n);
  Adam<float> adamw = Adam<float>::adamw(n);
  Sgd<float> sgd(n);
  test::AllocationCounter guard;
  for (int k = 0; k < 3; ++k) {
    adam.step(p, g, 1e-3);
    adamw.step(p, g, 1e-3, &mask);
    sgd.step(p, g, 1e-2);
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(p.allFinite());
}

TEST(AllocationFree, MiniBatchesGatherPackAndLosses) {
  std::vector<Index> idx(100);
  std::iota(idx.begin(), idx.end(), 0);
  MiniBatches batches(idx, 16);
  Rng rng(5);
  const MatrixX<double> data = MatrixX<double>::Random(4, 100);
  MatrixX<double> out(4, 16);
  std::vector<MatrixX<double>> seqs;
  for (Index k = 0; k < 100; ++k) seqs.push_back(MatrixX<double>::Random(3, 5 + k % 4));
  MatrixX<double> packed(3, 8 * 16), target = MatrixX<double>::Random(3, 8 * 16), dy(3, 8 * 16);
  std::vector<Index> lengths(16);
  double total = 0.0;
  test::AllocationCounter guard;
  for (int epoch = 0; epoch < 2; ++epoch) {
    batches.start_epoch(rng);
    for (auto b = batches.next(); !b.empty(); b = batches.next()) {
      if (static_cast<Index>(b.size()) != 16) continue;
      gather_columns<double>(data, b, out);
      pack_sequences<double>(seqs, b, packed, lengths);
      total += masked_mse_loss<double>(packed, target, lengths, dy) + mse_loss<double>(packed, target, dy);
    }
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT(total, 0.0);
}

}  // namespace
}  // namespace motiongen::nn
