//! The paper's exoskeleton equations exactly as printed: Eq 8 (lateral raise), Eq 10 (front raise) and Eq 12
//! (curl), in SI units. They are kept so a reader can see what the errata of `docs/model.md` change; nothing here
//! is the corrected model. What stays as printed: the signs; the inertias "about the joint" next to the m·d² terms
//! that count the same parallel-axis part again (erratum 3); m_2 l_G2² in Eq 8's gravity term (erratum 5, a length
//! squared where a length belongs); the spring potential in Eq 8 where its torque belongs (erratum 8); the sin 2θ
//! term of Eq 10 (erratum 7); and every spring term printed, so K3's r_u term acts in Eqs 10 and 12 whatever its
//! setting (erratum 9). A spring that the movement does not engage sits at its zero position, setting 0.

use armbench_plugin_api::{PluginError, SubjectParams};

use crate::config::{Element, SpringSpec};
use crate::geometry::Rig;
use crate::movement::Movement;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Equation {
    Eq8,
    Eq10,
    Eq12,
}

impl Equation {
    pub fn for_movement(movement: Option<Movement>, name: &str) -> Result<Self, PluginError> {
        match movement {
            Some(Movement::LateralRaise) => Ok(Equation::Eq8),
            Some(Movement::FrontRaise) => Ok(Equation::Eq10),
            Some(Movement::Curl) => Ok(Equation::Eq12),
            None => Err(PluginError(format!(
                "formulation `printed` has equations for `lateral_raise` (Eq 8), `front_raise` (Eq 10) and \
                 `curl` (Eq 12) only, found movement `{name}`"
            ))),
        }
    }

    pub fn number(self) -> u8 {
        match self {
            Equation::Eq8 => 8,
            Equation::Eq10 => 10,
            Equation::Eq12 => 12,
        }
    }
}

/// Every symbol of Eqs 8-12, SI units (kg, m, kg·m², N/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    pub r_u: f64,
    pub r_f: f64,
    pub m_u: f64,
    pub m_f: f64,
    pub zeta: f64,
    pub xi: f64,
    /// Centroidal I_u, I_f.
    pub i_u: f64,
    pub i_f: f64,
    pub m_2: f64,
    pub l_g2: f64,
    /// Centroidal I_G2, I_G3, I_G4.
    pub i_g2: f64,
    pub i_g3: f64,
    pub i_g4: f64,
    pub m_3: f64,
    pub l_3: f64,
    pub m_4: f64,
    pub l_4: f64,
    pub k_1: f64,
    pub l_pb1: f64,
    pub l_cp: f64,
    pub l_ca1: f64,
    pub k_2: f64,
    pub l_eb2: f64,
    pub l_sa2: f64,
    pub k_3: f64,
    pub l_eb3: f64,
    pub l_sa3: f64,
}

impl Params {
    /// The engaged spring's setting is `engaged.1` m; the others are at their zero position.
    pub fn new(rig: &Rig, subject: &SubjectParams, engaged: Option<(&SpringSpec, f64)>) -> Self {
        let setting = |parameter: &str| {
            engaged
                .filter(|(spec, _)| spec.element.parameter() == parameter)
                .map_or(0.0, |(_, s)| s)
        };
        let mut p = Params {
            r_u: subject.upper_arm.length_m,
            r_f: subject.forearm.length_m,
            m_u: subject.upper_arm.mass_kg,
            m_f: subject.forearm.mass_kg,
            zeta: subject.upper_arm.com_ratio,
            xi: subject.forearm.com_ratio,
            i_u: subject.upper_arm.inertia(),
            i_f: subject.forearm.inertia(),
            m_2: rig.device.link2.mass,
            l_g2: rig.device.link2.com,
            i_g2: rig.device.link2.inertia,
            i_g3: rig.device.link3_mass * rig.upper_length.powi(2) / 12.0,
            i_g4: rig.device.link4_mass * rig.link4_length.powi(2) / 12.0,
            m_3: rig.device.link3_mass,
            l_3: rig.upper_length,
            m_4: rig.device.link4_mass,
            l_4: rig.link4_length,
            k_1: 0.0,
            l_pb1: 0.0,
            l_cp: 0.0,
            l_ca1: setting("l_CA1"),
            k_2: 0.0,
            l_eb2: rig.l_eb2(),
            l_sa2: setting("l_SA2"),
            k_3: 0.0,
            l_eb3: 0.0,
            l_sa3: setting("l_SA3"),
        };
        for spring in &rig.device.springs {
            match spring.element {
                Element::K1 { l_pb1, l_cp } => {
                    (p.k_1, p.l_pb1, p.l_cp) = (spring.stiffness, l_pb1, l_cp);
                }
                Element::K2 { .. } => p.k_2 = spring.stiffness,
                Element::K3 { l_eb3, .. } => (p.k_3, p.l_eb3) = (spring.stiffness, l_eb3),
            }
        }
        p
    }
}

