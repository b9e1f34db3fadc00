// Times ib2c::skills::GridWavefront::flood on one grid:
// `wavefront_driver grid.bin rows cols seed_row seed_col neighbourhood runs`. grid.bin holds
// rows x cols bytes, row-major, non-zero blocked. Prints the best flood() time [s] over the
// runs, the number of cells reached and the sum of their numbers (to compare with Python).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ib2c/skills/wavefront.hpp"

int main(int argc, char** argv) {
  if (argc != 8) return 2;
  const int rows = std::atoi(argv[2]), cols = std::atoi(argv[3]);
  const ib2c::skills::GridCell seed{std::atoi(argv[4]), std::atoi(argv[5])};
  const int neighbourhood = std::atoi(argv[6]);
  const int runs = std::atoi(argv[7]);
  std::vector<unsigned char> grid(static_cast<std::size_t>(rows) * cols);
  std::FILE* file = std::fopen(argv[1], "rb");
  if (file == nullptr || std::fread(grid.data(), 1, grid.size(), file) != grid.size()) return 3;
  std::fclose(file);
  ib2c::skills::GridWavefront wave(rows, cols);
  double best = 1e300;
  for (int k = 0; k < runs; ++k) {
    const auto begin = std::chrono::steady_clock::now();
    wave.flood(grid.data(), seed, neighbourhood);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - begin;
    if (took.count() < best) best = took.count();
  }
  long long reached = 0, total = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int number = wave.number(r, c);
      if (number > 0) {
        ++reached;
        total += number;
      }
    }
  }
  std::printf("%.9g %lld %lld\n", best, reached, total);
  return 0;
}
