//! The benchmark's plot: run time against error, as a PNG, one panel per
//! shape, both axes logarithmic with a gridline at every decade and fainter
//! ones between, the Pareto frontier drawn as a line and labelled, and a
//! legend.
//!
//! It is drawn here, on an RGBA buffer with `embedded-graphics`' primitives
//! and mono fonts, rather than with a plotting crate: those need a system
//! font or a font file beside the code, and what this figure needs — log
//! axes, markers, a line, labels kept apart — is a few hundred lines that a
//! reader can check.

mod axis;
mod canvas;
mod labels;

use std::path::Path;

use embedded_graphics::mono_font::iso_8859_1::{FONT_10X20, FONT_8X13, FONT_9X15, FONT_9X15_BOLD};
use embedded_graphics::mono_font::MonoFont;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::{Circle, PrimitiveStyle, Rectangle};
use embedded_graphics::text::Alignment;

use crate::bench::config::{Config, Program, Shape};
use crate::bench::frontier::in_main_grid;
use crate::bench::measurement::Measurement;
use crate::bench::BenchReport;
use crate::error::Result;
use crate::model::params::Shading;

use self::axis::{format_tick, LogAxis, TickKind};
use self::canvas::{text_width, Canvas};
use self::labels::{nearest_point, Placer};

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 780;
/// The plot areas' left edge: room for the time axis' labels.
const LEFT: i32 = 70;
const RIGHT: i32 = 20;
/// The titles' left edge.
const MARGIN: i32 = 10;
/// The plot areas' top edge: below the title and the axis and panel titles.
const TOP: i32 = 104;
/// Below the plot areas: tick labels, the error axis' title, the legend.
const BOTTOM: i32 = 122;
/// Between the two panels: room for the last tick label of one and the
/// first of the next.
const GAP: i32 = 44;

const BLACK: Rgb888 = Rgb888::new(0, 0, 0);
const WHITE: Rgb888 = Rgb888::new(255, 255, 255);
const TEXT: Rgb888 = Rgb888::new(40, 40, 40);
const GREY: Rgb888 = Rgb888::new(170, 170, 170);
/// The lecture program's points.
const LECTURE: Rgb888 = Rgb888::new(160, 0, 160);
const LEADER: Rgb888 = Rgb888::new(150, 150, 150);
const DECADE_LINE: Rgb888 = Rgb888::new(205, 205, 205);
const MINOR_LINE: Rgb888 = Rgb888::new(236, 236, 236);

/// Marker side and disc diameter, pixels.
const MARKER: u32 = 9;

/// Writes the plot of `report` to `path`, atomically: each shape's panel
/// with the main grid in colour (blue flat, green Gouraud, red Phong; discs
/// 1×, squares 4× MSAA), the lecture program in purple, the configurations
/// that change one other knob in grey, the frontier as a black line with
/// its points labelled.
pub fn write(report: &BenchReport, path: &Path) -> Result<()> {
    let points = plotted(report);
    let time = LogAxis::spanning(points.iter().map(|p| p.ms));
    let mut canvas = Canvas::new(WIDTH, HEIGHT);
    draw_titles(&mut canvas, report);
    for panel in panels(&points, time) {
        panel.draw(&mut canvas);
    }
    draw_axis_titles(&mut canvas);
    draw_legend(&mut canvas);
    crate::output::write_png(path, WIDTH, HEIGHT, canvas.rgba())
}

/// A measurement where the plot puts it: its largest error (codes) and
/// median frame (ms), each kept off zero for the log axes.
struct Plotted<'a> {
    error: f64,
    ms: f64,
    measurement: &'a Measurement,
}

/// The measurements with interior pixels to judge.
fn plotted(report: &BenchReport) -> Vec<Plotted<'_>> {
    report
        .measurements
        .iter()
        .filter(|m| m.error.pixels > 0)
        .map(|m| Plotted {
            error: m.error.max.max(0.1),
            ms: m.median_ms.max(0.01),
            measurement: m,
        })
        .collect()
}

/// One shape's plot area, its error axis, and the time axis all panels share.
struct Panel<'a> {
    shape: Shape,
    area: Rectangle,
    error: LogAxis,
    time: LogAxis,
    /// Whether the time axis' labels are drawn at its left edge (the first
    /// panel's: the time axis is shared).
    labels_time: bool,
    points: Vec<&'a Plotted<'a>>,
}

