//! The paper's free-weight equations exactly as printed: Eqs 7 and 9 for the straight-arm raises, Eq 11 for the
//! curl. They are kept so a reader can see what the errata of `docs/model.md` change; nothing here is the
//! corrected model. The printed signs stay (Eqs 7 and 9 subtract the gravity term, erratum 2), and so do the
//! inertias "about the joint" next to the m·d² terms that count the same parallel-axis part again (erratum 3).

use armbench_plugin_api::PluginError;

/// The arm of Eqs 3-11 in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arm {
    /// r_u, r_f: S to E and E to H, m.
    pub upper_length: f64,
    pub fore_length: f64,
    pub upper_mass: f64,
    pub fore_mass: f64,
    /// ζ and ξ.
    pub upper_com_ratio: f64,
    pub fore_com_ratio: f64,
    /// I_u, I_f: centroidal, kg·m².
    pub upper_inertia: f64,
    pub fore_inertia: f64,
}

/// Which printed equation a movement reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Equation {
    /// Eq 7 (lateral raise) and Eq 9 (front raise), which are printed identically: the shoulder torque, θ_u driving.
    Raise,
    /// Eq 11: the elbow torque with θ_u ≡ 0, θ_f driving.
    Curl,
}

impl Equation {
    pub fn for_movement(movement: &str) -> Result<Self, PluginError> {
        match movement {
            "lateral_raise" | "front_raise" => Ok(Equation::Raise),
            "curl" => Ok(Equation::Curl),
            other => Err(PluginError(format!(
                "formulation `printed` has equations for `lateral_raise` (Eq 7), `front_raise` (Eq 9) and `curl` \
                 (Eq 11) only, found movement `{other}`"
            ))),
        }
    }
}

/// The printed driven-joint torque at one instant, split as the host's columns are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torque {
    /// The θ̈ term, N·m.
    pub inertial: f64,
    /// The g sin θ term with its printed sign, N·m.
    pub gravity: f64,
    /// The θ̈ coefficient, kg·m².
    pub inertia: f64,
    /// The coefficient's load terms: I_F + 2 F_h d², the parallel-axis part counted twice.
    pub load_inertia: f64,
}

/// `theta` and `ddtheta` are the driving coordinate (θ_u for the raises, θ_f for the curl); `load_mass` is F_h and
/// `load_inertia` the dumbbell's centroidal I_F.
pub fn torque(
    equation: Equation,
    arm: &Arm,
    load_mass: f64,
    load_inertia: f64,
    gravity: f64,
    theta: f64,
    ddtheta: f64,
) -> Torque {
    let (ru, rf) = (arm.upper_length, arm.fore_length);
    let (mu, mf, fh) = (arm.upper_mass, arm.fore_mass, load_mass);
    let (z, x) = (arm.upper_com_ratio, arm.fore_com_ratio);
    let (inertia, load, moment) = match equation {
        Equation::Raise => {
            // "About the shoulder" by the parallel-axis theorem, as Sec. 2.4.1 instructs.
            let i_u_s = arm.upper_inertia + mu * (z * ru).powi(2);
            let i_f_s = arm.fore_inertia + mf * (ru + x * rf).powi(2);
            let i_load_s = load_inertia + fh * (ru + rf).powi(2);
            let inertia = i_u_s
                + i_f_s
                + i_load_s
                + (mu * z * z + mf + fh) * ru * ru
                + (mf * x * x + fh) * rf * rf
                + 2.0 * (mf * x + fh) * ru * rf;
            let load = i_load_s + fh * ru * ru + fh * rf * rf + 2.0 * fh * ru * rf;
            let moment = -(mu * z * ru + mf * ru + fh * ru + mf * x * rf + fh * rf);
            (inertia, load, moment)
        }
        Equation::Curl => {
            let i_f_e = arm.fore_inertia + mf * (x * rf).powi(2);
            let i_load_e = load_inertia + fh * rf * rf;
            let inertia = i_f_e + i_load_e + (mf * x * x + fh) * rf * rf;
            let load = i_load_e + fh * rf * rf;
            let moment = mf * x * rf + fh * rf;
            (inertia, load, moment)
        }
    };
    Torque {
        inertial: inertia * ddtheta,
        gravity: moment * gravity * theta.sin(),
        inertia,
        load_inertia: load,
    }
}
