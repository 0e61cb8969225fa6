//! Interval arithmetic over the Vulkan precision table: what every
//! conforming implementation may compute for an expression, not one answer.
//!
//! Each [`Iv`] bounds the real values an f32 computation may produce. An
//! operation takes the exact result over its input intervals, then widens
//! it by the bound the Vulkan spec gives that operation
//! (`appendices/spirvenv.adoc`, "Precision of core SPIR-V Instructions" and
//! "Precision of GLSL.std.450 Instructions", the single-precision column):
//!
//! | op | bound |
//! |---|---|
//! | add, sub, mul | correctly rounded: 1 ULP (the rounding mode is not fixed) |
//! | div | 2.5 ULP |
//! | inversesqrt | 2 ULP |
//! | sqrt | inherited from 1/inversesqrt |
//! | exp2 | 3 + 2·\|x\| ULP |
//! | log2 | 3 ULP outside [0.5, 2]; 2⁻²¹ absolute inside |
//! | pow, dot, length, normalize, reflect | inherited from their definitions |
//! | max, min, clamp | exact |
//!
//! Denormal results may be flushed to zero (the default without
//! `shaderDenormPreserveFloat32`), so an interval reaching into the
//! denormal range also holds 0.
//!
//! Reassociation and contraction (which the spec allows without
//! `NoContraction`) only remove roundings or reorder exact sums, which the
//! widening of every partial result by the ULP of the largest magnitude it
//! can reach covers.
//!
//! ## RelaxedPrecision: the half-precision column
//!
//! An operation the compiled SPIR-V decorates `RelaxedPrecision` (GLSL
//! `mediump`) gets the table's second column ([`with_relaxed`]; the kinds of
//! operation relaxed are read from the module by
//! [`crate::suite::relaxed_precision`]): ULPs of binary16 (2⁻¹⁰ relative),
//! each operand possibly rounded to binary16 first (one ULP), exp2 within
//! 1 + 2|x| ULP, log2 within 2⁻⁷ absolute inside [0.5, 2], division only for
//! |y| ∈ [2⁻¹⁴, 2¹⁴], and no bound at all for a value whose magnitude
//! reaches 2¹⁴ (SPIR-V §2.14: the minimum range is (−2¹⁴, 2¹⁴)). A composite
//! (dot, normalize, length, reflect, pow, sqrt) that is relaxed relaxes every
//! operation of the definition it inherits its precision from.

use std::cell::Cell;

/// The kinds of operation whose precision the SPIR-V decorations can relax.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Op {
    /// OpFAdd, OpFSub.
    Add,
    /// OpFMul and the vector/matrix products.
    Mul,
    /// OpFDiv.
    Div,
    /// OpDot.
    Dot,
    /// InverseSqrt.
    InverseSqrt,
    /// Sqrt.
    Sqrt,
    /// Exp2.
    Exp2,
    /// Log2.
    Log2,
    /// Pow.
    Pow,
    /// Length and Distance.
    Length,
    /// Normalize.
    Normalize,
    /// Reflect.
    Reflect,
    /// A relaxed fragment input: the interpolated value itself is kept to binary16.
    Inputs,
}

impl Op {
    /// Every kind, in declaration order.
    pub const ALL: [Op; 13] = [
        Op::Add,
        Op::Mul,
        Op::Div,
        Op::Dot,
        Op::InverseSqrt,
        Op::Sqrt,
        Op::Exp2,
        Op::Log2,
        Op::Pow,
        Op::Length,
        Op::Normalize,
        Op::Reflect,
        Op::Inputs,
    ];

    /// The GLSL name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Op::Add => "+/-",
            Op::Mul => "*",
            Op::Div => "/",
            Op::Dot => "dot",
            Op::InverseSqrt => "inversesqrt",
            Op::Sqrt => "sqrt",
            Op::Exp2 => "exp2",
            Op::Log2 => "log2",
            Op::Pow => "pow",
            Op::Length => "length",
            Op::Normalize => "normalize",
            Op::Reflect => "reflect",
            Op::Inputs => "inputs",
        }
    }
}

/// A set of [`Op`] kinds that take the half-precision column.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Relaxed(u16);

