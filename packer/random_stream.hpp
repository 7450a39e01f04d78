#pragma once
// Reproducible randomness: GSL's MT19937, seeded from the scene, never from the clock.
#include <cstdint>
#include <memory>

#include <gsl/gsl_rng.h>

namespace porepack::packer {

/// Independent streams drawn from one scene seed, so that adding draws to one stage (say, a
/// correlated field that sets radii) does not shift the numbers another stage sees.
enum class Stream : std::uint64_t { radii = 1, positions = 2, rearrangement = 3, field = 4, analysis = 5 };

/// A GSL generator (gsl_rng_mt19937) for one stream of one seed. The stream's GSL seed is
/// splitmix64(seed, stream); the same (seed, stream) gives the same numbers on every machine.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, Stream stream);
  /// Uniform on [0, 1).
  double uniform() { return gsl_rng_uniform(rng_.get()); }
  /// Uniform on (0, 1): never exactly 0, for inverse-CDF sampling.
  double uniform_open() { return gsl_rng_uniform_pos(rng_.get()); }
  gsl_rng* get() { return rng_.get(); }

 private:
  struct Free {
    void operator()(gsl_rng* r) const { gsl_rng_free(r); }
  };
  std::unique_ptr<gsl_rng, Free> rng_;
};

}  // namespace porepack::packer
