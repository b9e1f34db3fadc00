// The machine's floor for one behaviour per cycle: N behaviours that do the least a
// behaviour does — activation from a stimulation and one inhibition, a ramp rating (one
// division), activity = activation * rating, both meta values tested for [0, 1], one gain
// output, four stores — in a tight loop over a table of operands (compact code, no
// instruction-cache misses). Inputs move a little every cycle, as sensor values do.
// Prints the best nanoseconds per behaviour of seven passes. Not generated code: a bound
// that no generator of this arithmetic can beat on this machine.
#include <chrono>
#include <cstdio>

namespace {

constexpr int kBehaviours = 1000;
constexpr int kInputs = 8;

struct Operands {
  double x0, x1, gain;
  int input;
};

Operands table[kBehaviours];
double signals[4 * kBehaviours];
volatile double inputs[kInputs];

inline double meta(double v) { return (v >= 0.0 && v <= 1.0) ? v : 0.0; }

__attribute__((noinline)) void step() {
  double in[kInputs];
  for (int k = 0; k < kInputs; ++k) in[k] = inputs[k];
  for (int j = 0; j < kBehaviours; ++j) {
    const Operands& b = table[j];
    const double x = in[b.input];
    const double inhibition = meta(in[(b.input + 1) % kInputs] * 0.1);
    const double iota = 1.0 * (1.0 - inhibition);
    double t = (x - b.x0) / (b.x1 - b.x0);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    const double rating = meta(t);
    const double activity = meta(iota * rating);
    signals[4 * j] = iota;
    signals[4 * j + 1] = activity;
    signals[4 * j + 2] = rating;
    signals[4 * j + 3] = b.gain * x;
  }
}

}  // namespace

int main() {
  for (int j = 0; j < kBehaviours; ++j) table[j] = {0.1 * (j % 7), 2.0 + 0.1 * (j % 5), 1.5, j % kInputs};
  const long cycles = 20000;
  double best = 1e300;
  for (int pass = 0; pass < 7; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    for (long c = 0; c < cycles; ++c) {
      for (int k = 0; k < kInputs; ++k) inputs[k] = 0.5 + 0.001 * double((c + 37 * k) % 1000);
      step();
    }
    const std::chrono::duration<double, std::nano> took = std::chrono::steady_clock::now() - start;
    const double ns = took.count() / double(cycles) / kBehaviours;
    if (ns < best) best = ns;
  }
  double sum = 0;
  for (double v : signals) sum += v;
  std::printf("%.3f %g\n", best, sum);
}