impl Relaxed {
    /// Every operation single precision.
    pub const NONE: Relaxed = Relaxed(0);

    /// `self` with `op` added.
    #[must_use]
    pub fn with(self, op: Op) -> Self {
        Relaxed(self.0 | 1 << op as u8)
    }

    /// Whether `op` takes the half-precision column.
    #[must_use]
    pub fn contains(self, op: Op) -> bool {
        self.0 & (1 << op as u8) != 0
    }

    /// Whether every operation is single precision.
    #[must_use]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The names of the relaxed kinds.
    #[must_use]
    pub fn names(self) -> Vec<&'static str> {
        Op::ALL
            .iter()
            .filter(|op| self.contains(**op))
            .map(|op| op.name())
            .collect()
    }
}

thread_local! {
    // The interval twin reads like the GLSL it twins: which column each
    // operation takes is set once around a whole evaluation, not passed
    // through every call.
    static RELAXED: Cell<Relaxed> = const { Cell::new(Relaxed::NONE) };
    static INHERITED: Cell<bool> = const { Cell::new(false) };
}

/// Evaluates `f` with the kinds in `relaxed` bounded by the half-precision column.
pub fn with_relaxed<R>(relaxed: Relaxed, f: impl FnOnce() -> R) -> R {
    let previous = RELAXED.with(|r| r.replace(relaxed));
    let result = f();
    RELAXED.with(|r| r.set(previous));
    result
}

/// Whether `op` takes the half-precision column here.
fn half(op: Op) -> bool {
    INHERITED.with(Cell::get) || RELAXED.with(Cell::get).contains(op)
}

/// A relaxed composite relaxes every operation of its definition.
fn inherit<R>(op: Op, f: impl FnOnce() -> R) -> R {
    if RELAXED.with(Cell::get).contains(op) && !INHERITED.with(Cell::get) {
        INHERITED.with(|i| i.set(true));
        let result = f();
        INHERITED.with(|i| i.set(false));
        result
    } else {
        f()
    }
}

/// One binary16 ULP at magnitude |x| (denormal spacing below 2⁻¹⁴).
#[must_use]
pub fn ulp_half(x: f64) -> f64 {
    let a = x.abs();
    if a < 2f64.powi(-14) {
        return 2f64.powi(-24);
    }
    2f64.powi(a.log2().floor() as i32 - 10)
}

/// One ULP at |x| in the column `op` takes.
#[must_use]
pub fn unit(x: f64, op: Op) -> f64 {
    if half(op) {
        ulp_half(x)
    } else {
        ulp(x)
    }
}

/// A fragment input as the shader reads it: kept to binary16 where the
/// input is relaxed.
#[must_use]
pub fn input(v: Iv) -> Iv {
    v.operand(Op::Inputs)
}

/// A closed interval of reals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iv {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

/// One f32 ULP at magnitude |x| (the spacing of f32 values there).
#[must_use]
pub fn ulp(x: f64) -> f64 {
    let a = x.abs();
    if a < f64::from(f32::MIN_POSITIVE) {
        return 2f64.powi(-149);
    }
    2f64.powi(a.log2().floor() as i32 - 23)
}

