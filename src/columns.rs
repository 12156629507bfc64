//! The columns of a run's log, defined once: `timeseries.csv` (`crate::output`), the plots
//! (`crate::plot`) and any embedder that wants a run as named arrays read a sample through
//! these. Each name carries its unit (`_m`, `_m_s2`); a 3-vector is three columns
//! `<base>_x_<unit>`, `_y_`, `_z_`. Frame: the paper's (`e3` down).

use crate::runner::Sample;
use controller::{GeometricTerms, LawTerms, UdeTerms};
use nalgebra::Vector3;

/// The column names.
pub mod col {
    /// A 3-vector's three columns.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub struct Vec3 {
        pub base: &'static str,
        pub unit: &'static str,
    }

    impl Vec3 {
        /// The column of component `axis` (`'x'`, `'y'`, `'z'`).
        pub fn name(&self, axis: char) -> String {
            format!("{}_{axis}_{}", self.base, self.unit)
        }
    }

    const fn v(base: &'static str, unit: &'static str) -> Vec3 {
        Vec3 { base, unit }
    }

    pub const TIME: &str = "t_s";
    pub const P_D: Vec3 = v("p_d", "m");
    pub const P_LOAD: Vec3 = v("p_load", "m");
    pub const V_LOAD: Vec3 = v("v_load", "m_s");
    pub const P_QUAD: Vec3 = v("p_quad", "m");
    /// The quadrotor's attitude quaternion `[w, x, y, z]` (body to inertial, paper frame).
    pub const Q_QUAD: [&str; 4] = ["q_quad_w_1", "q_quad_x_1", "q_quad_y_1", "q_quad_z_1"];
    pub const P_QUAD_DESIRED: Vec3 = v("p_quad_desired", "m");
    pub const E_P: Vec3 = v("e_p", "m");
    pub const LOAD_ERROR: &str = "load_error_m";
    pub const QUAD_ERROR: &str = "quad_error_m";
    pub const N: Vec3 = v("n", "1");
    pub const N_D: Vec3 = v("n_d", "1");
    pub const OMEGA: Vec3 = v("omega", "rad_s");
    pub const CABLE_ANGLE: &str = "cable_angle_deg";
    pub const CABLE_RATE: &str = "cable_rate_deg_s";
    pub const THRUST: &str = "thrust_n";
    pub const BODY_RATE: Vec3 = v("body_rate", "rad_s");
    pub const D_LOAD: Vec3 = v("d_load", "n");
    pub const D_QUAD: Vec3 = v("d_quad", "n");
    pub const DELTA_L_EXTERNAL: Vec3 = v("delta_l_external", "m_s2");
    pub const DELTA_C_EXTERNAL: Vec3 = v("delta_c_external", "rad_s2");
    pub const TENSION: &str = "tension_n";
    pub const FEASIBILITY_P: &str = "feasibility_p";
    // the UDE law's terms
    pub const DELTA_L_HAT: Vec3 = v("delta_l_hat", "m_s2");
    pub const DELTA_C_HAT: Vec3 = v("delta_c_hat", "rad_s2");
    pub const T_X: &str = "t_x_n";
    /// The cable length the law used, and whether it is the measured one (1) or the told (0).
    pub const ELL: &str = "ell_in_use_m";
    pub const ELL_MEASURED: &str = "ell_measured";
    /// The load mass the law used, and the excitation its estimate saw.
    pub const M_L: &str = "m_l_in_use_kg";
    pub const MASS_EXCITATION: &str = "mass_excitation_m2_s4";
    /// The plant's true load mass and cable length.
    pub const M_L_TRUE: &str = "m_l_true_kg";
    pub const ELL_TRUE: &str = "ell_true_m";
    pub const E_R: Vec3 = v("e_r", "1");
    // the geometric law's terms
    pub const LOAD_FORCE_A: Vec3 = v("load_force_a", "n");
    pub const TENSION_DEMAND: &str = "tension_demand_n";
    pub const E_Q: Vec3 = v("e_q", "1");
    pub const E_Q_DOT: Vec3 = v("e_q_dot", "1_s");
    pub const E_ROT: Vec3 = v("e_rot", "1");
}

/// A column: its header (name and unit) and how to read it from a sample.
pub type Column = (String, Box<dyn Fn(&Sample) -> f64>);

fn scalar(name: &str, f: impl Fn(&Sample) -> f64 + 'static) -> Column {
    (name.to_string(), Box::new(f))
}

fn vec3(c: col::Vec3, f: impl Fn(&Sample) -> Vector3<f64> + Copy + 'static) -> [Column; 3] {
    [
        (
            c.name('x'),
            Box::new(move |s: &Sample| f(s).x) as Box<dyn Fn(&Sample) -> f64>,
        ),
        (c.name('y'), Box::new(move |s: &Sample| f(s).y)),
        (c.name('z'), Box::new(move |s: &Sample| f(s).z)),
    ]
}

