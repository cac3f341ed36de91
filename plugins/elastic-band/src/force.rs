//! The band's tension as a function of its stretch beyond the rest length: linear, or a measured force-stretch
//! table read piecewise linearly.

/// Tension per stretch, before the matching scale.
#[derive(Clone, Debug, PartialEq)]
pub enum ForceLaw {
    /// N/m.
    Linear(f64),
    /// `[stretch m, force N]`, stretch strictly increasing and above 0 or starting at `[0, 0]`, force
    /// non-decreasing. The band pulls nothing at its rest length, so `[0, 0]` is implied before the first row.
    Table(Vec<[f64; 2]>),
}

impl ForceLaw {
    /// Tension at `stretch` m beyond the rest length, N: 0 for a slack band (stretch ≤ 0), NaN for NaN. Beyond
    /// a table's last row the last segment's slope goes on, as for a band still in its linear range.
    pub fn tension(&self, stretch: f64) -> f64 {
        if stretch.is_nan() {
            return f64::NAN;
        }
        if stretch <= 0.0 {
            return 0.0;
        }
        match self {
            ForceLaw::Linear(k) => k * stretch,
            ForceLaw::Table(rows) => {
                let mut previous = [0.0, 0.0];
                for &row in rows {
                    if row[0] <= 0.0 {
                        continue;
                    }
                    if stretch <= row[0] {
                        return interpolate(previous, row, stretch);
                    }
                    previous = row;
                }
                // Past the last row: extend the last segment (the one ending at `previous`).
                let before = rows
                    .iter()
                    .rev()
                    .nth(1)
                    .copied()
                    .filter(|r| r[0] < previous[0])
                    .unwrap_or([0.0, 0.0]);
                interpolate(before, previous, stretch)
            }
        }
    }

    /// One sentence for the report.
    pub fn describe(&self) -> String {
        match self {
            ForceLaw::Linear(k) => format!("a linear force-stretch law of {k:.1} N/m"),
            ForceLaw::Table(rows) => {
                let last = rows.last().copied().unwrap_or([0.0, 0.0]);
                format!(
                    "a {}-row force-stretch table read piecewise linearly (up to {:.0} N at {:.2} m of stretch, \
                     its last segment extended beyond)",
                    rows.len(),
                    last[1],
                    last[0]
                )
            }
        }
    }
}

/// The straight line through `a` and `b` at `x`.
fn interpolate(a: [f64; 2], b: [f64; 2], x: f64) -> f64 {
    a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
}