/// A panel for each shape measured, side by side; each is as wide as its
/// error axis has decades, so a decade is as wide in every panel.
fn panels<'a>(points: &'a [Plotted<'a>], time: LogAxis) -> Vec<Panel<'a>> {
    let shapes: Vec<(Shape, Vec<&Plotted>, LogAxis)> = [Shape::Sphere, Shape::Plane]
        .into_iter()
        .map(|shape| {
            let mine: Vec<&Plotted> = points
                .iter()
                .filter(|p| p.measurement.config.shape == shape)
                .collect();
            let error = LogAxis::spanning(mine.iter().map(|p| p.error));
            (shape, mine, error)
        })
        .filter(|(_, mine, _)| !mine.is_empty())
        .collect();
    let decades: f64 = shapes.iter().map(|(_, _, e)| e.decades()).sum();
    let gaps = GAP * (shapes.len() as i32 - 1).max(0);
    let width = f64::from(WIDTH as i32 - LEFT - RIGHT - gaps);
    let height = HEIGHT - (TOP + BOTTOM) as u32;
    let mut x = LEFT;
    shapes
        .into_iter()
        .enumerate()
        .map(|(i, (shape, mine, error))| {
            let w = (width * error.decades() / decades).round() as u32;
            let area = Rectangle::new(Point::new(x, TOP), Size::new(w, height));
            x += w as i32 + GAP;
            Panel {
                shape,
                area,
                error,
                time,
                labels_time: i == 0,
                points: mine,
            }
        })
        .collect()
}

impl Panel<'_> {
    /// The pixel of (error, ms).
    fn at(&self, error: f64, ms: f64) -> Point {
        let (w, h) = (
            f64::from(self.area.size.width - 1),
            f64::from(self.area.size.height - 1),
        );
        Point::new(
            self.area.top_left.x + (self.error.fraction(error) * w).round() as i32,
            self.area.top_left.y + ((1.0 - self.time.fraction(ms)) * h).round() as i32,
        )
    }

    /// The whole panel: title, grid, frontier, markers, labels, frame.
    fn draw(&self, canvas: &mut Canvas) {
        let title = match self.shape {
            Shape::Sphere => "the unit sphere",
            Shape::Plane => "the tilted square",
        };
        canvas.text(
            title,
            Point::new(self.area.center().x, TOP - 24),
            &FONT_9X15_BOLD,
            BLACK,
            Alignment::Center,
        );
        self.draw_grid(canvas);
        let frontier = self.frontier();
        for pair in frontier.windows(2) {
            canvas.line(pair[0], pair[1], BLACK, 2);
        }
        for p in &self.points {
            let m = &p.measurement.config;
            draw_marker(canvas, Marker::of(m), self.at(p.error, p.ms), color_of(m));
        }
        self.draw_labels(canvas, &frontier);
        canvas.draw(&self.area.into_styled(PrimitiveStyle::with_stroke(BLACK, 1)));
    }

    /// The frontier's points on screen, fastest last.
    fn frontier(&self) -> Vec<Point> {
        let mut on: Vec<&&Plotted> = self
            .points
            .iter()
            .filter(|p| p.measurement.frontier)
            .collect();
        on.sort_by(|a, b| b.ms.total_cmp(&a.ms));
        on.iter().map(|p| self.at(p.error, p.ms)).collect()
    }

    /// Gridlines at every tick of both axes, decades darker; decades
    /// labelled, and 2 and 5 where a decade is wide enough to hold them.
    fn draw_grid(&self, canvas: &mut Canvas) {
        let (top, bottom) = (
            self.area.top_left.y,
            self.area.top_left.y + self.area.size.height as i32 - 1,
        );
        let (left, right) = (
            self.area.top_left.x,
            self.area.top_left.x + self.area.size.width as i32 - 1,
        );
        let wide = |axis: &LogAxis, pixels: u32| f64::from(pixels) / axis.decades() >= 150.0;
        let (error_halves, time_halves) = (
            wide(&self.error, self.area.size.width),
            wide(&self.time, self.area.size.height),
        );
        for tick in self.error.ticks() {
            let x = self.at(tick.value, 1.0).x;
            canvas.line(
                Point::new(x, top),
                Point::new(x, bottom),
                grid_color(tick.kind),
                1,
            );
            if let Some(color) = tick_label_color(tick.kind, error_halves) {
                canvas.line(Point::new(x, bottom), Point::new(x, bottom + 5), BLACK, 1);
                canvas.text(
                    &format_tick(tick.value),
                    Point::new(x, bottom + 8),
                    &FONT_9X15,
                    color,
                    Alignment::Center,
                );
            }
        }
        for tick in self.time.ticks() {
            let y = self.at(1.0, tick.value).y;
            canvas.line(
                Point::new(left, y),
                Point::new(right, y),
                grid_color(tick.kind),
                1,
            );
            if !self.labels_time {
                continue;
            }
            if let Some(color) = tick_label_color(tick.kind, time_halves) {
                canvas.line(Point::new(left - 5, y), Point::new(left, y), BLACK, 1);
                canvas.text(
                    &format_tick(tick.value),
                    Point::new(left - 8, y - 7),
                    &FONT_9X15,
                    color,
                    Alignment::Right,
                );
            }
        }
    }

    /// Labels for the frontier, the lecture program and every point of the
    /// plane, placed clear of each other, of every marker and of the frontier.
    fn draw_labels(&self, canvas: &mut Canvas, frontier: &[Point]) {
        let mut placer = Placer::new(self.area.offset(-3));
        for p in &self.points {
            placer.avoid(Rectangle::with_center(
                self.at(p.error, p.ms),
                Size::new_equal(MARKER + 2),
            ));
        }
        for pair in frontier.windows(2) {
            placer.avoid_line(pair[0], pair[1]);
        }
        let mut labelled: Vec<&&Plotted> = self
            .points
            .iter()
            .filter(|p| is_labelled(p.measurement))
            .collect();
        // Slowest first: down the frontier.
        labelled.sort_by(|a, b| b.ms.total_cmp(&a.ms));
        for p in labelled {
            let text = short_label(&p.measurement.config);
            let anchor = self.at(p.error, p.ms);
            let size = Size::new(
                text_width(&text, &FONT_8X13),
                FONT_8X13.character_size.height,
            );
            let placement = placer.place(anchor, size);
            if placement.leader {
                canvas.line(anchor, nearest_point(&placement.rect, anchor), LEADER, 1);
            }
            // On white, so that no gridline runs through the letters.
            canvas.draw(
                &placement
                    .rect
                    .offset(1)
                    .into_styled(PrimitiveStyle::with_fill(WHITE)),
            );
            canvas.text(
                &text,
                placement.rect.top_left,
                &FONT_8X13,
                TEXT,
                Alignment::Left,
            );
        }
    }
}

