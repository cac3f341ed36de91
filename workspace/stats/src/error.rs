//! What can go wrong, with what was expected and what was found.

use std::fmt;

/// Why an SPM analysis could not be done. Curve and node numbers count from 0.
#[derive(Clone, Debug, PartialEq)]
pub enum SpmError {
    /// Fewer curves than the step needs: the t field needs 2, the smoothness estimate 3.
    TooFewCurves {
        needed: usize,
        found: usize,
    },
    /// The two sets are paired by index, so they must hold as many curves.
    CurveCountMismatch {
        a: usize,
        b: usize,
    },
    /// A field needs at least two nodes to have a length and a gradient.
    TooFewNodes {
        found: usize,
    },
    /// Every curve must have the node count of the first curve of set `a`.
    NodeCountMismatch {
        set: &'static str,
        curve: usize,
        expected: usize,
        found: usize,
    },
    NonFinite {
        set: &'static str,
        curve: usize,
        node: usize,
        value: f64,
    },
    /// The paired differences do not vary at this node, so t is undefined there.
    ZeroVariance {
        node: usize,
    },
    InvalidAlpha {
        found: f64,
    },
    InvalidDegreesOfFreedom {
        above: f64,
        found: f64,
    },
    InvalidFwhm {
        found: f64,
    },
    InvalidResels {
        found: f64,
    },
    InvalidProbability {
        found: f64,
    },
    /// The expected Euler characteristic never falls to the target, so no height controls the error rate.
    ThresholdUnreachable {
        target: f64,
        at_zero: f64,
    },
}

impl fmt::Display for SpmError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpmError::TooFewCurves { needed, found } => write!(
                f,
                "expected at least {needed} curves per set, found {found}{}",
                if *needed >= 3 {
                    " (the smoothness estimate needs two residual degrees of freedom)"
                } else {
                    ""
                }
            ),
            SpmError::CurveCountMismatch { a, b } => write!(
                f,
                "expected as many curves in b as in a (they are paired by index), found {a} in a and {b} in b"
            ),
            SpmError::TooFewNodes { found } => {
                write!(f, "expected at least 2 nodes per curve, found {found}")
            }
            SpmError::NodeCountMismatch {
                set,
                curve,
                expected,
                found,
            } => write!(
                f,
                "{set}[{curve}]: expected {expected} nodes like a[0], found {found}"
            ),
            SpmError::NonFinite {
                set,
                curve,
                node,
                value,
            } => write!(
                f,
                "{set}[{curve}][{node}]: expected a finite number, found {value}"
            ),
            SpmError::ZeroVariance { node } => write!(
                f,
                "node {node}: expected the paired differences to vary across curves, found them all equal"
            ),
            SpmError::InvalidAlpha { found } => {
                write!(f, "alpha: expected a number in (0, 1), found {found}")
            }
            SpmError::InvalidDegreesOfFreedom { above, found } => write!(
                f,
                "degrees of freedom: expected a finite number above {above}, found {found}"
            ),
            SpmError::InvalidFwhm { found } => {
                write!(f, "FWHM: expected a positive number, found {found}")
            }
            SpmError::InvalidResels { found } => write!(
                f,
                "resel count: expected a finite number of at least 0, found {found}"
            ),
            SpmError::InvalidProbability { found } => {
                write!(f, "probability: expected a number in (0, 1), found {found}")
            }
            SpmError::ThresholdUnreachable { target, at_zero } => write!(
                f,
                "expected Euler characteristic: expected it to reach {target} above t = 0, found {at_zero} at t = 0; \
                 alpha is too large for a one-tailed threshold"
            ),
        }
    }
}

impl std::error::Error for SpmError {}
