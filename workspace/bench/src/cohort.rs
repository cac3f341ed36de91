//! A cohort of simulated subjects for the scale benchmark, written as two protocols: one that simulates the
//! capture (for `armbench simulate`) and one that reads it back from the Nexus CSV files.
//!
//! Each subject's sex alternates; stature is drawn from a normal distribution per sex (mean ± SD, cm: male
//! 175.0 ± 7.0, female 162.0 ± 6.5), body mass from a BMI of 24.5 ± 3.0 kg/m² (kept within 18-35), and the
//! segment lengths scale the paper's Table 2 subjects (male 0.280/0.352 m at 175 cm, female 0.263/0.335 m at
//! 162 cm) by stature. Segment masses, centres of mass and radii of gyration then come from de Leva's
//! ratios, as for any subject whose protocol gives only lengths.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A reproducible stream of uniform and normal numbers (splitmix64 and Box-Muller): the benchmark must make
/// the same cohort on every machine, and needs no statistics library for it.
pub struct Draws(u64);

impl Draws {
    pub fn new(seed: u64) -> Self {
        Draws(seed)
    }

    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        // 53 random bits in (0, 1]: never 0, so the logarithm below is finite.
        ((z >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    pub fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        mean + sd * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Subject {
    pub id: String,
    pub male: bool,
    pub stature_m: f64,
    pub body_mass_kg: f64,
    pub upper_arm_m: f64,
    pub forearm_m: f64,
}

pub fn subjects(n: usize, seed: u64) -> Vec<Subject> {
    let mut draws = Draws::new(seed);
    (0..n)
        .map(|i| {
            let male = i % 2 == 0;
            let (mean, sd, upper, fore, at) = if male {
                (1.750, 0.070, 0.280, 0.352, 1.750)
            } else {
                (1.620, 0.065, 0.263, 0.335, 1.620)
            };
            let stature = draws
                .normal(mean, sd)
                .clamp(mean - 3.0 * sd, mean + 3.0 * sd);
            let bmi = draws.normal(24.5, 3.0).clamp(18.0, 35.0);
            Subject {
                id: format!("s{:05}", i + 1),
                male,
                stature_m: stature,
                body_mass_kg: bmi * stature * stature,
                upper_arm_m: upper * stature / at,
                forearm_m: fore * stature / at,
            }
        })
        .collect()
}

/// The two protocols' paths.
pub struct Protocols {
    pub simulated: PathBuf,
    pub from_files: PathBuf,
    /// Where `armbench simulate` is to write the capture files (the from-files protocol reads them there).
    pub data: PathBuf,
    pub trials: usize,
}

/// Writes `simulated.yaml` and `from-files.yaml` for `n` subjects into `dir`: the paper's three exercises,
/// dumbbell and exoskeleton, 1 and 3 kg, so 12 trials a subject. `root` is the repository (for the
/// exoskeleton's device file).
pub fn write(dir: &Path, root: &Path, n: usize, seed: u64) -> std::io::Result<Protocols> {
    let device_file = root.join("protocols/devices/wu-chen-prototype.yaml");
    let people = subjects(n, seed);
    let mut subjects_yaml = String::new();
    let mut settings = String::new();
    for s in &people {
        let _ = writeln!(
            subjects_yaml,
            "  - {{ id: {}, sex: {}, body_mass_kg: {:.1}, segments: {{ upper_arm: {{ length_m: {:.4} }}, forearm: {{ length_m: {:.4} }} }} }}",
            s.id,
            if s.male { "male" } else { "female" },
            s.body_mass_kg,
            s.upper_arm_m,
            s.forearm_m
        );
        // The paper's Table 3 settings of the subject of the same sex: a plausible resistance, not a fitted one.
        let rows: [(u32, [u32; 3]); 2] = if s.male {
            [(1, [5, 9, 15]), (3, [74, 49, 82])]
        } else {
            [(1, [4, 10, 14]), (3, [67, 50, 73])]
        };
        for (load, [a, b, c]) in rows {
            let _ = writeln!(
                settings,
                "        - {{ subject: {}, load_kg: {load}, l_CA1_mm: {a}, l_SA2_mm: {b}, l_SA3_mm: {c} }}",
                s.id
            );
        }
    }
    let body = |id: &str, source: &str| {
        format!(
            r#"# Written by armbench-scale: {n} simulated subjects, 12 trials each. Not edited by hand.
armbench: 1
study:
  id: {id}
  title: "Scale benchmark: {n} simulated subjects"
subjects:
{subjects_yaml}exercises:
  - {{ id: lateral-raise, name: Lateral raise, plugin: upper-limb-exercises, movement: lateral_raise, range_deg: [0, 90], lift_s: 1.0, lower_s: 1.0 }}
  - {{ id: front-raise, name: Front raise, plugin: upper-limb-exercises, movement: front_raise, range_deg: [0, 90], lift_s: 1.0, lower_s: 1.0 }}
  - {{ id: curl, name: Biceps curl, plugin: upper-limb-exercises, movement: curl, range_deg: [0, 130], lift_s: 1.0, lower_s: 1.0 }}
devices:
  - {{ id: dumbbell, name: Dumbbell, model: free-weight }}
  - id: exoskeleton
    name: Spring-loaded exoskeleton
    model: exoskeleton
    file: {device}
    config:
      settings:
{settings}loads_kg: [1, 3]
repetitions: {{ performed: 5, analysed: 3, selection: first_valid }}
validity: {{ min_range_fraction: 0.8, lift_s: [0.6, 1.6], lower_s: [0.6, 1.6], max_gap_s: 0.1 }}
processing: {{ filter: {{ order: 4, cutoff_hz: 4 }}, normalise_points: 101, gravity: 9.81 }}
capture: {{ rate_hz: 100, markers: [C7, CLAV, RSHO, RLEL, RMEL, RMWR, RLWR, RFIN] }}
{source}
# The within-subject SPM keeps each used rep's curve and runs a test per subject: not what a throughput
# benchmark of the tables measures.
statistics: {{ spm: {{ within_subject: false }} }}
report: {{ pdf: false, samples_table: false }}
"#,
            device = device_file.display(),
        )
    };
    std::fs::create_dir_all(dir)?;
    let simulated = dir.join("simulated.yaml");
    let from_files = dir.join("from-files.yaml");
    let data = dir.join("data");
    std::fs::write(
        &simulated,
        body(
            &format!("scale-{n}-simulated"),
            "source: { plugin: simulated-capture, seed: 7, config: { noise_mm: 0.5, gaps: 2, hold_s: 0.2 } }",
        ),
    )?;
    std::fs::write(
        &from_files,
        body(
            &format!("scale-{n}"),
            "source: { plugin: vicon-csv, trials_table: data/trials.csv }",
        ),
    )?;
    Ok(Protocols {
        simulated,
        from_files,
        data,
        trials: 12 * n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cohort_is_the_same_on_every_run_and_plausible() {
        let a = subjects(2000, 7);
        assert_eq!(a, subjects(2000, 7));
        let men: Vec<&Subject> = a.iter().filter(|s| s.male).collect();
        let mean =
            |f: &dyn Fn(&Subject) -> f64| men.iter().map(|s| f(s)).sum::<f64>() / men.len() as f64;
        // 1,000 draws: the sample mean is within 4 standard errors of the population's.
        assert!((mean(&|s| s.stature_m) - 1.75).abs() < 4.0 * 0.07 / 1000f64.sqrt());
        let bmi = mean(&|s| s.body_mass_kg / (s.stature_m * s.stature_m));
        assert!((bmi - 24.5).abs() < 4.0 * 3.0 / 1000f64.sqrt(), "{bmi}");
        assert!(a.iter().all(|s| (35.0..130.0).contains(&s.body_mass_kg)));
        // Lengths scale with stature: the male 175 cm subject has the paper's 0.280 m upper arm.
        let s = &men[0];
        assert!((s.upper_arm_m / s.stature_m - 0.280 / 1.75).abs() < 1e-12);
    }

    #[test]
    fn normal_draws_have_the_asked_mean_and_spread() {
        let mut d = Draws::new(1);
        let xs: Vec<f64> = (0..100_000).map(|_| d.normal(3.0, 2.0)).collect();
        let m = xs.iter().sum::<f64>() / xs.len() as f64;
        let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
        assert!((m - 3.0).abs() < 4.0 * 2.0 / 100_000f64.sqrt(), "{m}");
        assert!((v.sqrt() - 2.0).abs() < 0.02, "{v}");
    }
}