/// One of the UDE law's terms of a sample, by reference (zero for a sample of another law: a
/// log holds one law).
fn ude<T: Default>(s: &Sample, term: impl Fn(&UdeTerms) -> T) -> T {
    s.diagnostics.law.ude().map_or_else(T::default, term)
}

/// One of the geometric law's terms of a sample, the same way.
fn geometric<T: Default>(s: &Sample, term: impl Fn(&GeometricTerms) -> T) -> T {
    match &s.diagnostics.law {
        LawTerms::Geometric(g) => term(g),
        LawTerms::Ude(_) => T::default(),
    }
}

/// Every column of a run whose law left terms like `law`, in order: the core every law
/// has, then what that law really computes.
pub fn columns(law: &LawTerms) -> Vec<Column> {
    let mut c: Vec<Column> = vec![scalar(col::TIME, |s| s.t)];
    c.extend(vec3(col::P_D, |s| s.p_d));
    c.extend(vec3(col::P_LOAD, |s| s.p_l));
    c.extend(vec3(col::V_LOAD, |s| s.v_l));
    c.extend(vec3(col::P_QUAD, |s| s.p_q));
    for (i, name) in col::Q_QUAD.iter().enumerate() {
        c.push(scalar(name, move |s| s.q_quad[i]));
    }
    c.extend(vec3(col::P_QUAD_DESIRED, |s| s.p_q_desired));
    c.extend(vec3(col::E_P, |s| s.diagnostics.e_p));
    c.push(scalar(col::LOAD_ERROR, |s| s.load_error));
    c.push(scalar(col::QUAD_ERROR, |s| s.quad_error));
    c.extend(vec3(col::N, |s| s.diagnostics.n));
    c.extend(vec3(col::N_D, |s| s.diagnostics.n_d));
    c.extend(vec3(col::OMEGA, |s| s.diagnostics.omega));
    c.push(scalar(col::CABLE_ANGLE, |s| s.cable_angle_deg));
    c.push(scalar(col::CABLE_RATE, |s| s.cable_rate_deg_s));
    c.push(scalar(col::THRUST, |s| s.command.thrust));
    c.extend(vec3(col::BODY_RATE, |s| s.command.body_rates));
    match law {
        LawTerms::Ude(_) => {
            c.extend(vec3(col::DELTA_L_HAT, |s| ude(s, |u| u.delta_l_hat)));
            c.extend(vec3(col::DELTA_C_HAT, |s| ude(s, |u| u.delta_c_hat)));
            c.push(scalar(col::T_X, |s| ude(s, |u| u.t_x)));
            c.extend(vec3(col::E_R, |s| ude(s, |u| u.e_r)));
            c.push(scalar(col::ELL, |s| ude(s, |u| u.ell)));
            c.push(scalar(col::ELL_MEASURED, |s| {
                ude(s, |u| u.ell_measured as u8 as f64)
            }));
            c.push(scalar(col::M_L, |s| ude(s, |u| u.m_l)));
            c.push(scalar(col::MASS_EXCITATION, |s| {
                ude(s, |u| u.mass_excitation)
            }));
            c.push(scalar(col::M_L_TRUE, |s| s.true_m_l));
            c.push(scalar(col::ELL_TRUE, |s| s.true_ell));
        }
        LawTerms::Geometric(_) => {
            c.extend(vec3(col::LOAD_FORCE_A, |s| geometric(s, |g| g.load_force)));
            c.push(scalar(col::TENSION_DEMAND, |s| {
                geometric(s, |g| g.tension_demand)
            }));
            c.extend(vec3(col::E_Q, |s| geometric(s, |g| g.e_q)));
            c.extend(vec3(col::E_Q_DOT, |s| geometric(s, |g| g.e_q_dot)));
            c.extend(vec3(col::E_ROT, |s| geometric(s, |g| g.e_rot)));
        }
    }
    c.extend(vec3(col::D_LOAD, |s| s.forces.load));
    c.extend(vec3(col::D_QUAD, |s| s.forces.quad));
    c.extend(vec3(col::DELTA_L_EXTERNAL, |s| s.delta_l_external));
    c.extend(vec3(col::DELTA_C_EXTERNAL, |s| s.delta_c_external));
    c.push(scalar(col::TENSION, |s| s.tension));
    c.push(scalar(col::FEASIBILITY_P, |s| s.feasibility_p));
    c
}

/// The columns of this log (its first sample's law).
pub fn columns_of(samples: &[Sample]) -> Vec<Column> {
    columns(
        &samples
            .first()
            .map(|s| s.diagnostics.law)
            .unwrap_or_default(),
    )
}