/// The printed driven-joint torque at one instant, split as the host's columns are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torque {
    /// The θ̈ term, N·m.
    pub inertial: f64,
    /// The g sin θ term, N·m.
    pub gravity: f64,
    /// The K terms, N·m.
    pub spring: f64,
    /// The θ̈ coefficient, kg·m².
    pub inertia: f64,
    /// The coefficient's device terms: the left side of Sec. 3's inequality.
    pub device_inertia: f64,
}

/// `theta`, `ddtheta`: θ_u for Eqs 8 and 10, θ_f for Eq 12.
pub fn torque(equation: Equation, p: &Params, gravity: f64, theta: f64, ddtheta: f64) -> Torque {
    let (ru, rf, z, x) = (p.r_u, p.r_f, p.zeta, p.xi);
    let (l3, l4) = (p.l_3, p.l_4);
    let (sin, cos) = theta.sin_cos();
    // "About the shoulder" by the parallel-axis theorem, as Secs. 2.4.1-2.4.2 instruct, straight arm.
    let i_u_s = p.i_u + p.m_u * (z * ru).powi(2);
    let i_f_s = p.i_f + p.m_f * (ru + x * rf).powi(2);
    let i_g2_s = p.i_g2 + p.m_2 * p.l_g2.powi(2);
    let i_g3_s = p.i_g3 + p.m_3 * (0.5 * l3).powi(2);
    let i_g4_s = p.i_g4 + p.m_4 * (l3 + 0.5 * l4).powi(2);
    let arm_about_s = i_u_s
        + i_f_s
        + (p.m_u * z * z + p.m_f) * ru * ru
        + p.m_f * x * x * rf * rf
        + 2.0 * p.m_f * x * ru * rf;
    let links_3_4_s = i_g3_s
        + i_g4_s
        + 0.25 * p.m_3 * l3 * l3
        + p.m_4 * l3 * l3
        + 0.25 * p.m_4 * l4 * l4
        + p.m_4 * l3 * l4;
    let arm_moment = p.m_u * z * ru + p.m_f * ru + p.m_f * x * rf;
    let (arm, device, moment, spring) = match equation {
        Equation::Eq8 => (
            arm_about_s,
            i_g2_s + p.m_2 * p.l_g2.powi(2) + links_3_4_s,
            arm_moment + p.m_2 * p.l_g2.powi(2) + 0.5 * p.m_3 * l3 + 0.5 * p.m_4 * l4 + p.m_4 * l3,
            -p.k_1 * p.l_pb1 * (p.l_ca1 * cos - p.l_cp * sin),
        ),
        Equation::Eq10 => (
            arm_about_s,
            links_3_4_s,
            arm_moment + 0.5 * p.m_3 * l3 + p.m_4 * l3 + 0.5 * p.m_4 * l4,
            (p.k_2 * p.l_sa2 - p.k_3 * p.l_sa3) * ru * sin
                - (p.k_2 * p.l_eb2 - p.k_3 * p.l_eb3) * ru * sin
                + 2.0
                    * (p.k_2 * p.l_eb2 * p.l_sa2 + p.k_3 * p.l_eb3 * p.l_sa3)
                    * (2.0 * theta).sin(),
        ),
        Equation::Eq12 => {
            let i_f_e = p.i_f + p.m_f * (x * rf).powi(2);
            let i_g4_e = p.i_g4 + p.m_4 * (0.5 * l4).powi(2);
            (
                i_f_e + p.m_f * x * x * rf * rf,
                i_g4_e + 0.25 * p.m_4 * l4 * l4,
                p.m_f * x * rf + 0.5 * p.m_4 * l4,
                -(p.k_2 * p.l_eb2 - p.k_3 * p.l_eb3) * ru * sin
                    + (p.k_2 * p.l_eb2 * p.l_sa2 + p.k_3 * p.l_eb3 * p.l_sa3) * sin,
            )
        }
    };
    let inertia = arm + device;
    Torque {
        inertial: inertia * ddtheta,
        gravity: moment * gravity * sin,
        spring,
        inertia,
        device_inertia: device,
    }
}
