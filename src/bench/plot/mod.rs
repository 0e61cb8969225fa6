//! The benchmark's plot: run time against error, as a PNG, both axes
//! logarithmic, the Pareto frontier drawn as a line. Drawn into an RGBA
//! buffer with the `font8x8` glyphs for text, so it needs no system fonts on
//! a bare machine.

use std::path::Path;

use crate::bench::config::Program;
use crate::bench::measurement::Measurement;
use crate::bench::BenchReport;
use crate::error::Result;
use crate::model::params::Shading;

const WIDTH: u32 = 960;
const HEIGHT: u32 = 640;
const LEFT: i64 = 90;
const RIGHT: i64 = 200;
const TOP: i64 = 40;
const BOTTOM: i64 = 70;

type Rgb = [u8; 3];
const BLACK: Rgb = [0, 0, 0];
const GREY: Rgb = [170, 170, 170];

struct Canvas {
    pixels: Vec<u8>,
}

impl Canvas {
    fn new() -> Self {
        Canvas {
            pixels: vec![255; (WIDTH * HEIGHT * 4) as usize],
        }
    }

    fn dot(&mut self, x: i64, y: i64, c: Rgb) {
        if x >= 0 && y >= 0 && x < i64::from(WIDTH) && y < i64::from(HEIGHT) {
            let i = 4 * (y as usize * WIDTH as usize + x as usize);
            self.pixels[i..i + 3].copy_from_slice(&c);
        }
    }

    fn line(&mut self, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: Rgb) {
        let steps = (x1 - x0).abs().max((y1 - y0).abs()).max(1);
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            self.dot(
                (x0 as f64 + t * (x1 - x0) as f64).round() as i64,
                (y0 as f64 + t * (y1 - y0) as f64).round() as i64,
                c,
            );
        }
    }

    fn marker(&mut self, (x, y): (i64, i64), c: Rgb, filled: bool) {
        for dy in -4i64..=4 {
            for dx in -4i64..=4 {
                let edge = dx.abs() == 4 || dy.abs() == 4;
                if filled && dx * dx + dy * dy <= 16 || !filled && edge {
                    self.dot(x + dx, y + dy, c);
                }
            }
        }
    }

    fn text(&mut self, (x, y): (i64, i64), s: &str, c: Rgb) {
        for (k, ch) in s.chars().enumerate() {
            let glyph = font8x8::legacy::BASIC_LEGACY[(ch as usize).min(127)];
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits >> col & 1 == 1 {
                        self.dot(x + 8 * k as i64 + col, y + row as i64, c);
                    }
                }
            }
        }
    }
}

fn color_of(program: Program, shading: Shading) -> Rgb {
    match (program, shading) {
        (Program::Lecture, _) => [160, 0, 160],
        (Program::Floor, _) => GREY,
        (_, Shading::Flat) => [30, 90, 220],
        (_, Shading::Gouraud) => [20, 150, 40],
        (_, Shading::Phong) => [220, 40, 30],
    }
}

/// Writes the plot of `report` to `path`: the main grid in colour (blue
/// flat, green Gouraud, red Phong; discs 1×, squares 4×), the other
/// configurations in grey, the frontier as a black line.
pub fn write(report: &BenchReport, path: &Path) -> Result<()> {
    let points: Vec<(f64, f64, &Measurement)> = report
        .measurements
        .iter()
        .filter(|m| m.error.pixels > 0)
        .map(|m| (m.error.max.max(0.1), m.median_ms.max(0.01), m))
        .collect();
    let (x_lo, x_hi) = decades(points.iter().map(|p| p.0));
    let (y_lo, y_hi) = decades(points.iter().map(|p| p.1));
    let (w, h) = (
        i64::from(WIDTH) - LEFT - RIGHT,
        i64::from(HEIGHT) - TOP - BOTTOM,
    );
    let to_screen = |x: f64, y: f64| {
        let u = (x.log10() - x_lo) / (x_hi - x_lo);
        let v = (y.log10() - y_lo) / (y_hi - y_lo);
        (
            LEFT + (u * w as f64) as i64,
            TOP + h - (v * h as f64) as i64,
        )
    };
    let mut c = Canvas::new();
    // Axes, decade ticks and labels.
    c.line((LEFT, TOP + h), (LEFT + w, TOP + h), BLACK);
    c.line((LEFT, TOP), (LEFT, TOP + h), BLACK);
    for d in x_lo as i64..=x_hi as i64 {
        let (x, _) = to_screen(10f64.powi(d as i32), 10f64.powf(y_lo));
        c.line((x, TOP + h), (x, TOP + h + 5), BLACK);
        let label = format_decade(d);
        c.text((x - 4 * label.len() as i64, TOP + h + 10), &label, BLACK);
    }
    for d in y_lo as i64..=y_hi as i64 {
        let (_, y) = to_screen(10f64.powf(x_lo), 10f64.powi(d as i32));
        c.line((LEFT - 5, y), (LEFT, y), BLACK);
        let label = format_decade(d);
        c.text((LEFT - 10 - 8 * label.len() as i64, y - 4), &label, BLACK);
    }
    c.text((LEFT, 6), "phongvk bench: run time against error", BLACK);
    c.text(
        (LEFT + w / 2 - 180, i64::from(HEIGHT) - 30),
        "largest error vs exact f64 ground truth (8-bit codes)",
        BLACK,
    );
    c.text((8, TOP - 16), "median frame (ms)", BLACK);
    // The frontier, in time order.
    let mut frontier: Vec<&(f64, f64, &Measurement)> =
        points.iter().filter(|p| p.2.frontier).collect();
    frontier.sort_by(|a, b| a.1.total_cmp(&b.1));
    for pair in frontier.windows(2) {
        c.line(
            to_screen(pair[0].0, pair[0].1),
            to_screen(pair[1].0, pair[1].1),
            BLACK,
        );
    }
    for (x, y, m) in &points {
        let color = if crate::bench::frontier::in_main_grid(&m.config)
            || m.config.program == Program::Lecture
        {
            color_of(m.config.program, m.config.shading)
        } else {
            GREY
        };
        c.marker(to_screen(*x, *y), color, m.config.msaa == 1);
    }
    // Legend.
    let lx = LEFT + w + 20;
    for (i, (name, color, filled)) in [
        ("flat", color_of(Program::Model, Shading::Flat), true),
        ("Gouraud", color_of(Program::Model, Shading::Gouraud), true),
        ("Phong", color_of(Program::Model, Shading::Phong), true),
        (
            "lecture 1024",
            color_of(Program::Lecture, Shading::Phong),
            true,
        ),
        ("other knobs", GREY, true),
        ("4x MSAA", BLACK, false),
        ("frontier", BLACK, true),
    ]
    .iter()
    .enumerate()
    {
        let y = TOP + 20 + 20 * i as i64;
        if *name == "frontier" {
            c.line((lx - 6, y), (lx + 6, y), BLACK);
        } else {
            c.marker((lx, y), *color, *filled);
        }
        c.text((lx + 14, y - 4), name, BLACK);
    }
    crate::output::write_png(path, WIDTH, HEIGHT, &c.pixels)
}

/// The decade range (log10) that holds every value.
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.log10().floor(), hi.log10().ceil());
    (lo, if hi > lo { hi } else { lo + 1.0 })
}

fn format_decade(d: i64) -> String {
    let v = 10f64.powi(d as i32);
    if d < 0 {
        format!("{v}")
    } else {
        format!("{v:.0}")
    }
}
