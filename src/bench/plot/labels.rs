//! Labels beside their points that overlap nothing: each label is tried at
//! positions around its point, nearest first, and takes the first that
//! stays inside the plot and clear of every marker, line and label placed
//! before it; a label pushed away from its point gets a leader line.

use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;

/// Where a label goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Placement {
    /// The label's box.
    pub rect: Rectangle,
    /// Whether it sits far enough from its point to need a leader line.
    pub leader: bool,
}

/// The free space of one plot area.
pub(super) struct Placer {
    bounds: Rectangle,
    taken: Vec<Rectangle>,
}

/// The directions tried around a point, in order of preference: a Pareto
/// frontier runs from the upper left to the lower right with nothing below
/// and left of it, so that side comes first.
const DIRECTIONS: [(i32, i32); 8] = [
    (-1, 0),
    (-1, 1),
    (0, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (1, 1),
];

/// Distances from the point tried, pixels; beyond the first a leader line
/// shows which point the label is for.
const DISTANCES: [i32; 5] = [7, 20, 36, 56, 80];

/// Space kept clear around a label, pixels.
const PAD: i32 = 2;

impl Placer {
    /// Nothing taken yet inside `bounds`.
    pub(super) fn new(bounds: Rectangle) -> Self {
        Placer {
            bounds,
            taken: Vec::new(),
        }
    }

    /// Marks `rect` as taken (a marker, a piece of a line).
    pub(super) fn avoid(&mut self, rect: Rectangle) {
        self.taken.push(rect);
    }

    /// Marks the line from `a` to `b` as taken, as small squares along it.
    pub(super) fn avoid_line(&mut self, a: Point, b: Point) {
        let d = b - a;
        let n = d.x.abs().max(d.y.abs()) / 3 + 1;
        for s in 0..=n {
            let t = f64::from(s) / f64::from(n);
            let q = a + Point::new(
                (t * f64::from(d.x)).round() as i32,
                (t * f64::from(d.y)).round() as i32,
            );
            self.taken
                .push(Rectangle::with_center(q, Size::new_equal(4)));
        }
    }

    /// The place for a label of `size` beside `anchor`, which it then takes:
    /// the first free candidate, or where none is free the one that
    /// overlaps least.
    pub(super) fn place(&mut self, anchor: Point, size: Size) -> Placement {
        let mut best: Option<(u64, Placement)> = None;
        'search: for (k, &d) in DISTANCES.iter().enumerate() {
            for &(dx, dy) in &DIRECTIONS {
                let rect = Rectangle::new(beside(anchor, size, (dx, dy), d), size);
                if !contains(&self.bounds, &rect) {
                    continue;
                }
                let overlap = self.overlap(&rect);
                let placement = Placement {
                    rect,
                    leader: k > 0,
                };
                if best.is_none_or(|(o, _)| overlap < o) {
                    best = Some((overlap, placement));
                }
                if overlap == 0 {
                    break 'search;
                }
            }
        }
        let placement = best.map_or(
            Placement {
                rect: Rectangle::new(anchor, size),
                leader: false,
            },
            |(_, p)| p,
        );
        self.taken.push(placement.rect);
        placement
    }

    /// The area `rect`, padded, shares with what is taken.
    fn overlap(&self, rect: &Rectangle) -> u64 {
        let padded = rect.offset(PAD);
        self.taken
            .iter()
            .map(|t| {
                let i = padded.intersection(t);
                u64::from(i.size.width) * u64::from(i.size.height)
            })
            .sum()
    }
}

/// The top left of a label of `size` placed `d` pixels from `anchor` in
/// direction `(dx, dy)`: to the side it is centred vertically, above or
/// below centred horizontally, diagonally it touches the corner.
fn beside(anchor: Point, size: Size, (dx, dy): (i32, i32), d: i32) -> Point {
    let (w, h) = (size.width as i32, size.height as i32);
    let x = match dx {
        -1 => anchor.x - d - w,
        0 => anchor.x - w / 2,
        _ => anchor.x + d,
    };
    let y = match dy {
        -1 => anchor.y - d - h,
        0 => anchor.y - h / 2,
        _ => anchor.y + d,
    };
    Point::new(x, y)
}

/// Whether `inner` lies wholly inside `outer`.
fn contains(outer: &Rectangle, inner: &Rectangle) -> bool {
    match (inner.bottom_right(), outer.bottom_right()) {
        (Some(a), Some(b)) => {
            inner.top_left.x >= outer.top_left.x
                && inner.top_left.y >= outer.top_left.y
                && a.x <= b.x
                && a.y <= b.y
        }
        _ => false,
    }
}

/// The point of `rect` nearest `p`: where a leader line from `p` meets it.
#[must_use]
pub(super) fn nearest_point(rect: &Rectangle, p: Point) -> Point {
    let br = rect.bottom_right().unwrap_or(rect.top_left);
    Point::new(
        p.x.clamp(rect.top_left.x, br.x),
        p.y.clamp(rect.top_left.y, br.y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_take_free_space_and_overlap_nothing() {
        let mut placer = Placer::new(Rectangle::new(Point::zero(), Size::new(400, 300)));
        let size = Size::new(60, 13);
        // A marker at the point itself, and one where the first choice
        // (left) would go.
        let anchor = Point::new(200, 150);
        placer.avoid(Rectangle::with_center(anchor, Size::new(9, 9)));
        placer.avoid(Rectangle::new(Point::new(120, 140), Size::new(20, 20)));
        let a = placer.place(anchor, size);
        let b = placer.place(anchor, size);
        let c = placer.place(Point::new(5, 5), size);
        for (p, q) in [(a, b), (a, c), (b, c)] {
            assert!(p.rect.intersection(&q.rect).is_zero_sized(), "{p:?} {q:?}");
        }
        for p in [a, b, c] {
            assert!(contains(
                &Rectangle::new(Point::zero(), Size::new(400, 300)),
                &p.rect
            ));
        }
        // A leader line from the point ends on its label.
        assert!(a.rect.contains(nearest_point(&a.rect, anchor)));
    }
}
