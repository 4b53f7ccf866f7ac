// Chain: a sub-chain of a tree as an index list — one arm of a two-arm model, a finger.
//
// A chain runs from a base link to a tip frame. Its joints are the entries of q read by the moving
// joints on that path (a mimic joint's driver counts, once), ordered root to tip. chain_jacobian()
// and the IK solvers work on these columns and treat every other joint as held still.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "motiongen/kinematics/model.hpp"

namespace motiongen::kinematics {

struct Chain {
  std::string base;            // base link name
  std::string tip;             // tip frame name
  int base_link = 0;
  int tip_frame = 0;
  std::vector<int> q_indices;  // chain joint k is q[q_indices[k]]
  std::vector<int> column_of;  // per q entry: its column in the chain, or -1
  std::vector<int> path;       // links from the root to the tip frame's link (FK along the chain)

  int size() const { return static_cast<int>(q_indices.size()); }

  /// Copies the chain's joints out of a full configuration.
  template <class S, class D>
  VectorX<S> extract(const Eigen::MatrixBase<D>& q_full) const {
    check_size(q_full.size(), static_cast<Eigen::Index>(column_of.size()), "Chain::extract: q");
    VectorX<S> out(size());
    for (int k = 0; k < size(); ++k) out(k) = q_full(q_indices[k]);
    return out;
  }
};

/// The chain from link `base` to frame `tip`; `base` must lie on the root-to-tip path.
template <class S>
Chain make_chain(const Model<S>& model, const std::string& base, const std::string& tip) {
  Chain c;
  c.base = base;
  c.tip = tip;
  c.base_link = model.link_index(base);
  c.tip_frame = model.frame_index(tip);
  const int tip_link = model.frame(c.tip_frame).link;
  check(model.is_ancestor(c.base_link, tip_link), "make_chain: link '", base, "' is not on the path from the root to '",
        tip, "' in model '", model.name(), "'");
  std::vector<int> path;  // links from tip up to (excluding) base
  for (int k = tip_link; k != c.base_link; k = model.parent(k)) path.push_back(k);
  c.column_of.assign(static_cast<std::size_t>(model.nq()), -1);
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const int qi = model.q_index(*it);
    if (qi >= 0 && c.column_of[static_cast<std::size_t>(qi)] < 0) {
      c.column_of[static_cast<std::size_t>(qi)] = c.size();
      c.q_indices.push_back(qi);
    }
  }
  check(c.size() > 0, "make_chain: no moving joint between '", base, "' and '", tip, "'");
  for (int k = tip_link; k >= 0; k = model.parent(k)) c.path.push_back(k);
  std::reverse(c.path.begin(), c.path.end());
  return c;
}

}  // namespace motiongen::kinematics
