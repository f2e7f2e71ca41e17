#pragma once
// The ring of optimizers.md: island i sends to i+1 and receives from i-1.
namespace uavplan::island {

struct RingTopology {
  int size = 1;
  [[nodiscard]] int successor(int i) const { return (i + 1) % size; }
  [[nodiscard]] int predecessor(int i) const { return (i + size - 1) % size; }
};

}  // namespace uavplan::island
