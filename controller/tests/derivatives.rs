//! Every derivative the law uses (`Ḟ_xd, F̈_xd, F⃛_xd, ω̇_d, ω̈_d, ṙ_d`) against central finite
//! differences along the model's own closed loop (design.md §8), integrated here by RK4 from the
//! model equations written out independently of the controller's jets.

use controller::math::{e3, project_out};
use controller::trajectory::{ConstantSpeed, Viviani};
use controller::ude::{LawJets, ModelState};
use controller::{Trajectory, UdeController, UdeParams};
use nalgebra::Vector3;

/// The closed-loop model: `ė_p = e_v`, `ė_v = T_x n/m_L + g e3 - p̈_d`, `ṅ = ω × n`,
/// `ω̇ = n × τ_x + a_C` (a_C held), UDE filters by their own equations.
struct Model<'a> {
    ctl: &'a UdeController,
    traj: &'a dyn Trajectory,
    r: Vector3<f64>,
    a_c: Vector3<f64>,
}

type X = [Vector3<f64>; 6];

fn to_state(x: &X) -> ModelState {
    ModelState {
        e_p: x[0],
        e_v: x[1],
        n: x[2],
        omega: x[3],
        varpi_l: x[4],
        varpi_c: x[5],
    }
}

impl Model<'_> {
    fn law(&self, t: f64, x: &X) -> LawJets {
        self.ctl
            .evaluate(&to_state(x), &self.traj.sample(t), &self.r)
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
            n * t_x / m.m_l + e3() * m.g - refp.p[2],
            n_dot,
            n.cross(&tau_x) + self.a_c,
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

fn check(name: &str, jet: Vector3<f64>, fd: Vector3<f64>) {
    let err = (jet - fd).norm() / jet.norm().max(1e-3);
    eprintln!("{name}: relative error {err:e}");
    assert!(
        err < 1e-6,
        "{name}: jet {jet:?} vs finite difference {fd:?} (relative error {err:e})"
    );
}

#[test]
fn law_derivatives_match_finite_differences_along_the_closed_loop_model() {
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
    let law0 = ctl.evaluate(&to_state(&x0), &traj.sample(t0), &r);
    let f_x = law0.f_x.value();
    let a_c = -n.cross(&project_out(&r, &f_x)) / (ctl.params.model.m_q * ctl.params.model.ell);
    let model = Model {
        ctl: &ctl,
        traj: &traj,
        r,
        a_c,
    };
    // FD truncation is O(h²): 2.5e-5 leaves it near 1e-8 relative (measured: it falls 4x per halving).
    let h = 2.5e-5;
    let xp = model.flow(t0, &x0, h, 4);
    let xm = model.flow(t0, &x0, -h, 4);
    let (lp, lm) = (model.law(t0 + h, &xp), model.law(t0 - h, &xm));
    let fd = |f: &dyn Fn(&LawJets) -> Vector3<f64>| (f(&lp) - f(&lm)) / (2.0 * h);
    check("dF_xd/dt", law0.f_xd.deriv(1), fd(&|l| l.f_xd.value()));
    check("d2F_xd/dt2", law0.f_xd.deriv(2), fd(&|l| l.f_xd.deriv(1)));
    check("d3F_xd/dt3", law0.f_xd.deriv(3), fd(&|l| l.f_xd.deriv(2)));
    check(
        "domega_d/dt",
        law0.omega_d.deriv(1),
        fd(&|l| l.omega_d.value()),
    );
    check(
        "d2omega_d/dt2",
        law0.omega_d.deriv(2),
        fd(&|l| l.omega_d.deriv(1)),
    );
    check("dr_d/dt", law0.r_d.deriv(1), fd(&|l| l.r_d.value()));
    // and the UDE estimates, propagated along the model rather than frozen
    check(
        "dDelta_L/dt",
        law0.delta_l.deriv(1),
        fd(&|l| l.delta_l.value()),
    );
    check(
        "dDelta_C/dt",
        law0.delta_c.deriv(1),
        fd(&|l| l.delta_c.value()),
    );
    assert!(
        law0.passes <= 8,
        "jet recursion took {} passes",
        law0.passes
    );
}
