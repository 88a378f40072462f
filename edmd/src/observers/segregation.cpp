#include "syncseg/edmd/observers/segregation.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <istream>
#include <limits>
#include <numeric>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "syncseg/core/constants.hpp"
#include "syncseg/core/random.hpp"
#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {

void SegregationOptions::validate(double box) const {
  core::require_in_closed("observe.segregation.tile", tile, 1.0, 0.5 * box);
  core::require_positive("observe.segregation.interval", interval);
  core::require_non_negative("observe.segregation.start", start);
  if (relabellings < 19) throw core::ParameterError("observe.segregation.relabellings", relabellings, ">= 19");
  core::require_positive("observe.segregation.threshold", threshold);
  if (mobility_bins < 2) throw core::ParameterError("observe.segregation.mobility_bins", mobility_bins, ">= 2");
  core::require_non_negative("observe.segregation.early_from", early_from);
  if (!(early_to > early_from))
    throw core::ParameterError("observe.segregation.early_to", early_to, "> early_from");
  core::require_non_negative("observe.segregation.late_from", late_from);
}

std::string Verdict::report() const {
  std::ostringstream out;
  out.precision(4);
  out << (segregated ? "SEGREGATED" : "mixed") << ": S/S_relabelled = " << ratio << ", p = " << p_value
      << " (confidence " << confidence << ")";
  return out.str();
}

SegregationObserver::SegregationObserver(const SystemParams& params, SegregationOptions options)
    : params_(params), options_(options) {
  options_.validate(params.box);
  tiles_ = std::max(1, int(std::floor(params.box / options_.tile)));
  next_ = scheduled(0);
  mob_early_.assign(std::size_t(options_.mobility_bins), 0.0);
  mob_late_ = mob_early_;
  mob_early_n_.assign(std::size_t(options_.mobility_bins), 0);
  mob_late_n_ = mob_early_n_;
}

double SegregationObserver::statistic(const std::vector<int>& first, const std::vector<int>& total) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < total.size(); ++k) {
    if (total[k] == 0) continue;
    const double psi = (2.0 * first[k] - total[k]) / double(total[k]);
    num += total[k] * psi * psi;
    den += total[k];
  }
  return den > 0.0 ? num / den : 0.0;
}

double SegregationObserver::correlation_length(const std::vector<double>& psi) const {
  const int G = tiles_;
  const double cell = params_.box / G;
  // Fluctuation field (empty tiles count as the mean).
  double mean = 0.0;
  int filled = 0;
  for (double v : psi)
    if (!std::isnan(v)) mean += v, ++filled;
  mean = filled ? mean / filled : 0.0;
  std::vector<double> f(psi.size());
  for (std::size_t k = 0; k < psi.size(); ++k) f[k] = std::isnan(psi[k]) ? 0.0 : psi[k] - mean;
  // Direct DFT, circular average over |m| (wave numbers 2π m / L), 0 < |m| <= G/2.
  const int half = G / 2;
  double num = 0.0, den = 0.0;
  const std::complex<double> I(0.0, 1.0);
  for (int mx = -half; mx <= half; ++mx)
    for (int my = 0; my <= half; ++my) {
      if (my == 0 && mx <= 0) continue;  // k and -k give the same |S|: count one
      const double m = std::hypot(double(mx), double(my));
      if (m > half) continue;
      std::complex<double> sum = 0.0;
      for (int y = 0; y < G; ++y)
        for (int x = 0; x < G; ++x) {
          const double arg = core::kTwoPi * (mx * x + my * y) / G;
          sum += f[std::size_t(y * G + x)] * std::exp(-I * arg);
        }
      const double S = std::norm(sum);
      const double k = core::kTwoPi * m / (G * cell);
      num += k * S;
      den += S;
    }
  if (!(den > 0.0)) return core::kNaN;
  return core::kTwoPi / (num / den);
}

void SegregationObserver::on_sample(const Simulation& sim) {
  const int G = tiles_;
  const double cell = params_.box / G;
  const std::size_t n = sim.size();
  std::vector<int> tile(n);
  std::vector<std::uint8_t> label(n);
  std::vector<double> ke(n);
  std::vector<int> first(std::size_t(G * G), 0), total(std::size_t(G * G), 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto b = sim.bead(i);
    const int tx = std::min(G - 1, int(b.x / cell)), ty = std::min(G - 1, int(b.y / cell));
    tile[i] = ty * G + tx;
    label[i] = b.species == 0 ? 1 : 0;
    ke[i] = 0.5 * (b.vx * b.vx + b.vy * b.vy);
    ++total[std::size_t(tile[i])];
    first[std::size_t(tile[i])] += label[i];
  }
  field_.assign(std::size_t(G * G), core::kNaN);
  for (std::size_t k = 0; k < field_.size(); ++k)
    if (total[k] > 0) field_[k] = (2.0 * first[k] - total[k]) / double(total[k]);

  SegregationSample s;
  s.time = sim.sample_time(next_);
  s.statistic = statistic(first, total);
  // The same positions with labels randomly permuted: the statistic of a mixture.
  std::mt19937_64 rng(options_.seed + 0x9e3779b97f4a7c15ull * samples_.size());
  last_relabelled_.assign(std::size_t(options_.relabellings), 0.0);
  std::vector<std::uint8_t> shuffled = label;
  for (int m = 0; m < options_.relabellings; ++m) {
    core::shuffle(shuffled, rng);  // the same permutations with any standard library
    std::vector<int> f2(first.size(), 0);
    for (std::size_t i = 0; i < n; ++i) f2[std::size_t(tile[i])] += shuffled[i];
    last_relabelled_[std::size_t(m)] = statistic(f2, total);
  }
  s.relabelled_mean = std::accumulate(last_relabelled_.begin(), last_relabelled_.end(), 0.0) / options_.relabellings;
  s.relabelled_max = *std::max_element(last_relabelled_.begin(), last_relabelled_.end());
  s.length = correlation_length(field_);
  samples_.push_back(s);

  // Mobility against the local order parameter.
  const bool early = s.time >= options_.early_from && s.time < options_.early_to;
  const bool late = s.time >= options_.late_from;
  if (early || late) {
    const int bins = options_.mobility_bins;
    for (std::size_t i = 0; i < n; ++i) {
      const double psi = field_[std::size_t(tile[i])];
      const int b = std::clamp(int((psi + 1.0) / 2.0 * bins), 0, bins - 1);
      if (early) mob_early_[std::size_t(b)] += ke[i], ++mob_early_n_[std::size_t(b)];
      if (late) mob_late_[std::size_t(b)] += ke[i], ++mob_late_n_[std::size_t(b)];
    }
  }
  // From the start time, not by accumulation: no sample is lost to rounding.
  next_ = scheduled(samples_.size());
}