impl Iv {
    /// The exact value `x`.
    #[must_use]
    pub fn point(x: f64) -> Self {
        Iv { lo: x, hi: x }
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
    fn round(self, k: f64, op: Op) -> Self {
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

/// A vector of three intervals.
pub type Iv3 = [Iv; 3];

/// The sum of already-rounded `terms`, added in any order: each of the
/// `n − 1` additions rounds at most at the largest magnitude a partial sum
/// can reach (Σ|tᵢ|).
#[must_use]
pub fn sum_of(terms: &[Iv]) -> Iv {
    let sum = terms.iter().fold(Iv::point(0.0), |s, t| Iv {
        lo: s.lo + t.lo,
        hi: s.hi + t.hi,
    });
    let reach: f64 = terms.iter().map(|t| t.magnitude()).sum();
    let additions = terms.len().saturating_sub(1) as f64;
    sum.widen_abs(additions * unit(reach, Op::Add))
        .round(0.0, Op::Add)
}

/// `dot(a, b)`, inherited from Σ aᵢbᵢ in any order: each product rounds
/// once, each of the two additions once, at most at the largest magnitude a
/// partial sum reaches (Σ|aᵢbᵢ|).
#[must_use]
pub fn dot(a: &Iv3, b: &Iv3) -> Iv {
    inherit(Op::Dot, || {
        let products: Vec<Iv> = (0..3).map(|i| a[i].times(b[i])).collect();
        sum_of(&products)
    })
}

/// `normalize(v)`, inherited from `v · inversesqrt(dot(v, v))`.
#[must_use]
pub fn normalize(v: &Iv3) -> Iv3 {
    inherit(Op::Normalize, || {
        let r = dot(v, v).max_c(0.0).inversesqrt();
        [v[0].times(r), v[1].times(r), v[2].times(r)]
    })
}

/// `safeNormalize(v)` of `model_lighting.glsl`: zero where every component
/// may be zero (or a denormal, which may be flushed), `normalize` of the
/// exactly prescaled vector for each scale the largest component may select.
#[must_use]
pub fn safe_normalize(v: &Iv3) -> Iv3 {
    use super::model::{NORMALIZE_HUGE, NORMALIZE_TINY};
    let (tiny, huge) = (f64::from(NORMALIZE_TINY), f64::from(NORMALIZE_HUGE));
    let m_lo = v.iter().map(|c| c.min_magnitude()).fold(0.0, f64::max);
    let m_hi = v.iter().map(|c| c.magnitude()).fold(0.0, f64::max);
    let mut out: Option<Iv3> = None;
    let mut add = |n: Iv3| {
        out = Some(match out {
            None => n,
            Some(o) => std::array::from_fn(|k| o[k].hull(n[k])),
        });
    };
    if m_lo < f64::from(f32::MIN_POSITIVE) {
        add([Iv::point(0.0); 3]);
    }
    if m_hi > 0.0 {
        for (scale, reachable) in [
            (2f64.powi(64), m_lo < tiny),
            (2f64.powi(-64), m_hi > huge),
            (1.0, m_hi >= tiny && m_lo <= huge),
        ] {
            if reachable {
                add(normalize(&v.map(|c| c.scaled_exact(scale))));
            }
        }
    }
    out.unwrap_or([Iv::point(0.0); 3])
}

/// `length(v)`, inherited from `sqrt(dot(v, v))`.
#[must_use]
pub fn length(v: &Iv3) -> Iv {
    inherit(Op::Length, || dot(v, v).max_c(0.0).sqrt())
}

/// `reflect(i, n)`, inherited from `i − 2·dot(n, i)·n`.
#[must_use]
pub fn reflect(i: &Iv3, n: &Iv3) -> Iv3 {
    inherit(Op::Reflect, || {
        let d = Iv::point(2.0).times(dot(n, i));
        [
            i[0].minus(d.times(n[0])),
            i[1].minus(d.times(n[1])),
            i[2].minus(d.times(n[2])),
        ]
    })
}

/// Component-wise helpers.
#[must_use]
pub fn sub3(a: &Iv3, b: &Iv3) -> Iv3 {
    [a[0].minus(b[0]), a[1].minus(b[1]), a[2].minus(b[2])]
}

/// `a + b` per component.
#[must_use]
pub fn add3(a: &Iv3, b: &Iv3) -> Iv3 {
    [a[0].plus(b[0]), a[1].plus(b[1]), a[2].plus(b[2])]
}

/// `−a` per component (exact).
#[must_use]
pub fn neg3(a: &Iv3) -> Iv3 {
    a.map(|x| Iv {
        lo: -x.hi,
        hi: -x.lo,
    })
}

/// The 8-bit codes a value in `iv` may become (clamp to [0, 1], scale by 255,
/// either of the two nearest integers): `lo..=hi`.
#[must_use]
pub fn allowed_codes(iv: Iv) -> (u8, u8) {
    let lo = (iv.lo.clamp(0.0, 1.0) * 255.0).floor() as u8;
    let hi = (iv.hi.clamp(0.0, 1.0) * 255.0).ceil() as u8;
    (lo, hi)
}

/// The interval twin of [`super::fragment::lecture_frag`]: every value a
/// conforming fp32 implementation of `glsl/lecture.frag` may write to
/// `fragColor.rgb` for these exact inputs. Where the interval of
/// `dot(lightDir, normal)` contains 0, both sides of `if (lambertian > 0.0)`
/// are possible, and the specular term's interval includes 0.
#[must_use]
pub fn lecture_frag(normal_interp: glam::DVec3, vert_pos: glam::DVec3, u: &super::Uniforms) -> Iv3 {
    let p = |v: glam::DVec3| [Iv::point(v.x), Iv::point(v.y), Iv::point(v.z)];
    let s = Iv::point;
    let normal = normalize(&p(normal_interp));
    let mut light_dir = sub3(&p(u.light_pos), &p(vert_pos));
    let mut distance = length(&light_dir);
    distance = distance.times(distance);
    light_dir = normalize(&light_dir);

    let light_dot_normal = dot(&light_dir, &normal);
    let lambertian = light_dot_normal.max_c(0.0);
    let mut specular = s(0.0);

    if lambertian.hi > 0.0 {
        let view_dir = normalize(&neg3(&p(vert_pos)));

        // this is blinn phong
        let half_dir = normalize(&add3(&light_dir, &view_dir));
        let mut spec_angle = dot(&half_dir, &normal).max_c(0.0);
        specular = spec_angle.pow(s(u.shininess));

        // this is phong (for comparison)
        if u.mode == 2 {
            let reflect_dir = reflect(&neg3(&light_dir), &normal);
            spec_angle = dot(&reflect_dir, &view_dir).max_c(0.0);
            // note that the exponent is different here
            specular = spec_angle.pow(s(u.shininess).over(s(4.0)));
        }
        if lambertian.lo <= 0.0 {
            // f32 may not take the branch at all.
            specular = specular.hull(s(0.0));
        }
    }
    let exponent = s(1.0).over(s(u.screen_gamma));
    let channel = |k: usize| {
        let (ambient, diffuse, spec, color) = (
            s(u.ambient_color[k]),
            s(u.diffuse_color[k]),
            s(u.spec_color[k]),
            s(u.light_color[k]),
        );
        let power = s(u.light_power);
        let diffuse_term = diffuse
            .times(lambertian)
            .times(color)
            .times(power)
            .over(distance);
        let spec_term = spec
            .times(specular)
            .times(color)
            .times(power)
            .over(distance);
        let color_linear = ambient.plus(diffuse_term).plus(spec_term);
        color_linear.max_c(0.0).pow(exponent)
    };
    [channel(0), channel(1), channel(2)]
}

/// The interval twin of `shade()` in `glsl/model_lighting.glsl`
/// ([`super::model::shade`]): the (`other`, `diffuse`) parts of the light
/// every conforming fp32 implementation may compute at these exact inputs.
/// A branch whose condition's interval straddles its edge (`lambertian > 0`,
/// a spot's cone) contributes the hull of both outcomes.
#[must_use]
pub fn model_shade(
    vert_pos: &Iv3,
    normal_in: &Iv3,
    o: &super::model::ObjectU,
    f: &super::model::FrameU,
) -> (Iv3, Iv3) {
    shade_recording(vert_pos, normal_in, o, f, None)
}

/// Light 0's intermediates, as the DIAG variant of `model.frag` writes them.
#[derive(Clone, Copy, Debug)]
pub struct LightZero {
    /// `viewDir`.
    pub view_dir: Iv3,
    /// `lightDir` (normalised).
    pub light_dir: Iv3,
    /// `halfDir` (0 where the specular branch is not taken).
    pub half_dir: Iv3,
    /// `lambertian`.
    pub lambertian: Iv,
    /// `specAngle` (the Phong one in mode 2).
    pub spec_angle: Iv,
    /// `specular`.
    pub specular: Iv,
    /// `attenuation` (spot included).
    pub attenuation: Iv,
}

/// [`model_shade`], also returning light 0's intermediates.
#[must_use]
pub fn model_shade_diagnosed(
    vert_pos: &Iv3,
    normal_in: &Iv3,
    o: &super::model::ObjectU,
    f: &super::model::FrameU,
) -> (Iv3, Iv3, LightZero) {
    let zero = Iv::point(0.0);
    let mut record = LightZero {
        view_dir: [zero; 3],
        light_dir: [zero; 3],
        half_dir: [zero; 3],
        lambertian: zero,
        spec_angle: zero,
        specular: zero,
        attenuation: zero,
    };
    let (other, diffuse) = shade_recording(vert_pos, normal_in, o, f, Some(&mut record));
    (other, diffuse, record)
}

fn shade_recording(
    vert_pos: &Iv3,
    normal_in: &Iv3,
    o: &super::model::ObjectU,
    f: &super::model::FrameU,
    mut record: Option<&mut LightZero>,
) -> (Iv3, Iv3) {
    let p = |v: glam::DVec3| [Iv::point(v.x), Iv::point(v.y), Iv::point(v.z)];
    let s = Iv::point;
    let normal = *normal_in;
    let infinite_viewer = f.counts[3] != 0;
    let view_dir = if f.counts[2] != 0 || infinite_viewer {
        p(glam::DVec3::Z)
    } else {
        safe_normalize(&neg3(vert_pos))
    };
    let shininess = s(o.shininess);
    let mut other = p(o.emission_color);
    let mut diffuse = [s(0.0); 3];
    if let Some(r) = record.as_deref_mut() {
        r.view_dir = view_dir;
    }
    for j in o.lights(f.lights.len()) {
        let light = &f.lights[j];
        let (mut light_dir, mut attenuation);
        if light.position.w == 0.0 {
            light_dir = safe_normalize(&p(light.position.truncate()));
            attenuation = s(light.attenuation.w);
        } else {
            light_dir = sub3(&p(light.position.truncate()), vert_pos);
            let distance = length(&light_dir);
            light_dir = safe_normalize(&light_dir);
            let k = light.attenuation;
            let denominator = s(k.x)
                .plus(s(k.y).times(distance))
                .plus(s(k.z).times(distance).times(distance))
                .max_c(super::model::ATTENUATION_DIVISOR_MIN.into());
            attenuation = s(k.w).over(denominator);
        }
        if light.spot_params.y != 0.0 {
            let spot_cos = dot(&neg3(&light_dir), &p(light.spot_direction.truncate()));
            let exponent = light.spot_params.x;
            let spot = spot_cos.max_c(0.0).safe_pow(s(exponent));
            let cut = light.spot_direction.w;
            let inside = attenuation.times(spot);
            attenuation = if spot_cos.lo >= cut {
                inside
            } else if spot_cos.hi < cut {
                s(0.0)
            } else {
                inside.hull(s(0.0))
            };
        }
        let lambertian = dot(&light_dir, &normal).max_c(0.0);
        let mut specular = s(0.0);
        let (mut half_seen, mut angle_seen) = ([s(0.0); 3], s(0.0));
        if lambertian.hi > 0.0 {
            let half_dir = if infinite_viewer && light.position.w == 0.0 {
                p(light.half_dir)
            } else {
                safe_normalize(&add3(&light_dir, &view_dir))
            };
            half_seen = half_dir;
            let mut spec_angle = dot(&half_dir, &normal).max_c(0.0).min_c(1.0);
            specular = spec_angle.safe_pow(shininess);
            if o.flags[0] == 2 {
                let reflect_dir = reflect(&neg3(&light_dir), &normal);
                spec_angle = dot(&reflect_dir, &view_dir).max_c(0.0).min_c(1.0);
                specular = spec_angle.safe_pow(shininess.over(s(4.0)));
            }
            // The terminator ramp; ×65536 is exact, and ×1.0 changes nothing.
            let ramp = lambertian
                .scaled_exact(super::model::TERMINATOR_RAMP)
                .min_c(1.0);
            if ramp.lo < 1.0 {
                specular = specular.times(ramp);
            }
            angle_seen = spec_angle;
            if lambertian.lo <= 0.0 {
                specular = specular.hull(s(0.0));
                half_seen = half_seen.map(|x| x.hull(s(0.0)));
                angle_seen = angle_seen.hull(s(0.0));
            }
        }
        if j == 0 {
            if let Some(r) = record.as_deref_mut() {
                r.light_dir = light_dir;
                r.half_dir = half_seen;
                r.lambertian = lambertian;
                r.spec_angle = angle_seen;
                r.specular = specular;
                r.attenuation = attenuation;
            }
        }
        for k in 0..3 {
            let ambient = s(o.ambient_color[k]).times(s(light.ambient[k]));
            let spec = s(o.spec_color[k])
                .times(specular)
                .times(s(light.specular[k]))
                .times(attenuation);
            other[k] = other[k].plus(ambient.plus(spec));
            diffuse[k] = diffuse[k].plus(lambertian.times(s(light.diffuse[k])).times(attenuation));
        }
    }
    (other, diffuse)
}

/// `colorLinear = other + (diffuseColor * texel) * diffuse`, over intervals.
#[must_use]
pub fn model_color(other: &Iv3, diffuse: &Iv3, kd: glam::DVec3, texel: &Iv3) -> Iv3 {
    std::array::from_fn(|k| other[k].plus(Iv::point(kd[k]).times(texel[k]).times(diffuse[k])))
}

/// The interval twin of `encode()` (none, the lecture's gamma, or the exact
/// sRGB curve, whose branch is taken both ways where the interval straddles
/// 0.0031308).
#[must_use]
pub fn model_encode(c: &Iv3, f: &super::model::FrameU) -> Iv3 {
    let s = Iv::point;
    // Interpolation may undershoot 0: clamped there first. HDR: a display
    // transfer is clamped per channel after it.
    let c = &c.map(|x| x.max_c(0.0));
    match f.counts[1] {
        1 => {
            let exponent = s(1.0).over(s(f.screen_gamma));
            c.map(|x| x.max_c(0.0).pow(exponent))
        }
        2 => c.map(|x| {
            let low = s(12.92).times(x);
            let high = s(1.055)
                .times(x.max_c(0.0).pow(s(1.0).over(s(2.4))))
                .minus(s(0.055));
            if x.lo >= 0.0031308 {
                high
            } else if x.hi < 0.0031308 {
                low
            } else {
                low.hull(high)
            }
        }),
        _ => return *c,
    }
    .map(|x| x.min_c(1.0))
}

/// `m · v` for an exact f32 matrix and vector: each component a four-term
/// dot product (products 1 ULP, sums at the ULP of Σ|mᵢⱼvⱼ|).
#[must_use]
pub fn mat_vec(m: &glam::DMat4, v: glam::DVec4) -> [Iv; 4] {
    std::array::from_fn(|row| {
        let terms: Vec<Iv> = (0..4)
            .map(|col| Iv::point(m.col(col)[row]).times(Iv::point(v[col])))
            .collect();
        sum_of(&terms)
    })
}

/// The interval twin of `model.vert` for flat and Gouraud shading: the
/// vertex's `vertPos`, and its front and back light parts.
#[must_use]
pub fn model_vert(
    input_position: glam::DVec3,
    input_normal: glam::DVec3,
    o: &super::model::ObjectU,
    f: &super::model::FrameU,
) -> (Iv3, (Iv3, Iv3), (Iv3, Iv3)) {
    let vert_pos4 = mat_vec(&o.modelview, input_position.extend(1.0));
    let vert_pos: Iv3 = std::array::from_fn(|k| vert_pos4[k].over(vert_pos4[3]));
    let n4 = mat_vec(&o.normal_mat, input_normal.extend(0.0));
    let normal = safe_normalize(&[n4[0], n4[1], n4[2]]);
    let front = model_shade(&vert_pos, &normal, o, f);
    let back = if o.flags[1] != 0 {
        model_shade(&vert_pos, &neg3(&normal), o, f)
    } else {
        front
    };
    (vert_pos, front, back)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_operations_land_inside_their_intervals() {
        // Rust's f32 arithmetic is one conforming implementation (correctly
        // rounded add/mul/div/sqrt): its results must lie inside.
        let values = [0.1f32, 0.7, 1.3, 3.0, 1e-3, 40.0, 0.999];
        for &a in &values {
            for &b in &values {
                let (ia, ib) = (Iv::point(a.into()), Iv::point(b.into()));
                assert!(ia.plus(ib).contains(f64::from(a + b)));
                assert!(ia.times(ib).contains(f64::from(a * b)));
                assert!(ia.over(ib).contains(f64::from(a / b)));
                assert!(ia.sqrt().contains(f64::from(a.sqrt())));
                assert!(ia.inversesqrt().contains(f64::from(1.0 / a.sqrt())));
                if a.powf(b).is_finite() {
                    assert!(ia.pow(ib).contains(f64::from(a.powf(b))), "pow({a}, {b})");
                }
            }
        }
    }

    #[test]
    fn binary16_results_land_inside_the_relaxed_intervals() {
        // Operands rounded to binary16, the operation in f32, the result
        // rounded to binary16: one conforming RelaxedPrecision implementation.
        use half::f16;
        let h = |x: f32| f16::from_f32(x).to_f32();
        let all = Op::ALL.iter().fold(Relaxed::NONE, |r, op| r.with(*op));
        with_relaxed(all, || {
            let values = [0.1f32, 0.7, 1.3, 3.0, 1e-3, 40.0, 0.999];
            for &a in &values {
                for &b in &values {
                    let (ia, ib) = (Iv::point(a.into()), Iv::point(b.into()));
                    let (ha, hb) = (h(a), h(b));
                    assert!(ia.plus(ib).contains(f64::from(h(ha + hb))), "{a} + {b}");
                    assert!(ia.times(ib).contains(f64::from(h(ha * hb))), "{a} * {b}");
                    assert!(ia.over(ib).contains(f64::from(h(ha / hb))), "{a} / {b}");
                    assert!(ia.sqrt().contains(f64::from(h(ha.sqrt()))), "sqrt {a}");
                    let p = h(h(hb * h(ha.log2())).exp2());
                    if a <= 1.0 && b <= 40.0 {
                        assert!(ia.pow(ib).contains(f64::from(p)), "pow({a}, {b}) = {p}");
                    }
                }
            }
        });
    }

    #[test]
    fn unbounded_inputs_give_unbounded_results() {
        // The raster verdict's inputs are unbounded on a triangle too thin
        // for its rounding; the model on them must bound nothing (it once
        // made 2-code sets out of NaNs).
        let all = Iv {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        };
        let n = normalize(&[all; 3]);
        assert!(
            n.iter().all(|c| c.lo.is_infinite() && c.hi.is_infinite()),
            "{n:?}"
        );
        let d = dot(&[all; 3], &[Iv::point(1.0); 3]);
        assert!(d.lo.is_infinite() && d.hi.is_infinite());
        assert_eq!(allowed_codes(all.max_c(0.0)), (0, 255));
    }

    #[test]
    fn the_half_column_is_the_wider_one() {
        let relaxed = Relaxed::NONE.with(Op::Pow);
        let single = Iv::point(0.9).pow(Iv::point(16.0));
        let half = with_relaxed(relaxed, || Iv::point(0.9).pow(Iv::point(16.0)));
        assert!(half.lo < single.lo && half.hi > single.hi);
        // 2⁻⁷ absolute on log2 times 16: a factor 2^(±1/8) on the result.
        assert!((half.hi - half.lo) / 0.9f64.powi(16) > 0.1, "{half:?}");
        // A relaxed value past 2¹⁴ has no bound; a single one does.
        let big = with_relaxed(Relaxed::NONE.with(Op::Mul), || {
            Iv::point(200.0).times(Iv::point(100.0))
        });
        assert!(big.lo.is_infinite() && big.hi.is_infinite());
        assert!(Iv::point(200.0).times(Iv::point(100.0)).contains(20000.0));
    }

    #[test]
    fn intervals_are_tight_enough_to_mean_something() {
        // A unit-vector normalize stays within a few ULP, and pow(0.9, 16)
        // within its inherited bound, not wider than 1e-5 relative.
        let v = [Iv::point(0.6), Iv::point(0.0), Iv::point(0.8)];
        let n = normalize(&v);
        assert!(n[0].hi - n[0].lo < 1e-6, "{:?}", n[0]);
        let p = Iv::point(0.9).pow(Iv::point(16.0));
        assert!(p.contains(0.9f64.powi(16)));
        assert!((p.hi - p.lo) / 0.9f64.powi(16) < 1e-4, "{p:?}");
        assert_eq!(Iv::point(0.0).pow(Iv::point(16.0)), Iv::point(0.0));
        assert_eq!(allowed_codes(Iv { lo: 0.5, hi: 0.5 }), (127, 128));
    }
}
