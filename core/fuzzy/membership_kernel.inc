// Included by compiled_engine.cpp once per instruction set, after the v* operations of that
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

inline V shape_vec(V x, V a, V b, V c, V d, V h, V trapezoid, V eps) {
  const V one = vset1(1.0);
  const V inf = vset1(std::numeric_limits<double>::infinity());
  const V minus_inf = vset1(-std::numeric_limits<double>::infinity());
  const V h0 = vmul(h, vzero());
  const V h1 = vmul(h, one);
  const V eq_a = x_eq_vec(x, a, eps);
  const V eq_b = x_eq_vec(x, b, eps);
  const V eq_c = x_eq_vec(x, c, eps);
  const V eq_d = x_eq_vec(x, d, eps);
  const V lt_a = vandnot(eq_a, vlt(x, a));
  const V lt_b = vandnot(eq_b, vlt(x, b));
  // Triangle a b c: outside, peak (x = b), left (x < b) or right slope.
  const V tri_outside = vor(lt_a, vandnot(eq_c, vlt(c, x)));
  const V tri_num = vmul(h, vselect(lt_b, vsub(x, a), vsub(c, x)));
  const V tri_den = vselect(lt_b, vsub(b, a), vsub(c, b));
  const V tri_unbounded = vor(vand(lt_b, veq(a, minus_inf)), vandnot(lt_b, veq(c, inf)));
  // Trapezoid a b c d: outside, rising (x < b), top (x <= c), falling (x < d), beyond.
  const V trap_outside = vor(lt_a, vandnot(eq_d, vlt(d, x)));
  const V top = vor(eq_c, vlt(x, c));
  const V falling = vandnot(eq_d, vlt(x, d));
  const V trap_num = vselect(lt_b, vsub(x, a), vmul(h, vsub(d, x)));
  const V trap_den = vselect(lt_b, vsub(b, a), vsub(d, c));
  const V q = vdiv(vselect(trapezoid, trap_num, tri_num), vselect(trapezoid, trap_den, tri_den));

  const V tri = vselect(tri_outside, h0, vselect(vor(eq_b, tri_unbounded), h1, q));
  // fl::Op::min(1.0, up): NaN gives 1.
  const V up = vselect(vor(vunord(q, q), vlt(one, q)), one, q);
  const V rise = vselect(veq(a, minus_inf), h1, vmul(h, up));
  const V fall = vselect(veq(d, inf), h1, vselect(falling, q, h0));
  const V trap = vselect(trap_outside, h0, vselect(lt_b, rise, vselect(top, h1, fall)));
  return vselect(trapezoid, trap, tri);
}

// Groups of four terms: params holds per group a[4] b[4] c[4] d[4] h[4] kind[4] (kind 1.0 for
// a trapezoid), input/term the lanes' input and term indices. Returns whether any result is
// NaN.
inline bool shape_memberships(const double* params, const std::uint32_t* input,
                              const std::uint32_t* term, std::size_t groups, const double* x_of,
                              double* m, double eps) noexcept {
  const V veps = vset1(eps);
  const V one = vset1(1.0);
  V nan = vzero();
  for (std::size_t g = 0; g < groups; ++g, params += 24, input += 4, term += 4) {
    for (int j = 0; j < 4; j += kWidth) {
      const V x = vgather(x_of, input + j);
      const V r = shape_vec(x, vload(params + j), vload(params + 4 + j), vload(params + 8 + j),
                            vload(params + 12 + j), vload(params + 16 + j),
                            veq(vload(params + 20 + j), one), veps);
      nan = vor(nan, vunord(r, r));
      alignas(32) double out[kWidth];
      vstore(out, r);
      for (int l = 0; l < kWidth; ++l) m[term[j + l]] = out[l];
    }
  }
  return vany(nan);
}