double SegregationObserver::scheduled(std::size_t k) const noexcept {
  const double t = options_.start + double(k) * options_.interval;
  if (!std::isfinite(options_.end)) return t;
  const double slack = 4.0 * std::numeric_limits<double>::epsilon() * std::abs(options_.end);
  return std::abs(t - options_.end) <= slack ? options_.end : t;
}

PowerLawFit fit_power_law(const std::vector<std::pair<double, double>>& points) {
  std::vector<double> x, y;
  for (const auto& [t, l] : points)
    if (t > 0.0 && l > 0.0 && std::isfinite(l)) x.push_back(std::log(t)), y.push_back(std::log(l));
  PowerLawFit fit;
  fit.points = int(x.size());
  if (x.size() < 3) return fit;
  const double n = double(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
  if (!(sxx > 0.0)) return fit;
  fit.exponent = sxy / sxx;
  const double intercept = my - fit.exponent * mx;
  double rss = 0;
  for (std::size_t k = 0; k < x.size(); ++k) rss += std::pow(y[k] - (intercept + fit.exponent * x[k]), 2);
  fit.exponent_error = std::sqrt(rss / (n - 2.0) / sxx);
  fit.prefactor = std::exp(intercept);
  return fit;
}

PowerLawFit SegregationObserver::fit_length(double from) const {
  std::vector<std::pair<double, double>> points;
  for (const auto& s : samples_)
    if (s.time >= from) points.emplace_back(s.time, s.length);
  return fit_power_law(points);
}

bool is_segregated(const SegregationSample& s, double threshold) noexcept {
  const double ratio = s.relabelled_mean > 0.0 ? s.statistic / s.relabelled_mean : 0.0;
  return s.relabelled_max < s.statistic && ratio > threshold;
}

Verdict SegregationObserver::verdict() const {
  Verdict v;
  if (samples_.empty()) return v;
  const SegregationSample& s = samples_.back();
  const int above = int(std::count_if(last_relabelled_.begin(), last_relabelled_.end(),
                                      [&](double x) { return x >= s.statistic; }));
  v.p_value = (1.0 + above) / (1.0 + double(last_relabelled_.size()));
  v.confidence = 1.0 - v.p_value;
  v.ratio = s.relabelled_mean > 0.0 ? s.statistic / s.relabelled_mean : 0.0;
  v.segregated = above == 0 && v.ratio > options_.threshold;
  return v;
}

std::vector<double> SegregationObserver::mobility_centres() const {
  std::vector<double> c;
  const int bins = options_.mobility_bins;
  for (int b = 0; b < bins; ++b) c.push_back(-1.0 + (2.0 * b + 1.0) / bins);
  return c;
}

std::vector<double> SegregationObserver::mobility(bool late) const {
  const auto& sum = late ? mob_late_ : mob_early_;
  const auto& cnt = late ? mob_late_n_ : mob_early_n_;
  std::vector<double> m(sum.size());
  for (std::size_t b = 0; b < sum.size(); ++b) m[b] = cnt[b] ? sum[b] / double(cnt[b]) : core::kNaN;
  return m;
}

void SegregationObserver::save(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.put(next_);
  out.put_vector(samples_);
  out.put_vector(field_);
  out.put_vector(last_relabelled_);
  out.put_vector(mob_early_);
  out.put_vector(mob_late_);
  out.put_vector(mob_early_n_);
  out.put_vector(mob_late_n_);
}

void SegregationObserver::load(std::istream& stream) {
  BinaryReader in(stream);
  in.get(next_);
  in.get_vector(samples_);
  const std::size_t tiles = std::size_t(tiles_) * std::size_t(tiles_), bins = std::size_t(options_.mobility_bins);
  in.get_vector_sized(field_, {tiles, 0}, "order-parameter field");
  in.get_vector_sized(last_relabelled_, {std::size_t(options_.relabellings), 0}, "relabelled statistics");
  in.get_vector_sized(mob_early_, {bins}, "early mobility sums");
  in.get_vector_sized(mob_late_, {bins}, "late mobility sums");
  in.get_vector_sized(mob_early_n_, {bins}, "early mobility counts");
  in.get_vector_sized(mob_late_n_, {bins}, "late mobility counts");
  if (next_ != scheduled(samples_.size()))
    throw std::runtime_error("checkpoint: segregation samples were taken on another schedule (start, interval)");
}

}  // namespace syncseg::edmd
