//! A chain reduced to the few constants its equations of motion depend on, for evaluating it at many samples.
//!
//! Every body and spring of a [`Chain`] enters M, c, G and S through the links' sines and cosines and those of
//! Δ = θ_f − θ_u only, with coefficients fixed by the chain. With u_k = (sin θ_k, −cos θ_k), n_k = (cos θ_k,
//! sin θ_k) and L the upper link's length, a body of mass m and centroidal inertia I at (a, c) (along, across)
//! contributes:
//! - on the upper arm, J = [a n_u − c u_u, 0]: M_uu += m(a² + c²) + I, G_u += m g (a sin θ_u + c cos θ_u), and
//!   no velocity term (JᵀJ̇θ̇ = 0 for a body turning about a fixed axis);
//! - on the forearm, J = [L n_u, a n_f − c u_f]: M_uu += m L², M_uf += m L (a cos Δ − c sin Δ),
//!   M_ff += m(a² + c²) + I, c = m L (a sin Δ + c cos Δ) (−θ̇_f², θ̇_u²), G_u += m g L sin θ_u,
//!   G_f += m g (a sin θ_f + c cos θ_f);
//! - on the ground, nothing.
//!
//! A spring's stretch p_b − p_a is r = r₀ + α u_u + β n_u + γ u_f + δ n_f (r₀ from ground points, α and β from
//! upper-arm points, L in α and γ, δ from forearm points, each with the sign of its end), and S = K Jᵣᵀ r
//! expands to
//!   S_u = K [α (r₀ₓ cos θ_u + r₀ᵧ sin θ_u) − β (r₀ₓ sin θ_u − r₀ᵧ cos θ_u) + (αγ + βδ) sin Δ + (αδ − βγ) cos Δ],
//!   S_f = K [γ (r₀ₓ cos θ_f + r₀ᵧ sin θ_f) − δ (r₀ₓ sin θ_f − r₀ᵧ cos θ_f) − (αγ + βδ) sin Δ − (αδ − βγ) cos Δ].
//!
//! Summed once per chain, these make a sample about sixty multiplications and additions instead of a pass over
//! every body's Jacobian. The values agree with the general [`Chain`] to rounding, not to the bit: the sums are
//! taken in another order (the tests hold them to 1e-12).

use nalgebra::{Matrix2, Vector2};

use crate::chain::{Chain, ForceParts, Frame, JointTorques, Point, Sample};

/// A [`Chain`]'s constants. Make one with [`Chain::lumped`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lumped {
    /// M_uu, constant for a two-link chain.
    uu: f64,
    /// M_uf = `uf_cos` cos Δ − `uf_sin` sin Δ; the same two give the velocity terms.
    uf_cos: f64,
    uf_sin: f64,
    /// M_ff, constant.
    ff: f64,
    /// G_u = `gu_sin` sin θ_u + `gu_cos` cos θ_u, and G_f likewise with θ_f.
    gu_sin: f64,
    gu_cos: f64,
    gf_sin: f64,
    gf_cos: f64,
    /// S_u = `su_cos` cos θ_u + `su_sin` sin θ_u + `sd_sin` sin Δ + `sd_cos` cos Δ; S_f the same with θ_f and
    /// the Δ terms negated.
    su_cos: f64,
    su_sin: f64,
    sf_cos: f64,
    sf_sin: f64,
    sd_sin: f64,
    sd_cos: f64,
}

/// A spring end's share of the stretch r = r₀ + α u_u + β n_u + γ u_f + δ n_f.
#[derive(Clone, Copy, Default)]
struct Stretch {
    ground: [f64; 2],
    alpha: f64,
    beta: f64,
    gamma: f64,
    delta: f64,
}

impl Stretch {
    fn add(&mut self, p: &Point, upper_length: f64, sign: f64) {
        match p.frame {
            Frame::Ground => {
                self.ground[0] += sign * p.along;
                self.ground[1] += sign * p.across;
            }
            Frame::Upper => {
                self.alpha += sign * p.along;
                self.beta += sign * p.across;
            }
            Frame::Fore => {
                self.alpha += sign * upper_length;
                self.gamma += sign * p.along;
                self.delta += sign * p.across;
            }
        }
    }
}

