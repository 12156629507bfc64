//! Every derivative the law uses (`Ḟ_xd, F̈_xd, F⃛_xd, ω̇_d, ω̈_d, ṙ_d`) against central finite
//! differences along the model's own closed loop (docs/control-law.md §4.2, and §4.3 with its constants `c_L`,
//! `f_C` held), integrated here by RK4 from the model equations written out independently of the
//! controller's jets.

use controller::math::{e3, project_out};
use controller::trajectory::{ConstantSpeed, Viviani};
use controller::ude::{LawJets, ModelState};
use controller::{Trajectory, UdeController, UdeParams};
use nalgebra::Vector3;

/// The closed-loop model: `ė_p = e_v`, `ė_v = T_x n/m_L + g e3 - p̈_d + c_L`, `ṅ = ω × n`,
/// `ω̇ = n × τ_x + a_C + n × f_C` (a_C, c_L, f_C held), UDE filters by their own equations.
struct Model<'a> {
    ctl: &'a UdeController,
    traj: &'a dyn Trajectory,
    r: Vector3<f64>,
    a_c: Vector3<f64>,
    c_l: Vector3<f64>,
    f_c: Vector3<f64>,
}

type X = [Vector3<f64>; 6];

fn to_state(x: &X, c_l: Vector3<f64>, f_c: Vector3<f64>) -> ModelState {
    ModelState {
        e_p: x[0],
        e_v: x[1],
        n: x[2],
        omega: x[3],
        varpi_l: x[4],
        varpi_c: x[5],
        c_l,
        f_c,
    }
}

impl Model<'_> {
    fn law(&self, t: f64, x: &X) -> LawJets {
        let state = to_state(x, self.c_l, self.f_c);
        self.ctl.evaluate(&state, &self.traj.sample(t), &self.r)
    }

    fn rhs(&self, t: f64, x: &X) -> X {
        let p = &self.ctl.params;
        let (m, k) = (&p.model, &p.gains);
        let refp = self.traj.sample(t);
        let law = self.law(t, x);
        let (t_x, tau_x, f_xd) = (law.t_x.value(), law.tau_x.value(), law.f_xd.value());
        let [_e_p, e_v, n, w, vl, vc] = *x;
        let v_l = e_v + refp.p[1];
        let n_dot = w.cross(&n);
        [
            e_v,
            n * t_x / m.m_l + e3() * m.g - refp.p[2] + self.c_l,
            n_dot,
            n.cross(&tau_x) + self.a_c + n.cross(&self.f_c),
            -vl * k.k_l - v_l * k.k_l - f_xd / m.m_l - e3() * m.g,
            -vc * k.k_c - n.cross(&w) * k.k_c - n_dot.cross(&w) + project_out(&n, &tau_x),
        ]
    }

    /// State at `t0 + span` by RK4 with `steps` steps (span may be negative).
    fn flow(&self, t0: f64, x0: &X, span: f64, steps: usize) -> X {
        let h = span / steps as f64;
        let add = |a: &X, b: &X, s: f64| -> X { std::array::from_fn(|i| a[i] + b[i] * s) };
        let mut x = *x0;
        for i in 0..steps {
            let t = t0 + i as f64 * h;
            let k1 = self.rhs(t, &x);
            let k2 = self.rhs(t + h / 2.0, &add(&x, &k1, h / 2.0));
            let k3 = self.rhs(t + h / 2.0, &add(&x, &k2, h / 2.0));
            let k4 = self.rhs(t + h, &add(&x, &k3, h));
            x = std::array::from_fn(|j| x[j] + (k1[j] + (k2[j] + k3[j]) * 2.0 + k4[j]) * (h / 6.0));
        }
        x
    }
}

/// Relative error of a jet derivative against a finite difference.
fn rel_err(jet: Vector3<f64>, fd: Vector3<f64>) -> f64 {
    (jet - fd).norm() / jet.norm().max(1e-3)
}

