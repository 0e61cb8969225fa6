//! The interval type [`Iv`]: its rounding in either column (widening by the
//! ULPs the table allows, flushing denormals), the arithmetic of the core
//! SPIR-V instructions and the GLSL.std.450 functions on one value, and what
//! an interval allows at an 8-bit output ([`allowed_codes`]).

use super::conditioning::{self, Cause};
use super::precision::{half, inherit, ulp, ulp_half, unit, Op};

/// A closed interval of reals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iv {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Iv {
    /// The exact value `x`.
    #[must_use]
    pub fn point(x: f64) -> Self {
        Iv { lo: x, hi: x }
    }

    /// The middle of the interval.
    #[must_use]
    pub fn mid(self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// Widened by `k` ULPs at each end.
    #[must_use]
    pub fn widen(self, k: f64) -> Self {
        Iv {
            lo: self.lo - k * ulp(self.lo),
            hi: self.hi + k * ulp(self.hi),
        }
        .flushable()
    }

    /// Widened by an absolute amount.
    #[must_use]
    pub fn widen_abs(self, e: f64) -> Self {
        Iv {
            lo: self.lo - e,
            hi: self.hi + e,
        }
        .flushable()
    }

    /// Rounded by `k` ULPs in the column of `op`; a relaxed value reaching
    /// 2¹⁴ in magnitude has no bound.
    pub(super) fn round(self, k: f64, op: Op) -> Self {
        if !half(op) {
            return self.widen(k);
        }
        let limit = 2f64.powi(14);
        if !(self.lo > -limit && self.hi < limit) {
            return Iv {
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
            };
        }
        let tiny = 2f64.powi(-14);
        let v = Iv {
            lo: self.lo - k * ulp_half(self.lo),
            hi: self.hi + k * ulp_half(self.hi),
        };
        // binary16 denormals may be flushed to zero too.
        Iv {
            lo: if v.lo > 0.0 && v.lo < tiny { 0.0 } else { v.lo },
            hi: if v.hi < 0.0 && v.hi > -tiny {
                0.0
            } else {
                v.hi
            },
        }
    }

    /// An operand of `op`: a relaxed operation may round it to binary16 first.
    fn operand(self, op: Op) -> Self {
        if half(op) {
            self.round(1.0, op)
        } else {
            self
        }
    }

    /// Denormal results "may be flushed to zero" (Vulkan, unless the shader
    /// asks to preserve them): an end in the denormal range may also be 0.
    fn flushable(self) -> Self {
        // ∞ − ∞ or 0·∞ from an unbounded input: the result is unbounded too,
        // not the narrow interval NaN comparisons would make of it.
        if self.lo.is_nan() || self.hi.is_nan() {
            return Iv {
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
            };
        }
        let tiny = f64::from(f32::MIN_POSITIVE);
        Iv {
            lo: if self.lo > 0.0 && self.lo < tiny {
                0.0
            } else {
                self.lo
            },
            hi: if self.hi < 0.0 && self.hi > -tiny {
                0.0
            } else {
                self.hi
            },
        }
    }

    /// The smallest interval holding both.
    #[must_use]
    pub fn hull(self, other: Iv) -> Self {
        Iv {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Whether `x` lies inside.
    #[must_use]
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// The largest magnitude inside.
    #[must_use]
    pub fn magnitude(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    fn from_ends(a: f64, b: f64) -> Self {
        Iv {
            lo: a.min(b),
            hi: a.max(b),
        }
    }

    /// `a + b`, correctly rounded.
    #[must_use]
    pub fn plus(self, b: Iv) -> Self {
        let (a, b) = (self.operand(Op::Add), b.operand(Op::Add));
        Iv {
            lo: a.lo + b.lo,
            hi: a.hi + b.hi,
        }
        .round(1.0, Op::Add)
    }

    /// `a − b`, correctly rounded.
    #[must_use]
    pub fn minus(self, b: Iv) -> Self {
        let (a, b) = (self.operand(Op::Add), b.operand(Op::Add));
        Iv {
            lo: a.lo - b.hi,
            hi: a.hi - b.lo,
        }
        .round(1.0, Op::Add)
    }

    fn mul_exact(self, b: Iv) -> Self {
        let p = [
            self.lo * b.lo,
            self.lo * b.hi,
            self.hi * b.lo,
            self.hi * b.hi,
        ];
        Iv {
            lo: p.iter().copied().fold(f64::INFINITY, f64::min),
            hi: p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// `a · b`, correctly rounded.
    #[must_use]
    pub fn times(self, b: Iv) -> Self {
        self.operand(Op::Mul)
            .mul_exact(b.operand(Op::Mul))
            .round(1.0, Op::Mul)
    }

    /// `a / b` within 2.5 ULP (`b` must not contain 0).
    #[must_use]
    pub fn over(self, b: Iv) -> Self {
        if b.lo <= 0.0 && b.hi >= 0.0 {
            return Iv {
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
            };
        }
        let (a, b) = (self.operand(Op::Div), b.operand(Op::Div));
        if half(Op::Div)
            && !(b.lo.abs().min(b.hi.abs()) >= 2f64.powi(-14) && b.magnitude() <= 2f64.powi(14))
        {
            // The half column bounds division only for |y| in [2⁻¹⁴, 2¹⁴].
            return Iv {
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
            };
        }
        a.mul_exact(Iv::from_ends(1.0 / b.lo, 1.0 / b.hi))
            .round(2.5, Op::Div)
    }

    /// `inversesqrt(a)` within 2 ULP.
    #[must_use]
    pub fn inversesqrt(self) -> Self {
        let a = self.operand(Op::InverseSqrt);
        Iv::from_ends(1.0 / a.lo.max(0.0).sqrt(), 1.0 / a.hi.max(0.0).sqrt())
            .round(2.0, Op::InverseSqrt)
    }

    /// `sqrt(a)`, inherited from `1.0 / inversesqrt(a)`.
    #[must_use]
    pub fn sqrt(self) -> Self {
        inherit(Op::Sqrt, || Iv::point(1.0).over(self.inversesqrt()))
    }

    /// `max(a, c)`, exact.
    #[must_use]
    pub fn max_c(self, c: f64) -> Self {
        Iv {
            lo: self.lo.max(c),
            hi: self.hi.max(c),
        }
    }

    /// `min(a, c)`, exact.
    #[must_use]
    pub fn min_c(self, c: f64) -> Self {
        Iv {
            lo: self.lo.min(c),
            hi: self.hi.min(c),
        }
    }

    /// `a · 2ᵏ`, exact (no f32 range is left here).
    #[must_use]
    pub fn scaled_exact(self, power_of_two: f64) -> Self {
        Iv {
            lo: self.lo * power_of_two,
            hi: self.hi * power_of_two,
        }
    }

    /// The smallest |x| inside.
    #[must_use]
    pub fn min_magnitude(self) -> f64 {
        if self.lo <= 0.0 && self.hi >= 0.0 {
            0.0
        } else {
            self.lo.abs().min(self.hi.abs())
        }
    }

    /// `safePow(a, y)` of `model_lighting.glsl`: 1 where y may be 0, 0
    /// where a may be 0 (or flushed to it), `pow` over the rest.
    #[must_use]
    pub fn safe_pow(self, y: Iv) -> Self {
        let mut out: Option<Iv> = None;
        let mut add = |v: Iv| out = Some(out.map_or(v, |o| o.hull(v)));
        // y at its rounding of 0 where x may be 0 (x⁰ = 1, 0^y = 0), or
        // 0 < y < 1 where x is within ten widths of 0 (the slope y·x^(y−1)
        // grows without bound there).
        let at_zero = (self.lo <= 0.0 && y.lo <= 0.0 && y.hi > 0.0)
            || (y.lo < 1.0 && y.hi > 0.0 && self.hi > 0.0 && self.lo <= 10.0 * (self.hi - self.lo));
        if at_zero {
            conditioning::note(Cause::PowerAtZero);
        }
        if y.hi >= conditioning::HIGH_EXPONENT && self.lo < self.hi {
            conditioning::note(Cause::HighExponent);
        }
        if y.lo <= 0.0 && y.hi >= 0.0 {
            add(Iv::point(1.0));
        }
        if y.hi > 0.0 {
            if self.lo <= 0.0 {
                add(Iv::point(0.0));
            }
            if self.hi > 0.0 {
                let x = Iv {
                    lo: self.lo.max(0.0),
                    hi: self.hi,
                };
                let y = Iv {
                    lo: y.lo.max(0.0),
                    hi: y.hi,
                };
                add(x.pow(y));
            }
        }
        out.unwrap_or(Iv::point(1.0))
    }

    /// `exp2(a)` within 3 + 2|a| ULP (half column: 1 + 2|a|).
    #[must_use]
    pub fn exp2(self) -> Self {
        let a = self.operand(Op::Exp2);
        let base = if half(Op::Exp2) { 1.0 } else { 3.0 };
        // exp2(−∞) = 0 exactly (it is how pow(0, y) comes out 0).
        let end = |x: f64, sign: f64| {
            if x == f64::NEG_INFINITY {
                0.0
            } else {
                let v = x.exp2();
                v + sign * (base + 2.0 * x.abs()) * unit(v, Op::Exp2)
            }
        };
        let v = Iv {
            lo: end(a.lo, -1.0),
            hi: end(a.hi, 1.0),
        };
        v.round(0.0, Op::Exp2)
    }

    /// `log2(a)`: 2⁻²¹ absolute inside [0.5, 2] (half column: 2⁻⁷), 3 ULP outside.
    #[must_use]
    pub fn log2(self) -> Self {
        let a = self.operand(Op::Log2);
        let inside = if half(Op::Log2) {
            2f64.powi(-7)
        } else {
            2f64.powi(-21)
        };
        // log2(0) is −∞ exactly; every other value gets its bound.
        let bound = |x: f64, v: f64| {
            if x <= 0.0 {
                0.0
            } else if (0.5..=2.0).contains(&x) {
                inside
            } else {
                3.0 * unit(v, Op::Log2)
            }
        };
        let (lo, hi) = (a.lo.max(0.0).log2(), a.hi.max(0.0).log2());
        Iv {
            lo: lo - bound(a.lo, lo),
            hi: hi + bound(a.hi, hi),
        }
    }

    /// `pow(a, y)`, inherited from `exp2(y · log2(a))`, for a ≥ 0 and y > 0
    /// (where a = 0 gives 0 exactly: log2 0 = −∞, exp2 −∞ = 0).
    #[must_use]
    pub fn pow(self, y: Iv) -> Self {
        inherit(Op::Pow, || {
            let l = self.log2();
            let product = l.mul_exact(y.operand(Op::Mul));
            let product = Iv {
                lo: if product.lo.is_finite() {
                    product.lo - unit(product.lo, Op::Mul)
                } else {
                    f64::NEG_INFINITY
                },
                hi: if product.hi.is_finite() {
                    product.hi + unit(product.hi, Op::Mul)
                } else {
                    product.hi
                },
            };
            let e = product.exp2();
            Iv {
                lo: if e.lo.is_nan() { 0.0 } else { e.lo.max(0.0) },
                hi: e.hi,
            }
        })
    }
}

/// A fragment input as the shader reads it: kept to binary16 where the
/// input is relaxed.
#[must_use]
pub fn input(v: Iv) -> Iv {
    v.operand(Op::Inputs)
}

/// The 8-bit codes a value in `iv` may become (clamp to [0, 1], scale by 255,
/// either of the two nearest integers): `lo..=hi`.
#[must_use]
pub fn allowed_codes(iv: Iv) -> (u8, u8) {
    let lo = (iv.lo.clamp(0.0, 1.0) * 255.0).floor() as u8;
    let hi = (iv.hi.clamp(0.0, 1.0) * 255.0).ceil() as u8;
    (lo, hi)
}