/// A tick's gridline colour.
fn grid_color(kind: TickKind) -> Rgb888 {
    match kind {
        TickKind::Decade => DECADE_LINE,
        TickKind::Half | TickKind::Minor => MINOR_LINE,
    }
}

/// A tick label's colour, or none for a tick that is not labelled
/// (`halves`: whether 2 and 5 are).
fn tick_label_color(kind: TickKind, halves: bool) -> Option<Rgb888> {
    match kind {
        TickKind::Decade => Some(BLACK),
        TickKind::Half => halves.then_some(Rgb888::new(110, 110, 110)),
        TickKind::Minor => None,
    }
}

/// Whether a point carries its label: the frontier, the lecture program,
/// and the plane's few points.
fn is_labelled(m: &Measurement) -> bool {
    m.frontier || m.config.program == Program::Lecture || m.config.shape == Shape::Plane
}

/// What tells a labelled point from its neighbours (the rest is the panel's
/// and the legend's): `Phong 256×512`, `flat 16×32, 4× MSAA`,
/// `lecture 128×256, 1024²`, `Gouraud, 2×2 cells`.
fn short_label(c: &Config) -> String {
    let (a, b) = c.tessellation;
    let msaa = if c.msaa > 1 {
        format!(", {}× MSAA", c.msaa)
    } else {
        String::new()
    };
    match c.program {
        Program::Lecture => format!("lecture {a}×{b}, {}²{msaa}", c.size),
        Program::Model | Program::Floor => {
            let shading = match c.shading {
                Shading::Flat => "flat",
                Shading::Gouraud => "Gouraud",
                Shading::Phong => "Phong",
            };
            match c.shape {
                Shape::Sphere => format!("{shading} {a}×{b}{msaa}"),
                Shape::Plane => format!("{shading}, {a}×{b} cells{msaa}"),
            }
        }
    }
}

