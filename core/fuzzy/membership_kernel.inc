// Included by simd_kernels.cpp once per instruction set, after the v* operations of that
// namespace (see centroid_kernel.inc). Not a header: no include guard on purpose.
//
// Triangle and Trapezoid memberships of the input terms, kWidth terms per vector, without
// data-dependent branches (which side of a peak an input falls on is what a branch predictor
// cannot learn). Every comparison is made as a mask, the one division gets the operands of
// the case that applies, and selections pick the result: each lane computes exactly the
// expression of triangle_membership() / trapezoid_membership() (term.hpp) for its case, so
// the values are bit-identical. x must not be NaN (the caller checks); ±inf is fine.
inline V x_eq_vec(V x, V p, V eps) {
  return vor(veq(x, p), vlt(vabs(vsub(x, p)), eps));
}

// Triangle a b c: outside, peak (x = b), left (x < b) or right slope.
inline V triangle_vec(V x, V a, V b, V c, V h, V eps) {
  const V inf = vset1(std::numeric_limits<double>::infinity());
  const V minus_inf = vset1(-std::numeric_limits<double>::infinity());
  const V lt_a = vandnot(x_eq_vec(x, a, eps), vlt(x, a));
  const V eq_b = x_eq_vec(x, b, eps);
  const V lt_b = vandnot(eq_b, vlt(x, b));
  const V outside = vor(lt_a, vandnot(x_eq_vec(x, c, eps), vlt(c, x)));
  const V num = vmul(h, vselect(lt_b, vsub(x, a), vsub(c, x)));
  const V den = vselect(lt_b, vsub(b, a), vsub(c, b));
  const V unbounded = vor(vand(lt_b, veq(a, minus_inf)), vandnot(lt_b, veq(c, inf)));
  return vselect(outside, vmul(h, vzero()), vselect(vor(eq_b, unbounded), h, vdiv(num, den)));
}

// Trapezoid a b c d: outside, rising (x < b), top (x <= c), falling (x < d), beyond.
inline V trapezoid_vec(V x, V a, V b, V c, V d, V h, V eps) {
  const V one = vset1(1.0);
  const V inf = vset1(std::numeric_limits<double>::infinity());
  const V minus_inf = vset1(-std::numeric_limits<double>::infinity());
  const V h0 = vmul(h, vzero());
  const V eq_d = x_eq_vec(x, d, eps);
  const V lt_a = vandnot(x_eq_vec(x, a, eps), vlt(x, a));
  const V lt_b = vandnot(x_eq_vec(x, b, eps), vlt(x, b));
  const V outside = vor(lt_a, vandnot(eq_d, vlt(d, x)));
  const V top = vor(x_eq_vec(x, c, eps), vlt(x, c));
  const V falling = vandnot(eq_d, vlt(x, d));
  const V num = vselect(lt_b, vsub(x, a), vmul(h, vsub(d, x)));
  const V den = vselect(lt_b, vsub(b, a), vsub(d, c));
  const V q = vdiv(num, den);
  // fl::Op::min(1.0, up): NaN gives 1.
  const V up = vselect(vor(vunord(q, q), vlt(one, q)), one, q);
  const V rise = vselect(veq(a, minus_inf), h, vmul(h, up));
  const V fall = vselect(veq(d, inf), h, vselect(falling, q, h0));
  return vselect(outside, h0, vselect(lt_b, rise, vselect(top, h, fall)));
}

// Groups of four terms of one kind: params holds per group a[4] b[4] c[4] d[4] h[4] kind[4]
// (kind 1.0 for trapezoids), input/term the lanes' input and term indices. Returns whether
// any result is NaN.
inline bool shape_memberships(const double* params, const std::uint32_t* input,
                              const std::uint32_t* term, std::size_t groups, const double* x_of,
                              double* m, double eps) noexcept {
  const V veps = vset1(eps);
  V nan = vzero();
  for (std::size_t g = 0; g < groups; ++g, params += 24, input += 4, term += 4) {
    const bool trapezoid = params[20] == 1.0;
    for (int j = 0; j < 4; j += kWidth) {
      const V x = vgather(x_of, input + j);
      const V a = vload(params + j);
      const V b = vload(params + 4 + j);
      const V c = vload(params + 8 + j);
      const V h = vload(params + 16 + j);
      const V r = trapezoid ? trapezoid_vec(x, a, b, c, vload(params + 12 + j), h, veps)
                            : triangle_vec(x, a, b, c, h, veps);
      nan = vor(nan, vunord(r, r));
      alignas(32) double out[kWidth];
      vstore(out, r);
      for (int l = 0; l < kWidth; ++l) m[term[j + l]] = out[l];
    }
  }
  return vany(nan);
}
