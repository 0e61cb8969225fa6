//! Vectors of intervals ([`Iv3`]): sums in any order, the matrix product of
//! the vertex stage, the GLSL vector functions (`dot`, `normalize`,
//! `length`, `reflect`, and the guarded `safeNormalize`) with the precision
//! they inherit from their definitions, and the component-wise helpers.

use super::conditioning::{self, Cause};
use super::iv::Iv;
use super::precision::{inherit, unit, Op};

/// A vector of three intervals.
pub type Iv3 = [Iv; 3];

/// The exact vector `v`.
#[must_use]
pub fn point3(v: glam::DVec3) -> Iv3 {
    [Iv::point(v.x), Iv::point(v.y), Iv::point(v.z)]
}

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
    use crate::reference::model::{NORMALIZE_HUGE, NORMALIZE_TINY};
    let (tiny, huge) = (f64::from(NORMALIZE_TINY), f64::from(NORMALIZE_HUGE));
    let m_lo = v.iter().map(|c| c.min_magnitude()).fold(0.0, f64::max);
    let m_hi = v.iter().map(|c| c.magnitude()).fold(0.0, f64::max);
    let widest = v.iter().map(|c| c.hi - c.lo).fold(0.0, f64::max);
    if m_hi > 0.0 && widest > 0.01 * m_lo {
        // Its direction is barely determined (`conditioning`).
        conditioning::note(Cause::NearZeroVector);
    }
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

/// `a − b` per component.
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
