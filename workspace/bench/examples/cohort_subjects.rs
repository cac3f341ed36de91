//! Prints the subjects of `protocols/examples/cohort.yaml`: the scale benchmark's cohort generator (stature by
//! sex, BMI, lengths scaled from the paper's subjects), 20 subjects, seed 2014, with a reference strength per
//! joint proportional to body mass. `cargo run -p armbench-bench --example cohort_subjects`.

fn main() {
    for s in armbench_bench::cohort::subjects(20, 2014) {
        // Illustrative isometric strengths, N·m per kg of body mass: shoulder abduction and elbow flexion of
        // young adults are of the order of 0.6 and 0.85 N·m/kg (men) and 0.45 and 0.55 N·m/kg (women).
        let (shoulder, elbow) = if s.male { (0.60, 0.85) } else { (0.45, 0.55) };
        println!(
            "  - {{ id: {}, sex: {}, body_mass_kg: {:.1}, strength_nm: {{ shoulder: {:.0}, elbow: {:.0} }}, segments: {{ upper_arm: {{ length_m: {:.3} }}, forearm: {{ length_m: {:.3} }} }} }}",
            s.id,
            if s.male { "male" } else { "female" },
            s.body_mass_kg,
            shoulder * s.body_mass_kg,
            elbow * s.body_mass_kg,
            s.upper_arm_m,
            s.forearm_m
        );
    }
}
