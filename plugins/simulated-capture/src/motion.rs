//! The driving coordinate over the trial: rest, then per rep a minimum-jerk lift and lower, then rest.

use armbench_plugin_api::{CaptureRequest, PluginError};

use crate::rng::SplitMix;
use crate::{Config, FailureKind};

pub struct Rep {
    pub start: f64,
    pub lift: f64,
    pub lower: f64,
    pub hold: f64,
    /// Radians above the start angle.
    pub amplitude: f64,
    pub failure: Option<FailureKind>,
}

pub struct Plan {
    pub start_angle: f64,
    pub reps: Vec<Rep>,
    pub duration: f64,
    /// The curl drives θ_f with θ_u held at 0; the raises move both together.
    pub curl: bool,
    /// In a raise, θ_f − θ_u, rad.
    pub elbow: f64,
}

/// `movement` is the request's, or `simulate_as` in its place.
pub fn plan(
    config: &Config,
    request: &CaptureRequest,
    movement: &str,
    rng: &mut SplitMix,
) -> Result<Plan, PluginError> {
    let curl = match movement {
        "lateral_raise" | "front_raise" => false,
        "curl" => true,
        other => {
            return Err(PluginError(format!(
                "movement: expected one of `lateral_raise`, `front_raise`, `curl`, found `{other}`; an exercise \
                 with movements of its own can name one of these in this source's `simulate_as`"
            )));
        }
    };
    if curl && config.elbow_deg != 0.0 {
        return Err(PluginError(format!(
            "elbow_deg: holds the elbow in a raise, but a curl moves it; found {} for movement `curl`",
            config.elbow_deg
        )));
    }
    let [from, to] = request.range_deg.map(f64::to_radians);
    let mut reps = Vec::new();
    let mut t = config.lead_s;
    for number in 1..=request.repetitions {
        let failure = config
            .failing_reps
            .iter()
            .find(|f| f.rep == number)
            .map(|f| f.kind);
        let vary = |rng: &mut SplitMix, sd: f64| (1.0 + sd * rng.normal()).clamp(0.5, 1.5);
        let mut amplitude = (to - from) * vary(rng, config.range_variability);
        let mut lift = request.lift_s * vary(rng, config.tempo_variability);
        let mut lower = request.lower_s * vary(rng, config.tempo_variability);
        match failure {
            Some(FailureKind::ShortRange) => amplitude = 0.5 * (to - from),
            Some(FailureKind::TooFast) => {
                lift = 0.4 * request.lift_s;
                lower = 0.4 * request.lower_s;
            }
            Some(FailureKind::Jerky) => {
                lift = 0.75 * request.lift_s;
                lower = 0.75 * request.lower_s;
            }
            Some(FailureKind::LongGap) | None => {}
        }
        reps.push(Rep {
            start: t,
            lift,
            lower,
            hold: config.hold_s,
            amplitude,
            failure,
        });
        t += lift + config.hold_s + lower + config.rest_s;
    }
    let duration = t - config.rest_s + config.lead_s;
    Ok(Plan {
        start_angle: from,
        reps,
        duration,
        curl,
        elbow: config.elbow_deg.to_radians(),
    })
}

/// Minimum-jerk position, velocity and acceleration fractions for progress τ in [0, 1] over a move of length T.
fn minimum_jerk(tau: f64, period: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    let s = t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
    let v = 30.0 * t * t * (1.0 - t) * (1.0 - t) / period;
    let a = 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t) / (period * period);
    (s, v, a)
}

pub struct Kinematics {
    pub theta_u: [Vec<f64>; 3],
    pub theta_f: [Vec<f64>; 3],
}

impl Kinematics {
    pub fn truth_columns(&self) -> Vec<(String, Vec<f64>)> {
        let names = armbench_plugin_api::requests::kinematic_columns::ALL;
        let values = self.theta_u.iter().chain(&self.theta_f).cloned();
        names
            .iter()
            .map(|n| format!("truth.{n}"))
            .zip(values)
            .collect()
    }
}

/// The driving angle and its derivatives at time t.
fn driving_at(plan: &Plan, t: f64) -> (f64, f64, f64) {
    for rep in &plan.reps {
        let peak = rep.start + rep.lift;
        let descent = peak + rep.hold;
        let end = descent + rep.lower;
        if t >= peak && t < descent {
            return (plan.start_angle + rep.amplitude, 0.0, 0.0);
        }
        if t >= rep.start && t < peak {
            let (s, v, a) = minimum_jerk((t - rep.start) / rep.lift, rep.lift);
            return (
                plan.start_angle + rep.amplitude * s,
                rep.amplitude * v,
                rep.amplitude * a,
            );
        }
        if t >= descent && t < end {
            let (s, v, a) = minimum_jerk((t - descent) / rep.lower, rep.lower);
            return (
                plan.start_angle + rep.amplitude * (1.0 - s),
                -rep.amplitude * v,
                -rep.amplitude * a,
            );
        }
    }
    (plan.start_angle, 0.0, 0.0)
}

pub fn sample(plan: &Plan, rate_hz: f64) -> Kinematics {
    // The tolerance keeps a duration that is a whole number of frames (13.6 s × 100 Hz) from gaining one.
    let frames = (plan.duration * rate_hz - 1e-9).ceil() as usize + 1;
    let mut driving: [Vec<f64>; 3] = Default::default();
    for i in 0..frames {
        let (p, v, a) = driving_at(plan, i as f64 / rate_hz);
        driving[0].push(p);
        driving[1].push(v);
        driving[2].push(a);
    }
    if plan.curl {
        Kinematics {
            theta_u: [vec![0.0; frames], vec![0.0; frames], vec![0.0; frames]],
            theta_f: driving,
        }
    } else {
        let [p, v, a] = driving.clone();
        Kinematics {
            theta_u: driving,
            theta_f: [p.iter().map(|x| x + plan.elbow).collect(), v, a],
        }
    }
}