impl Chain {
    /// This chain's constants, for [`Lumped::sample`].
    pub fn lumped(&self) -> Lumped {
        let l = self.upper_length;
        let g = self.gravity;
        let mut k = Lumped {
            uu: 0.0,
            uf_cos: 0.0,
            uf_sin: 0.0,
            ff: 0.0,
            gu_sin: 0.0,
            gu_cos: 0.0,
            gf_sin: 0.0,
            gf_cos: 0.0,
            su_cos: 0.0,
            su_sin: 0.0,
            sf_cos: 0.0,
            sf_sin: 0.0,
            sd_sin: 0.0,
            sd_cos: 0.0,
        };
        for body in &self.bodies {
            let (m, a, c) = (body.mass, body.com.along, body.com.across);
            match body.com.frame {
                Frame::Ground => {}
                Frame::Upper => {
                    k.uu += m * (a * a + c * c) + body.inertia;
                    k.gu_sin += m * g * a;
                    k.gu_cos += m * g * c;
                }
                Frame::Fore => {
                    k.uu += m * l * l;
                    k.uf_cos += m * l * a;
                    k.uf_sin += m * l * c;
                    k.ff += m * (a * a + c * c) + body.inertia;
                    k.gu_sin += m * g * l;
                    k.gf_sin += m * g * a;
                    k.gf_cos += m * g * c;
                }
            }
        }
        for spring in &self.springs {
            let mut r = Stretch::default();
            r.add(&spring.b, l, 1.0);
            r.add(&spring.a, l, -1.0);
            let stiffness = spring.stiffness;
            let [x, y] = r.ground;
            k.su_cos += stiffness * (r.alpha * x + r.beta * y);
            k.su_sin += stiffness * (r.alpha * y - r.beta * x);
            k.sf_cos += stiffness * (r.gamma * x + r.delta * y);
            k.sf_sin += stiffness * (r.gamma * y - r.delta * x);
            k.sd_sin += stiffness * (r.alpha * r.gamma + r.beta * r.delta);
            k.sd_cos += stiffness * (r.alpha * r.delta - r.beta * r.gamma);
        }
        k
    }
}

/// The sines and cosines one sample needs: of each link's angle and of the elbow's, Δ = θ_f − θ_u.
#[derive(Clone, Copy, Debug)]
pub struct Trig {
    sin: [f64; 2],
    cos: [f64; 2],
    sin_delta: f64,
    cos_delta: f64,
}

impl Trig {
    /// From (θ_u, θ_f).
    pub fn of(q: &Vector2<f64>) -> Trig {
        let (su, cu) = q[0].sin_cos();
        let (sf, cf) = q[1].sin_cos();
        Trig::new([su, sf], [cu, cf])
    }

    /// From sin θ and cos θ of (upper arm, forearm), taken elsewhere (a whole column at a time).
    pub fn new(sin: [f64; 2], cos: [f64; 2]) -> Trig {
        let ([su, sf], [cu, cf]) = (sin, cos);
        Trig {
            sin,
            cos,
            sin_delta: sf * cu - cf * su,
            cos_delta: cf * cu + sf * su,
        }
    }
}

impl Lumped {
    fn mass_matrix(&self, t: &Trig) -> Matrix2<f64> {
        let uf = self.uf_cos * t.cos_delta - self.uf_sin * t.sin_delta;
        Matrix2::new(self.uu, uf, uf, self.ff)
    }

    /// The generalized forces at (θ, θ̇, θ̈), as [`Chain::inverse_dynamics`] gives them.
    pub fn inverse_dynamics(
        &self,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        qdd: &Vector2<f64>,
    ) -> ForceParts {
        let t = Trig::of(q);
        self.parts(&t, &self.mass_matrix(&t), qd, qdd)
    }

    fn parts(
        &self,
        t: &Trig,
        m: &Matrix2<f64>,
        qd: &Vector2<f64>,
        qdd: &Vector2<f64>,
    ) -> ForceParts {
        let swing = self.uf_cos * t.sin_delta + self.uf_sin * t.cos_delta;
        let velocity = Vector2::new(-(qd[1] * qd[1]) * swing, qd[0] * qd[0] * swing);
        let gravity = Vector2::new(
            self.gu_sin * t.sin[0] + self.gu_cos * t.cos[0],
            self.gf_sin * t.sin[1] + self.gf_cos * t.cos[1],
        );
        let elbow = self.sd_sin * t.sin_delta + self.sd_cos * t.cos_delta;
        let spring = Vector2::new(
            self.su_cos * t.cos[0] + self.su_sin * t.sin[0] + elbow,
            self.sf_cos * t.cos[1] + self.sf_sin * t.sin[1] - elbow,
        );
        ForceParts {
            inertial: m * qdd + velocity,
            gravity,
            spring,
        }
    }

    /// What [`Chain::sample`] gives, from this chain's constants and `bare`'s (the arm without the device).
    pub fn sample(
        &self,
        bare: &Lumped,
        (q, qd, qdd): (&Vector2<f64>, &Vector2<f64>, &Vector2<f64>),
        s: &Vector2<f64>,
    ) -> Sample {
        self.sample_with(bare, &Trig::of(q), (qd, qdd), s)
    }

    /// [`Lumped::sample`] with the sines and cosines of θ given.
    pub fn sample_with(
        &self,
        bare: &Lumped,
        t: &Trig,
        (qd, qdd): (&Vector2<f64>, &Vector2<f64>),
        s: &Vector2<f64>,
    ) -> Sample {
        let m = self.mass_matrix(t);
        Sample {
            torques: JointTorques::from_parts(&self.parts(t, &m, qd, qdd)),
            inertia: s.dot(&(m * s)),
            bare_inertia: s.dot(&(bare.mass_matrix(t) * s)),
        }
    }
}