/// A point's colour: its shading for the main grid and the plane, purple
/// for the lecture program, grey for the other knobs (and the floor).
fn color_of(c: &Config) -> Rgb888 {
    match c.program {
        Program::Lecture => LECTURE,
        Program::Floor => GREY,
        Program::Model if in_main_grid(c) || c.shape == Shape::Plane => shading_color(c.shading),
        Program::Model => GREY,
    }
}

/// The main grid's colour for `shading`.
fn shading_color(shading: Shading) -> Rgb888 {
    match shading {
        Shading::Flat => Rgb888::new(30, 90, 220),
        Shading::Gouraud => Rgb888::new(20, 150, 40),
        Shading::Phong => Rgb888::new(220, 40, 30),
    }
}

/// How a point, or a legend entry, is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Marker {
    /// A filled disc: one sample per pixel.
    Disc,
    /// A hollow square: 4× MSAA.
    Square,
    /// A short line: the frontier (legend only).
    Line,
}

impl Marker {
    /// The marker of `config`'s points.
    fn of(config: &Config) -> Marker {
        if config.msaa == 1 {
            Marker::Disc
        } else {
            Marker::Square
        }
    }
}

/// Draws `marker` centred on `at`.
fn draw_marker(canvas: &mut Canvas, marker: Marker, at: Point, color: Rgb888) {
    match marker {
        Marker::Disc => {
            canvas.draw(
                &Circle::with_center(at, MARKER).into_styled(PrimitiveStyle::with_fill(color)),
            );
        }
        Marker::Square => canvas.draw(
            &Rectangle::with_center(at, Size::new_equal(MARKER))
                .into_styled(PrimitiveStyle::with_stroke(color, 2)),
        ),
        Marker::Line => canvas.line(at - Point::new(9, 0), at + Point::new(9, 0), color, 2),
    }
}

/// The title, and what was measured where.
fn draw_titles(canvas: &mut Canvas, report: &BenchReport) {
    canvas.text(
        "phongvk bench: run time against error",
        Point::new(MARGIN, 12),
        &FONT_10X20,
        BLACK,
        Alignment::Left,
    );
    canvas.text(
        &format!(
            "{}: {} configurations; the main grid: the model program, Blinn-Phong, gamma 2.2, 512², one light",
            report.device,
            report.measurements.len()
        ),
        Point::new(MARGIN, 38),
        &FONT_8X13,
        TEXT,
        Alignment::Left,
    );
}

/// Both axes' titles with their units.
fn draw_axis_titles(canvas: &mut Canvas) {
    canvas.text(
        "median frame, render + readback (ms)",
        Point::new(MARGIN, TOP - 46),
        &FONT_9X15,
        BLACK,
        Alignment::Left,
    );
    canvas.text(
        "largest error against the exact f64 ground truth, interior pixels (8-bit codes)",
        Point::new(
            (LEFT + WIDTH as i32 - RIGHT) / 2,
            HEIGHT as i32 - BOTTOM + 32,
        ),
        &FONT_9X15,
        BLACK,
        Alignment::Center,
    );
}

/// What the colours and markers mean, in two centred rows.
fn draw_legend(canvas: &mut Canvas) {
    let rows: [&[(Marker, Rgb888, &str)]; 2] = [
        &[
            (Marker::Disc, shading_color(Shading::Flat), "flat"),
            (Marker::Disc, shading_color(Shading::Gouraud), "Gouraud"),
            (Marker::Disc, shading_color(Shading::Phong), "Phong shading"),
            (Marker::Disc, LECTURE, "the lecture program"),
            (Marker::Disc, GREY, "one other knob changed"),
        ],
        &[
            (Marker::Disc, TEXT, "1 sample per pixel"),
            (Marker::Square, TEXT, "4× MSAA"),
            (Marker::Line, BLACK, "Pareto frontier of the main grid"),
        ],
    ];
    let font: &MonoFont = &FONT_9X15;
    for (row, entries) in rows.iter().enumerate() {
        let entry_width = |text: &str| 26 + text_width(text, font) as i32 + 24;
        let total: i32 = entries.iter().map(|(_, _, t)| entry_width(t)).sum::<i32>() - 24;
        let mut x = (WIDTH as i32 - total) / 2;
        let y = HEIGHT as i32 - BOTTOM + 62 + 24 * row as i32;
        for &(marker, color, text) in entries.iter() {
            draw_marker(canvas, marker, Point::new(x + 9, y + 7), color);
            canvas.text(text, Point::new(x + 26, y), font, TEXT, Alignment::Left);
            x += entry_width(text);
        }
    }
}
