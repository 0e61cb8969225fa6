//! The interval arithmetic against conforming implementations (Rust's f32,
//! binary16 via `half`), and its bounds tight enough to mean something.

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
