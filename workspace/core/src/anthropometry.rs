//! de Leva (1996) segment parameters, adjusted from Zatsiorsky-Seluyanov, for the values a protocol leaves out.
//!
//! de Leva, P. (1996). Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters. J Biomech 29(9),
//! 1223-1230, Table 4. The radius of gyration is the sagittal one, as in the paper's Table 2.

use crate::protocol::Sex;

/// Mass as a fraction of body mass, COM from the proximal joint and radius of gyration as fractions of length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentRatios {
    pub mass_fraction: f64,
    pub com_ratio: f64,
    pub gyration_ratio: f64,
}

pub fn upper_arm(sex: Sex) -> SegmentRatios {
    match sex {
        Sex::Male => SegmentRatios {
            mass_fraction: 0.0271,
            com_ratio: 0.5772,
            gyration_ratio: 0.285,
        },
        Sex::Female => SegmentRatios {
            mass_fraction: 0.0255,
            com_ratio: 0.5754,
            gyration_ratio: 0.278,
        },
    }
}

pub fn forearm(sex: Sex) -> SegmentRatios {
    match sex {
        Sex::Male => SegmentRatios {
            mass_fraction: 0.0162,
            com_ratio: 0.4574,
            gyration_ratio: 0.276,
        },
        Sex::Female => SegmentRatios {
            mass_fraction: 0.0138,
            com_ratio: 0.4559,
            gyration_ratio: 0.261,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_the_papers_table_2_masses() {
        // Table 2: 77 kg male → 2.09 and 1.25 kg; 60 kg female → 1.53 kg upper arm (its 0.63 kg forearm is
        // erratum 12: de Leva gives 0.83 kg).
        assert!((77.0 * upper_arm(Sex::Male).mass_fraction - 2.09).abs() < 0.005);
        assert!((77.0 * forearm(Sex::Male).mass_fraction - 1.25).abs() < 0.005);
        assert!((60.0 * upper_arm(Sex::Female).mass_fraction - 1.53).abs() < 0.005);
        assert!((60.0 * forearm(Sex::Female).mass_fraction - 0.83).abs() < 0.005);
    }
}
