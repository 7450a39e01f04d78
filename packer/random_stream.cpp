#include "packer/random_stream.hpp"

#include <algorithm>
#include <new>

namespace porepack::packer {
namespace {
// splitmix64 (Steele, Lea & Flood 2014): decorrelates nearby (seed, stream) pairs.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace

RandomStream::RandomStream(std::uint64_t seed, Stream stream) : rng_(gsl_rng_alloc(gsl_rng_mt19937)) {
  if (!rng_) throw std::bad_alloc();
  const std::uint64_t mixed = splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(stream)));
  // MT19937 takes a 32-bit seed; GSL maps seed 0 to its default, so avoid 0.
  unsigned long s = static_cast<unsigned long>(mixed & 0xffffffffULL);
  if (s == 0) s = 1;
  gsl_rng_set(rng_.get(), s);
}

void DrawnStream::draw_until(std::uint64_t end) {
  if (end <= this->end()) return;
  const auto n = static_cast<std::size_t>(end - first_);
  if (n > values_.capacity()) values_.reserve(std::max(n, 2 * values_.capacity()));
  while (values_.size() < n) values_.push_back(rng_.uniform());
}

void DrawnStream::forget_before(std::uint64_t first) {
  if (first <= first_) return;
  const auto k = static_cast<std::size_t>(std::min<std::uint64_t>(first - first_, values_.size()));
  values_.erase(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>(k));
  first_ += k;
}

gsl_rng* DrawnStream::clone_generator() const {
  gsl_rng* r = gsl_rng_clone(rng_.get());
  if (!r) throw std::bad_alloc();
  return r;
}

double StreamReader::beyond() {
  if (!own_) {
    // Numbers before end_ that this reader skipped (it started past them) are drawn and dropped.
    own_.reset(stream_->clone_generator());
    for (std::uint64_t k = end_; k < pos_; ++k) gsl_rng_uniform(own_.get());
    end_ = pos_;
  }
  ++pos_;
  return gsl_rng_uniform(own_.get());
}

}  // namespace porepack::packer
