//! What a failing pixel says about the port: the channel that failed, the
//! reference's own parts of the linear colour there (the point estimate of
//! [`crate::reference::model`], not the interval), and, over a case's worst
//! failing pixels, which single part's change the codes fit
//! ([`explain_case`]). Explanation only: the verdict is decided before, and
//! none of this runs on a passing pixel.
//!
//! The fit is derived from the codes, not guessed: a code `c` is written
//! from an encoded value in `[(c − 1)/255, (c + 1)/255]` (the UNORM rule the
//! verdict uses, widened by the slack its allowed set has beyond that rule,
//! and by one more code on an `_SRGB` target), and the transfer is inverted
//! on that interval exactly. A part is `colour × scalar` (ambient
//! `k_a·I_a × 1`, diffuse `k_d·texel·I_d × N·L·attenuation`, specular
//! `k_s·I_s × specular·attenuation`, emission `k_e × 1`), so one scalar must
//! fit all three channels at once, with the other parts as the reference
//! has them.

use glam::DVec3;

use super::pass_rule::Codes;
use crate::model::params::Transfer;
use crate::reference::model::{srgb_decode, srgb_encode, LightTerms};

/// How many of a case's failing pixels (the worst) the fit looks at.
pub(super) const FIT_PIXELS: usize = 64;

/// The reference's linear colour at a pixel centre, taken apart.
#[derive(Clone, Debug)]
pub(super) struct PixelParts {
    /// The candidate triangle: (draw, primitive).
    pub(super) triangle: (usize, usize),
    /// `emissionColor.rgb`.
    pub(super) emission: DVec3,
    /// `diffuseColor.rgb * texel`.
    pub(super) kd_texel: DVec3,
    /// Every light's terms ([`crate::reference::model::shade_parts`]);
    /// interpolated from the corners for Gouraud shading, the provoking
    /// corner's for flat.
    pub(super) lights: Vec<LightTerms>,
    /// Per light, the colour its diffuse scalar `N·L · attenuation`
    /// multiplies: `I_d · k_d · texel`.
    pub(super) diffuse_colours: Vec<DVec3>,
    /// Per light, the colour its specular scalar `specular · attenuation`
    /// multiplies: `k_s · I_s`.
    pub(super) specular_colours: Vec<DVec3>,
    /// Phong's `R·V` rather than Blinn–Phong's `N·H`.
    pub(super) phong: bool,
    /// The output transfer, `_SRGB` target included.
    pub(super) transfer: Transfer,
}

/// One part of the linear colour: `colour × scalar`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Part {
    /// "the ambient part", "light 1's diffuse part", ...
    pub(super) name: String,
    /// The colour the scalar multiplies (the part's value at scalar 1).
    pub(super) colour: DVec3,
    /// The reference's scalar here.
    pub(super) scalar: f64,
}

impl Part {
    fn value(&self) -> DVec3 {
        self.colour * self.scalar
    }
}

impl PixelParts {
    /// The parts of the linear colour: emission, then ambient, diffuse and
    /// specular (per light where there are several).
    pub(super) fn parts(&self) -> Vec<Part> {
        let mut parts = vec![Part {
            name: "the emission part".into(),
            colour: self.emission,
            scalar: 1.0,
        }];
        let several = self.lights.len() > 1;
        let name = |what: &str, j: usize| {
            if several {
                format!("light {j}'s {what} part")
            } else {
                format!("the {what} part")
            }
        };
        for l in &self.lights {
            parts.push(Part {
                name: name("ambient", l.j),
                colour: l.ambient,
                scalar: 1.0,
            });
        }
        // The colours come from the light and the material, not from the
        // terms: a term that is 0 here (specular past the terminator) still
        // has the colour a port that computes it otherwise would show.
        for (l, colour) in self.lights.iter().zip(&self.diffuse_colours) {
            parts.push(Part {
                name: name("diffuse", l.j),
                colour: *colour,
                scalar: l.lambertian * l.attenuation,
            });
        }
        for (l, colour) in self.lights.iter().zip(&self.specular_colours) {
            parts.push(Part {
                name: name("specular", l.j),
                colour: *colour,
                scalar: l.specular * l.attenuation,
            });
        }
        parts
    }