/// Check every derivative at one state of the model with held constants `(c_l, f_c)`: each
/// within 1e-6 of its central difference at h = 2.5e-5 s, and each error falling as h² (at least
/// 3x when h halves from 5e-5 s).
fn check_all_derivatives(c_l: Vector3<f64>, f_c: Vector3<f64>) {
    let ctl = UdeController::new(UdeParams::default());
    let traj = ConstantSpeed::new(Viviani, 1.0, Vector3::zeros());
    let t0 = 3.7;
    // A state away from the reference and with the cable swinging, so no term vanishes.
    let n = Vector3::new(0.2, -0.15, -1.0).normalize();
    let x0: X = [
        Vector3::new(0.05, -0.03, 0.02),
        Vector3::new(-0.1, 0.2, 0.05),
        n,
        project_out(&n, &Vector3::new(0.3, -0.4, 0.2)),
        Vector3::new(0.02, -0.5, 0.1),
        Vector3::new(-0.05, 0.01, 0.03),
    ];
    let r = Vector3::new(0.05, -0.1, 1.0).normalize();
    let law0 = ctl.evaluate(&to_state(&x0, c_l, f_c), &traj.sample(t0), &r);
    let f_x = law0.f_x.value();
    let a_c = -n.cross(&project_out(&r, &f_x)) / (ctl.params.model.m_q * ctl.params.model.ell);
    let model = Model {
        ctl: &ctl,
        traj: &traj,
        r,
        a_c,
        c_l,
        f_c,
    };
    type Pick = fn(&LawJets, usize) -> Vector3<f64>;
    // (name, the jet's k-th derivative, k): the derivative is checked against the FD of order k-1
    let quantities: [(&str, Pick, usize); 8] = [
        ("dF_xd/dt", |l, k| l.f_xd.deriv(k), 1),
        ("d2F_xd/dt2", |l, k| l.f_xd.deriv(k), 2),
        ("d3F_xd/dt3", |l, k| l.f_xd.deriv(k), 3),
        ("domega_d/dt", |l, k| l.omega_d.deriv(k), 1),
        ("d2omega_d/dt2", |l, k| l.omega_d.deriv(k), 2),
        ("dr_d/dt", |l, k| l.r_d.deriv(k), 1),
        // and the UDE estimates, propagated along the model rather than frozen
        ("dDelta_L/dt", |l, k| l.delta_l.deriv(k), 1),
        ("dDelta_C/dt", |l, k| l.delta_c.deriv(k), 1),
    ];
    let errors_at = |h: f64| -> Vec<f64> {
        let xp = model.flow(t0, &x0, h, 4);
        let xm = model.flow(t0, &x0, -h, 4);
        let (lp, lm) = (model.law(t0 + h, &xp), model.law(t0 - h, &xm));
        quantities
            .iter()
            .map(|(_, pick, k)| {
                let fd = (pick(&lp, k - 1) - pick(&lm, k - 1)) / (2.0 * h);
                rel_err(pick(&law0, *k), fd)
            })
            .collect()
    };
    let (coarse, fine) = (errors_at(5e-5), errors_at(2.5e-5));
    for (i, (name, _, _)) in quantities.iter().enumerate() {
        eprintln!(
            "{name}: relative error {:e} at h = 5e-5, {:e} at 2.5e-5 (ratio {:.2})",
            coarse[i],
            fine[i],
            coarse[i] / fine[i]
        );
        assert!(fine[i] < 1e-6, "{name}: relative error {:e}", fine[i]);
        assert!(
            coarse[i] / fine[i] > 3.0,
            "{name}: error does not fall as h² ({:e} -> {:e})",
            coarse[i],
            fine[i]
        );
    }
    assert!(
        law0.passes <= 8,
        "jet recursion took {} passes",
        law0.passes
    );
}

#[test]
fn law_derivatives_match_finite_differences_along_the_disturbance_free_model() {
    check_all_derivatives(Vector3::zeros(), Vector3::zeros());
}

#[test]
fn law_derivatives_match_finite_differences_along_the_disturbance_aware_model() {
    // held constants of the size a 0.03 N force on the load and a cable torque give
    check_all_derivatives(Vector3::new(0.6, -0.2, 0.1), Vector3::new(0.5, 0.3, -0.4));
}
