// Times ib2c::skills::GridAstar on one grid: `astar_driver grid.bin rows cols sr sc gr gc runs`.
// grid.bin holds rows x cols bytes, row-major, non-zero blocked. Prints the best plan() time
// [s] over the runs, the path cost [cell edges], the expansions and the path's cell count.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ib2c/skills/astar.hpp"

int main(int argc, char** argv) {
  if (argc != 9) return 2;
  const int rows = std::atoi(argv[2]), cols = std::atoi(argv[3]);
  const ib2c::skills::GridCell start{std::atoi(argv[4]), std::atoi(argv[5])};
  const ib2c::skills::GridCell goal{std::atoi(argv[6]), std::atoi(argv[7])};
  const int runs = std::atoi(argv[8]);
  std::vector<unsigned char> grid(static_cast<std::size_t>(rows) * cols);
  std::FILE* file = std::fopen(argv[1], "rb");
  if (file == nullptr || std::fread(grid.data(), 1, grid.size(), file) != grid.size()) return 3;
  std::fclose(file);
  ib2c::skills::GridAstar planner(rows, cols);
  double best = 1e300;
  bool found = false;
  for (int k = 0; k < runs; ++k) {
    const auto begin = std::chrono::steady_clock::now();
    found = planner.plan(grid.data(), start, goal);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - begin;
    if (took.count() < best) best = took.count();
  }
  if (!found) {
    std::printf("%.9g none\n", best);
    return 0;
  }
  std::printf("%.9g %.17g %zu %zu\n", best, planner.cost(), planner.expanded(),
              planner.path_length());
  return 0;
}
