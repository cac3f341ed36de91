//! Length units of trajectory columns.

/// How many of `unit` make a metre, for the length units a Trajectories section may carry; `None` otherwise.
/// Values are divided by it rather than multiplied by its inverse, and a plain decimal in the same division
/// that reads it, so that `44.1628 mm` becomes the double nearest to `0.0441628 m`.
pub fn per_metre(unit: &str) -> Option<f64> {
    let unit = unit.trim();
    [("mm", 1000.0), ("cm", 100.0), ("m", 1.0)]
        .into_iter()
        .find(|(name, _)| unit.eq_ignore_ascii_case(name))
        .map(|(_, n)| n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_and_others() {
        assert_eq!(per_metre("mm"), Some(1000.0));
        assert_eq!(per_metre("cm"), Some(100.0));
        assert_eq!(per_metre(" m "), Some(1.0));
        assert_eq!(per_metre("deg"), None);
        assert_eq!(per_metre(""), None);
    }
}
