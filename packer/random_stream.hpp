#pragma once
// Reproducible randomness: GSL's MT19937, seeded from the scene, never from the clock.
#include <cstdint>
#include <memory>
#include <vector>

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
  const gsl_rng* get() const { return rng_.get(); }

 private:
  struct Free {
    void operator()(gsl_rng* r) const { gsl_rng_free(r); }
  };
  std::unique_ptr<gsl_rng, Free> rng_;
};

/// One stream's numbers drawn ahead into memory: the k-th number read is the stream's k-th, whoever reads it and
/// in whatever order, so that work done out of order (on threads) reads the numbers the sequential order gives it.
class DrawnStream {
 public:
  DrawnStream(std::uint64_t seed, Stream stream) : rng_(seed, stream) {}
  /// Draws until the numbers before `end` (a count from the stream's start) are all drawn.
  void draw_until(std::uint64_t end);
  /// Drops the numbers before `first`: none of them will be read again.
  void forget_before(std::uint64_t first);
  std::uint64_t first() const { return first_; }                ///< the first number held
  std::uint64_t end() const { return first_ + values_.size(); }  ///< one past the last drawn
  const double* data() const { return values_.data(); }          ///< the number first()
  /// A copy of the generator as it stands, about to draw the number end().
  gsl_rng* clone_generator() const;

 private:
  RandomStream rng_;
  std::vector<double> values_;
  std::uint64_t first_ = 0;
};

/// Reads a DrawnStream on from a position, as RandomStream::uniform() would draw them; beyond what was drawn it
/// draws on from a copy of the generator, the same numbers. The stream must not draw or forget while it is read.
class StreamReader {
 public:
  StreamReader(const DrawnStream& s, std::uint64_t from)
      : stream_(&s), data_(s.data()), first_(s.first()), pos_(from), end_(s.end()) {}
  /// The next number, uniform on [0, 1).
  double uniform() {
    if (pos_ < end_) return data_[pos_++ - first_];
    return beyond();
  }
  std::uint64_t position() const { return pos_; }  ///< numbers read from the stream's start (those before `from` included)

 private:
  double beyond();
  struct Free {
    void operator()(gsl_rng* r) const { gsl_rng_free(r); }
  };
  const DrawnStream* stream_;
  const double* data_;
  std::uint64_t first_, pos_, end_;
  std::unique_ptr<gsl_rng, Free> own_;  // the generator copied at end_, once read beyond it
};

}  // namespace porepack::packer
