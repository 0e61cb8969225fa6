//! Which column of the precision table an operation takes: the kinds of
//! operation the SPIR-V decorations can relax ([`Op`]), a set of them
//! ([`Relaxed`]), the selection around one evaluation ([`with_relaxed`]),
//! and one ULP in each column ([`ulp`], [`ulp_half`], [`unit`]).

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
pub(super) fn half(op: Op) -> bool {
    INHERITED.with(Cell::get) || RELAXED.with(Cell::get).contains(op)
}

/// A relaxed composite relaxes every operation of its definition.
pub(super) fn inherit<R>(op: Op, f: impl FnOnce() -> R) -> R {
    if RELAXED.with(Cell::get).contains(op) && !INHERITED.with(Cell::get) {
        INHERITED.with(|i| i.set(true));
        let result = f();
        INHERITED.with(|i| i.set(false));
        result
    } else {
        f()
    }
}

/// One f32 ULP at magnitude |x| (the spacing of f32 values there).
///
/// Below the smallest normal, 2⁻¹²⁶: an ULP is the distance between the
/// two nearest values of the implementation's format, and Vulkan lets an
/// implementation flush denormals ("may be flushed to zero"), so its values
/// next to 0 may be 0 and 2⁻¹²⁶, one ULP apart. The denormal spacing 2⁻¹⁴⁹
/// held a driver that flushes to less than its own format can tell:
/// SwiftShader's `pow(x, 16)` of a tiny `x` returns about 2⁻¹²⁷ where the
/// exact value is about 2⁻¹⁴⁵, 3 + 2·145 of its ULPs, inside the table's
/// bound for `exp2` on this reading and 2²² of them on the other. The
/// difference reaches no 8-bit code (gamma 1/2.2 makes 2⁻¹²⁶ 2⁻⁵⁷).
#[must_use]
pub fn ulp(x: f64) -> f64 {
    let a = x.abs();
    if a < f64::from(f32::MIN_POSITIVE) {
        return f64::from(f32::MIN_POSITIVE);
    }
    2f64.powi(a.log2().floor() as i32 - 23)
}

/// One binary16 ULP at magnitude |x|: below the smallest normal 2⁻¹⁴, 2⁻¹⁴,
/// for the reason [`ulp`] gives (denormals may be flushed).
#[must_use]
pub fn ulp_half(x: f64) -> f64 {
    let a = x.abs();
    if a < 2f64.powi(-14) {
        return 2f64.powi(-14);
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
