// Where each node's position and velocity sit in the state vector y of the semi-discrete
// cable (docs/model.md §2):
//   y = [P_f x, P_f y, ..., P_l x, P_l y, V_f x, V_f y, ..., V_l x, V_l y (, lambda)],
// f..l the nodes that carry state: all but the top (node n, prescribed), and without node 0
// when the s = 0 end is an anchor (a fixed point carries no state). lambda is a state only
// when the winch gives the stretched pay-out rate. The one place that knows this layout:
// statics, initial states, outputs and tests ask it instead of doing index arithmetic.
#pragma once

#include <string>

namespace cablefit {

class StateLayout {
 public:
  StateLayout() = default;
  // last_node: the index of the top node (n); first_node_has_state: node 0 is a body.
  StateLayout(int last_node, bool first_node_has_state, bool has_length)
      : first_(first_node_has_state ? 0 : 1), last_(last_node - 1), has_length_(has_length) {}

  int first_free_node() const { return first_; }
  int last_free_node() const { return last_; }
  int num_free_nodes() const { return last_ - first_ + 1; }
  bool HasState(int node) const { return node >= first_ && node <= last_; }
  bool has_length() const { return has_length_; }

  int Position(int node, int axis) const { return 2 * (node - first_) + axis; }
  int Velocity(int node, int axis) const { return 2 * num_free_nodes() + 2 * (node - first_) + axis; }
  int Length() const { return 4 * num_free_nodes(); }
  int size() const { return 4 * num_free_nodes() + (has_length_ ? 1 : 0); }
  // The first velocity component (the velocities follow the positions).
  int velocity_offset() const { return 2 * num_free_nodes(); }

  // "node 3 velocity y": for messages naming the component that failed.
  std::string Describe(int i, const std::string& first_node_name) const {
    if (has_length_ && i == Length()) return "unstretched length lambda";
    const bool velocity = i >= velocity_offset();
    const int k = velocity ? i - velocity_offset() : i;
    const int node = first_ + k / 2;
    const std::string where =
        node == 0 ? "node 0 (" + first_node_name + ")" : "node " + std::to_string(node);
    return where + (velocity ? " velocity " : " position ") + (k % 2 == 0 ? "x" : "y");
  }

 private:
  int first_ = 0, last_ = -1;
  bool has_length_ = false;
};

}  // namespace cablefit
