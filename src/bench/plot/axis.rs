//! A logarithmic axis over whole decades, and its ticks: a gridline at
//! every decade, and fainter ones at 2…9 times it, where the eye reads a
//! value off a log scale.

/// An axis from 10^`lo` to 10^`hi`, `lo` and `hi` whole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LogAxis {
    lo: f64,
    hi: f64,
}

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
    /// The smallest range of whole decades that holds every value (one
    /// decade where there are none, or all are equal).
    pub(super) fn spanning(values: impl Iterator<Item = f64>) -> Self {
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if !lo.is_finite() {
            return LogAxis { lo: 0.0, hi: 1.0 };
        }
        let (lo, hi) = (lo.log10().floor(), hi.log10().ceil());
        LogAxis {
            lo,
            hi: if hi > lo { hi } else { lo + 1.0 },
        }
    }

    /// How many decades it spans.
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
        let mut out = Vec::new();
        for decade in self.lo as i32..=self.hi as i32 {
            let multiples = if decade == self.hi as i32 { 1 } else { 9 };
            for m in 1..=multiples {
                let kind = match m {
                    1 => TickKind::Decade,
                    2 | 5 => TickKind::Half,
                    _ => TickKind::Minor,
                };
                out.push(Tick {
                    value: f64::from(m) * 10f64.powi(decade),
                    kind,
                });
            }
        }
        out
    }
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
    fn an_axis_spans_whole_decades_and_ticks_each_multiple() {
        let axis = LogAxis::spanning([0.58, 212.0].into_iter());
        assert_eq!(axis, LogAxis { lo: -1.0, hi: 3.0 });
        assert_eq!(axis.decades(), 4.0);
        assert!((axis.fraction(1.0) - 0.25).abs() < 1e-12);
        let ticks = axis.ticks();
        // Nine per decade, and the last decade's own line.
        assert_eq!(ticks.len(), 4 * 9 + 1);
        assert_eq!(ticks[0].kind, TickKind::Decade);
        assert_eq!(ticks[1].kind, TickKind::Half);
        assert_eq!(ticks[2].kind, TickKind::Minor);
        let labels: Vec<String> = [0.1, 0.2, 1.0, 5.0, 500.0, 0.05].map(format_tick).into();
        assert_eq!(labels, ["0.1", "0.2", "1", "5", "500", "0.05"]);
        // No values: one decade.
        assert_eq!(LogAxis::spanning(std::iter::empty()).decades(), 1.0);
    }
}
