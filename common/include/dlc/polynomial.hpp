#pragma once
// Dense univariate polynomial with exact arithmetic on coefficients. The variable transformation
// integrates force polynomials twice, multiplies them by lever-arm polynomials, and integrates
// again; keeping everything polynomial makes the transformation exact (no numerical quadrature).
#include <array>
#include <cassert>
#include <cstddef>

namespace dlc {

class Polynomial {
 public:
  static constexpr std::size_t kCapacity = 12;  // degree ≤ 11 is enough for every phase

  Polynomial() { c_.fill(0.0); }
  Polynomial(std::initializer_list<double> coeffs) {  // c0 + c1 t + c2 t² + ...
    c_.fill(0.0);
    std::size_t i = 0;
    for (double v : coeffs) c_[i++] = v;
    n_ = coeffs.size();
  }
  static Polynomial constant(double v) { return Polynomial{v}; }

  std::size_t size() const { return n_; }  // number of coefficients (degree + 1)
  double operator[](std::size_t i) const { return i < n_ ? c_[i] : 0.0; }
  double& coeff(std::size_t i) {
    assert(i < kCapacity);
    if (i >= n_) n_ = i + 1;
    return c_[i];
  }

  double operator()(double t) const {
    double v = 0;
    for (std::size_t i = n_; i-- > 0;) v = v * t + c_[i];
    return v;
  }
  Polynomial derivative() const {
    Polynomial d;
    for (std::size_t i = 1; i < n_; ++i) d.coeff(i - 1) = c_[i] * static_cast<double>(i);
    return d;
  }
  // Antiderivative with value `at_zero` at t = 0.
  Polynomial integral(double at_zero = 0.0) const {
    Polynomial p;
    p.coeff(0) = at_zero;
    for (std::size_t i = 0; i < n_; ++i) p.coeff(i + 1) = c_[i] / static_cast<double>(i + 1);
    return p;
  }

  Polynomial& operator+=(const Polynomial& o) {
    for (std::size_t i = 0; i < o.n_; ++i) coeff(i) += o.c_[i];
    return *this;
  }
  Polynomial& operator-=(const Polynomial& o) {
    for (std::size_t i = 0; i < o.n_; ++i) coeff(i) -= o.c_[i];
    return *this;
  }
  Polynomial& operator*=(double s) {
    for (std::size_t i = 0; i < n_; ++i) c_[i] *= s;
    return *this;
  }
  friend Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
  friend Polynomial operator-(Polynomial a, const Polynomial& b) { return a -= b; }
  friend Polynomial operator*(Polynomial a, double s) { return a *= s; }
  friend Polynomial operator*(double s, Polynomial a) { return a *= s; }
  friend Polynomial operator*(const Polynomial& a, const Polynomial& b) {
    Polynomial p;
    if (a.n_ == 0 || b.n_ == 0) return p;
    assert(a.n_ + b.n_ - 1 <= kCapacity);
    p.n_ = a.n_ + b.n_ - 1;
    for (std::size_t i = 0; i < a.n_; ++i)
      for (std::size_t j = 0; j < b.n_; ++j) p.c_[i + j] += a.c_[i] * b.c_[j];
    return p;
  }

 private:
  std::array<double, kCapacity> c_;
  std::size_t n_ = 0;
};

}  // namespace dlc
