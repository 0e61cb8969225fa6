//! A logarithmic axis from a 1, 2 or 5 times a power of ten to another,
//! and its ticks: a gridline at every decade, and fainter ones at 2…9 times
//! it, where the eye reads a value off a log scale.

/// An axis from 10^`lo` to 10^`hi`, each end 1, 2 or 5 times a power of ten.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LogAxis {
    lo: f64,
    hi: f64,
}

/// The room kept at each end, as a factor: 0.06 decades.
const ROOM: f64 = 1.15;

/// What a tick marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum TickKind {
    /// A power of ten: a gridline and a label.
    Decade,
    /// 2 or 5 times a power of ten: a faint gridline, labelled where the
    /// decades are far enough apart.
    Half,
    /// The other multiples: a faint gridline only.
    Minor,
}

/// One tick of a [`LogAxis`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Tick {
    /// The value it marks.
    pub value: f64,
    /// Its kind.
    pub kind: TickKind,
}

impl LogAxis {
    /// The smallest range from a 1, 2 or 5 times a power of ten to another
    /// that holds every value with a little room at each end, so that no
    /// marker sits on the frame (one decade where there are no values).
    pub(super) fn spanning(values: impl Iterator<Item = f64>) -> Self {
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if !lo.is_finite() {
            return LogAxis { lo: 0.0, hi: 1.0 };
        }
        let (lo, hi) = (
            round_125(lo / ROOM, false).log10(),
            round_125(hi * ROOM, true).log10(),
        );
        LogAxis {
            lo,
            hi: if hi > lo { hi } else { lo + 1.0 },
        }
    }

    /// How many decades it spans (not always whole).
    #[must_use]
    pub(super) fn decades(&self) -> f64 {
        self.hi - self.lo
    }

    /// Where `value` lies, 0 at the low end, 1 at the high end.
    #[must_use]
    pub(super) fn fraction(&self, value: f64) -> f64 {
        (value.log10() - self.lo) / (self.hi - self.lo)
    }

    /// Every tick from the low end to the high end, in increasing order.
    #[must_use]
    pub(super) fn ticks(&self) -> Vec<Tick> {
        // A hair of slack, so that an end that is a tick stays one.
        let within = |v: f64| (self.lo - 1e-9..=self.hi + 1e-9).contains(&v.log10());
        let mut out = Vec::new();
        for decade in self.lo.floor() as i32..=self.hi.ceil() as i32 {
            for m in 1..=9 {
                let kind = match m {
                    1 => TickKind::Decade,
                    2 | 5 => TickKind::Half,
                    _ => TickKind::Minor,
                };
                let value = f64::from(m) * 10f64.powi(decade);
                if within(value) {
                    out.push(Tick { value, kind });
                }
            }
        }
        out
    }
}

/// `value` rounded to 1, 2 or 5 times a power of ten: down, or `up`.
fn round_125(value: f64, up: bool) -> f64 {
    let decade = 10f64.powf(value.log10().floor());
    let m = value / decade;
    let steps = [1.0, 2.0, 5.0, 10.0];
    let step = if up {
        steps.into_iter().find(|s| *s >= m - 1e-9).unwrap_or(10.0)
    } else {
        steps
            .into_iter()
            .rev()
            .find(|s| *s <= m + 1e-9)
            .unwrap_or(1.0)
    };
    step * decade
}

/// `value` (a tick's: one digit times a power of ten) as a label: `0.05`,
/// `0.2`, `1`, `500`.
#[must_use]
pub(super) fn format_tick(value: f64) -> String {
    let decimals = (-value.log10().floor()).max(0.0) as usize;
    format!("{value:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_axis_spans_1_2_5_ends_and_ticks_each_multiple() {
        let axis = LogAxis::spanning([0.58, 212.0].into_iter());
        // 0.5 to 500: three decades.
        assert!((axis.decades() - 3.0).abs() < 1e-12, "{axis:?}");
        assert!((axis.fraction(5.0) - 1.0 / 3.0).abs() < 1e-12);
        let ticks = axis.ticks();
        // 0.5..0.9, then nine per decade to 400, then 500.
        assert_eq!(ticks.len(), 5 + 2 * 9 + 5);
        assert_eq!(ticks[0].kind, TickKind::Half);
        assert!((ticks[0].value - 0.5).abs() < 1e-12);
        assert_eq!(ticks[5].kind, TickKind::Decade);
        assert_eq!(ticks[6].kind, TickKind::Half);
        assert_eq!(ticks[7].kind, TickKind::Minor);
        assert!((ticks[ticks.len() - 1].value - 500.0).abs() < 1e-9);
        // A value at a 1-2-5 end gets room beyond it: 0.2 to 20.
        let room = LogAxis::spanning([0.5, 15.0].into_iter());
        assert!((room.decades() - 2.0).abs() < 1e-12, "{room:?}");
        let labels: Vec<String> = [0.1, 0.2, 1.0, 5.0, 500.0, 0.05].map(format_tick).into();
        assert_eq!(labels, ["0.1", "0.2", "1", "5", "500", "0.05"]);
        // No values: one decade.
        assert_eq!(LogAxis::spanning(std::iter::empty()).decades(), 1.0);
    }
}
