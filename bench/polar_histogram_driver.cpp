// Times the polar-histogram steering behaviour (ib2c/skills/navigation_behaviours.hpp) per
// cycle: transfer, target_rating and activity, as a generated controller calls them.
//
// usage: polar_histogram_driver BEAMS CYCLES < input, input = first_angle angle_increment
// horizon gap, then BEAMS ranges ("inf" for no echo) and the goal bearing. Prints the best
// per-cycle time of five passes [s], then v, omega, rating of the last cycle.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "ib2c/skills/navigation_behaviours.hpp"

namespace {

double read_number() {
  char word[64];
  if (std::scanf("%63s", word) != 1) std::exit(2);
  return std::strtod(word, nullptr);
}

template <std::size_t Beams>
int run(long cycles) {
  using Skill = ib2c::skills::PolarHistogramSteering<double, Beams>;
  Skill skill{};
  skill.params.first_angle = read_number();
  skill.params.angle_increment = read_number();
  skill.params.horizon = read_number();
  skill.params.gap = read_number();
  skill.reset();
  typename Skill::Inputs in{};
  for (auto& value : in) value = read_number();
  typename Skill::Outputs out{};
  double rating = 0.0;
  double sink = 0.0;  // keeps the loop from being optimised away
  double best = 1e300;
  for (int pass = 0; pass < 5; ++pass) {
    const auto begin = std::chrono::steady_clock::now();
    for (long k = 0; k < cycles; ++k) {
      skill.transfer(in, 1.0, 0.05, out);
      rating = skill.target_rating(in);
      sink += skill.activity(in, 1.0, rating) + out[1];
    }
    const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - begin;
    if (spent.count() < best) best = spent.count();
  }
  std::printf("%.9g %.17g %.17g %.17g %d\n", best / double(cycles), out[0], out[1], rating,
              sink != sink);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const long beams = std::strtol(argv[1], nullptr, 10);
  const long cycles = std::strtol(argv[2], nullptr, 10);
  if (beams == 181) return run<181>(cycles);
  if (beams == 720) return run<720>(cycles);
  return 3;
}