    /// `light.other + (k_d * texel) * light.diffuse`, summed as the shader
    /// sums it.
    pub(super) fn linear(&self) -> DVec3 {
        let mut other = self.emission;
        let mut diffuse = DVec3::ZERO;
        for l in &self.lights {
            other += l.ambient + l.specular_term;
            diffuse += l.diffuse;
        }
        other + self.kd_texel * diffuse
    }

    /// The per-light intermediates, in words.
    fn intermediates(&self) -> String {
        let angle = if self.phong { "R·V" } else { "N·H" };
        self.lights
            .iter()
            .map(|l| {
                // The shader computes no specular angle where N·L ≤ 0.
                let spec_angle = if l.lambertian > 0.0 {
                    format!("{:.4}", l.spec_angle)
                } else {
                    "not computed (N·L ≤ 0)".into()
                };
                format!(
                    "light {}: N·L {:.4}, {angle} {spec_angle}, attenuation {:.4}, spot {:.4}",
                    l.j, l.lambertian, l.attenuation, l.spot
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    }

    /// The intermediates a part's change may track: (name, value).
    fn light_terms(&self) -> Vec<(String, f64)> {
        let angle = if self.phong { "R·V" } else { "N·H" };
        self.lights
            .iter()
            .flat_map(|l| {
                [
                    (format!("light {}'s attenuation", l.j), l.attenuation),
                    (format!("light {}'s spot factor", l.j), l.spot),
                    (format!("light {}'s N·L", l.j), l.lambertian),
                    (format!("light {}'s {angle}", l.j), l.spec_angle),
                ]
            })
            .collect()
    }
}

/// The encoded value of a linear channel `c`, as `encode()` (or the
/// `_SRGB` store) writes it.
pub(super) fn encode(c: f64, transfer: Transfer) -> f64 {
    let c = c.max(0.0);
    match transfer {
        Transfer::Gamma(g) => c.powf(1.0 / g).min(1.0),
        Transfer::Srgb | Transfer::SrgbTarget => srgb_encode(c.min(1.0)).min(1.0),
        Transfer::Linear => c,
    }
}

/// The linear values a channel written as `code` may have had: the UNORM
/// rule's encoded interval widened by `slack` codes (and one more on an
/// `_SRGB` target), through the inverse transfer. Unbounded below at code
/// ≤ 1 + slack (the transfer clamps negatives to 0) and above at 255 (it
/// clamps at 1).
pub(super) fn linear_interval(code: u8, slack: f64, transfer: Transfer) -> (f64, f64) {
    let slack = slack
        + if transfer == Transfer::SrgbTarget {
            1.0
        } else {
            0.0
        };
    let v_lo = (f64::from(code) - 1.0 - slack) / 255.0;
    let v_hi = (f64::from(code) + 1.0 + slack) / 255.0;
    let decode = |v: f64| match transfer {
        Transfer::Gamma(g) => v.powf(g),
        Transfer::Srgb | Transfer::SrgbTarget => srgb_decode(v),
        Transfer::Linear => v,
    };
    let lo = if v_lo <= 0.0 {
        f64::NEG_INFINITY
    } else {
        decode(v_lo)
    };
    let hi = if code == 255 || v_hi >= 1.0 {
        f64::INFINITY
    } else {
        decode(v_hi)
    };
    (lo, hi)
}

/// A failing pixel, with what the explanation needs of it.
#[derive(Clone, Debug)]
pub(super) struct FailingPixel {
    /// Where.
    pub(super) at: (u32, u32),
    /// Its RGBA codes.
    pub(super) code: [u8; 4],
    /// The allowed set it was judged against (the nearest).
    pub(super) nearest: Codes,
    /// Codes outside, worst channel.
    pub(super) miss: u32,
    /// The reference's parts there, where one candidate triangle was judged
    /// (none for the background or a resolved multisample pixel).
    pub(super) parts: Option<PixelParts>,
}

const CHANNEL: [&str; 3] = ["R", "G", "B"];

impl FailingPixel {
    /// The channels outside their allowed codes.
    fn failing_channels(&self) -> Vec<usize> {
        (0..3)
            .filter(|&k| self.code[k] < self.nearest[k].0 || self.code[k] > self.nearest[k].1)
            .collect()
    }

    /// The pixel in words: the failing channel(s) with their code and
    /// range, the others in theirs, then the reference's parts of each
    /// failing channel and the lights' intermediates.
    pub(super) fn describe(&self, class: &str) -> String {
        let failing = self.failing_channels();
        let mut bad: Vec<String> = failing
            .iter()
            .map(|&k| {
                let (lo, hi) = self.nearest[k];
                let c = self.code[k];
                let by = lo.saturating_sub(c).max(c.saturating_sub(hi));
                format!("{} code {c} outside {lo}..={hi} (by {by})", CHANNEL[k])
            })
            .collect();
        if self.code[3] != 255 {
            bad.push(format!("A code {} outside 255..=255", self.code[3]));
        }
        let good: Vec<String> = (0..3)
            .filter(|k| !failing.contains(k))
            .map(|k| {
                let (lo, hi) = self.nearest[k];
                format!("{} {} in {lo}..={hi}", CHANNEL[k], self.code[k])
            })
            .collect();
        let mut text = format!("{class} pixel: {}", bad.join(", "));
        if !good.is_empty() {
            text.push_str(&format!("; {}", good.join(", ")));
        }
        match &self.parts {
            Some(parts) => text.push_str(&format!("; {}", reference_text(parts, &failing))),
            None => text.push_str("; no one triangle judged here (background or resolved samples)"),
        }
        text
    }
}

/// The reference at a pixel in words: each failing channel's parts, its
/// linear value and its encoded value, then the lights' intermediates.
fn reference_text(parts: &PixelParts, channels: &[usize]) -> String {
    let linear = parts.linear();
    let emission = parts.emission;
    let (mut ambient, mut diffuse, mut specular) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for l in &parts.lights {
        ambient += l.ambient;
        diffuse += parts.kd_texel * l.diffuse;
        specular += l.specular_term;
    }
    let per_channel: Vec<String> = channels
        .iter()
        .map(|&k| {
            let encoded = encode(linear[k], parts.transfer);
            format!(
                "{}: ambient {:.4} + diffuse {:.4} + specular {:.4} + emission {:.4} = linear {:.4}, encoded {:.4} (code {:.1})",
                CHANNEL[k],
                ambient[k],
                diffuse[k],
                specular[k],
                emission[k],
                linear[k],
                encoded,
                encoded * 255.0
            )
        })
        .collect();
    let (draw, triangle) = parts.triangle;
    format!(
        "reference at the centre (draw {draw} triangle {triangle}): {}; {}",
        per_channel.join("; "),
        parts.intermediates()
    )
}

/// The scalars of part `index` that, with the other parts as the reference
/// has them, give the pixel's codes in all three channels: an interval
/// (within `[0, ∞)`), or `None` where no value of that part alone does.
pub(super) fn fit(pixel: &FailingPixel, index: usize) -> Option<(f64, f64)> {
    let parts = pixel.parts.as_ref()?;
    let all = parts.parts();
    let part = all.get(index)?;
    let linear = parts.linear();
    let rest = linear - part.value();
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    for k in 0..3 {
        let (a, b) = pixel.nearest[k];
        let slack = f64::from(b.saturating_sub(a).saturating_sub(1));
        let (l_lo, l_hi) = linear_interval(pixel.code[k], slack, parts.transfer);
        let colour = part.colour[k];
        if colour > 0.0 {
            lo = lo.max((l_lo - rest[k]) / colour);
            hi = hi.min((l_hi - rest[k]) / colour);
        } else if !(l_lo <= rest[k] && rest[k] <= l_hi) {
            // This part is 0 in channel k whatever its scalar.
            return None;
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// One way a part's scalar may have changed the same way at every pixel.
#[derive(Clone, Copy, Debug)]
enum Change<'a> {
    /// `scalar' = c · scalar`.
    Factor,
    /// `scalar' = scalar + c`.
    Offset,
    /// `scalar' = c · scalar · term` (a factor the port applied too many).
    Times(&'a str),
    /// `scalar' = c · scalar / term` (one it left out).
    Over(&'a str),
}

/// The constants `c` of `change` that fit every pixel's interval, or `None`.
fn consistent(change: Change, fits: &[((f64, f64), f64, &PixelParts)]) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for &((a, b), scalar, parts) in fits {
        let term = |name: &str| {
            parts
                .light_terms()
                .into_iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| v)
        };
        let base = match change {
            Change::Offset => {
                lo = lo.max(a - scalar);
                hi = hi.min(b - scalar);
                continue;
            }
            Change::Factor => scalar,
            Change::Times(name) => scalar * term(name)?,
            Change::Over(name) => {
                let q = term(name)?;
                if q <= 0.0 {
                    return None;
                }
                scalar / q
            }
        };
        if base > 0.0 {
            lo = lo.max(a / base);
            hi = hi.min(b / base);
        } else if a > 0.0 {
            // c · 0 = 0 cannot reach a scalar the codes need above 0.
            return None;
        }
    }
    (lo <= hi && (lo.is_finite() || hi.is_finite())).then_some((lo, hi))
}

/// An interval's value in words: its middle, or a bound where it is open.
fn value_text((lo, hi): (f64, f64)) -> String {
    match (lo.is_finite(), hi.is_finite()) {
        (true, true) => format!("{:.4}", 0.5 * (lo + hi)),
        (true, false) => format!("≥ {lo:.4}"),
        (false, true) => format!("≤ {hi:.4}"),
        (false, false) => "anything".into(),
    }
}

/// What one part's fit found over the pixels.
struct PartFit {
    name: String,
    /// How many pixels some value of this part alone fits.
    fits: usize,
    /// The change that fits all of them the same way, in words.
    change: Option<String>,
    /// The reference's value and the fitted one at the worst pixel, in its
    /// worst failing channel.
    at_worst: Option<(f64, (f64, f64))>,
}

/// Over a case's failing pixels (the worst, and up to [`FIT_PIXELS`] in all
/// spread over the rest by miss), which single
/// part's change explains them, in one line; `None` without a pixel the
/// reference's parts are known at.
pub(super) fn explain_case(pixels: &[FailingPixel]) -> Option<String> {
    let mut sorted: Vec<&FailingPixel> = pixels.iter().filter(|p| p.parts.is_some()).collect();
    sorted.sort_by_key(|p| std::cmp::Reverse(p.miss));
    // The worst first, then spread evenly over the rest by miss: the
    // worst alone are often neighbours, whose light terms hardly differ,
    // and cannot tell a constant factor from one that tracks a term.
    let step = sorted.len().div_ceil(FIT_PIXELS).max(1);
    let worst: Vec<&FailingPixel> = sorted.iter().step_by(step).copied().collect();
    let total = sorted.len();
    let first = worst.first()?;
    let first_parts = first.parts.as_ref()?;
    let count = first_parts.parts().len();
    let m = worst.len();
    let channel = first
        .failing_channels()
        .into_iter()
        .max_by_key(|&k| {
            let (lo, hi) = first.nearest[k];
            let c = first.code[k];
            lo.saturating_sub(c).max(c.saturating_sub(hi))
        })
        .unwrap_or(0);
    let terms: Vec<String> = first_parts
        .light_terms()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    let results: Vec<PartFit> = (0..count)
        .map(|index| fit_part(index, (first, first_parts), &worst, &terms, channel))
        .collect();
    let best = results.iter().map(|r| r.fits).max().unwrap_or(0);
    let at = |r: &PartFit| match r.at_worst {
        Some((expected, fitted)) => format!(
            "{}: {expected:.4} expected, the codes fit {} ({} at ({}, {}))",
            r.name,
            value_text(fitted),
            CHANNEL[channel],
            first.at.0,
            first.at.1
        ),
        None => r.name.clone(),
    };
    if best == 0 {
        return Some(format!(
            "no single part of the colour fits the codes at any of the {m} worst failing pixel(s); the parts at the worst, ({}, {}): {}",
            first.at.0,
            first.at.1,
            reference_text(first_parts, &[channel])
        ));
    }
    let top: Vec<&PartFit> = results.iter().filter(|r| r.fits == best).collect();
    let consistent_top: Vec<&PartFit> =
        top.iter().copied().filter(|r| r.change.is_some()).collect();
    let others = |named: &[&PartFit]| -> String {
        let rest: Vec<&str> = top
            .iter()
            .filter(|r| !named.iter().any(|n| n.name == r.name))
            .map(|r| r.name.as_str())
            .collect();
        if rest.is_empty() {
            String::new()
        } else {
            format!(
                "; {} also fit(s) each pixel alone, with no one change across them",
                rest.join(", ")
            )
        }
    };
    let spread = if total > m {
        format!(", the worst and a spread of the {total} failing")
    } else {
        String::new()
    };
    let line = match consistent_top.as_slice() {
        [one] => format!(
            "the differences fit {} ({} at {best} of {m} pixels{spread}){}",
            at(one),
            one.change.as_deref().unwrap_or_default(),
            others(&[one])
        ),
        [] if top.len() == 1 => format!(
            "the differences fit {} alone at {best} of {m} pixels{spread}, but no one factor, offset or light term fits them all",
            at(top[0])
        ),
        [] => format!(
            "no single part explains the differences: {} each fit(s) {best} of {m} pixels{spread} alone, with no one change across them",
            top.iter().map(|r| r.name.as_str()).collect::<Vec<_>>().join(", ")
        ),
        several => format!(
            "the differences fit {} equally (at {best} of {m} pixels{spread}){}",
            several
                .iter()
                .map(|r| format!("{} ({})", at(r), r.change.as_deref().unwrap_or_default()))
                .collect::<Vec<_>>()
                .join(", or "),
            others(several)
        ),
    };
    Some(line)
}

/// How part `index` of the worst pixel's colour fits the `worst` pixels:
/// at how many its change alone explains the codes, and the one change
/// (a factor, an offset, a light term) that explains them all, if any.
fn fit_part(
    index: usize,
    (first, first_parts): (&FailingPixel, &PixelParts),
    worst: &[&FailingPixel],
    terms: &[String],
    channel: usize,
) -> PartFit {
    // Pixels with another light list or mesh have other parts: the
    // fit compares like with like, by the part's name.
    let name = first_parts.parts()[index].name.clone();
    let mut fitted = Vec::new();
    for p in worst {
        let Some(parts) = p.parts.as_ref() else {
            continue;
        };
        let all = parts.parts();
        let Some(i) = all.iter().position(|q| q.name == name) else {
            continue;
        };
        if let Some(range) = fit(p, i) {
            fitted.push((range, all[i].scalar, parts));
        }
    }
    let mut changes: Vec<Change> = vec![Change::Factor, Change::Offset];
    changes.extend(terms.iter().map(|t| Change::Times(t)));
    changes.extend(terms.iter().map(|t| Change::Over(t)));
    let change = if fitted.len() == worst.len() {
        // A light term the part tracks exactly (x1 of it) says most:
        // the port multiplies by it or leaves it out; then a constant
        // factor, an offset, and a term with another factor.
        let exact_term = changes.iter().copied().find(|&c| {
            matches!(c, Change::Times(_) | Change::Over(_))
                && consistent(c, &fitted).is_some_and(|(lo, hi)| lo <= 1.0 && 1.0 <= hi)
        });
        exact_term
            .into_iter()
            .chain(changes.iter().copied())
            .find_map(|c| {
                let constant = consistent(c, &fitted)?;
                let v = value_text(constant);
                Some(match c {
                    Change::Factor => format!("x{v}"),
                    Change::Offset => format!("{v} added to its scalar"),
                    Change::Times(t) => format!("x{v} times {t}"),
                    Change::Over(t) => format!("x{v} divided by {t}"),
                })
            })
    } else {
        None
    };
    let part = &first_parts.parts()[index];
    let at_worst = fit(first, index).map(|(a, b)| {
        let colour = part.colour[channel];
        (part.value()[channel], (a * colour, b * colour))
    });
    PartFit {
        name,
        fits: fitted.len(),
        change,
        at_worst,
    }
}

#[cfg(test)]
mod tests;
