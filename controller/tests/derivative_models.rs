//! docs/control-law.md §4.3: without disturbance and with exact parameters, the disturbance-aware derivative
//! model is the disturbance-free one, because the unknown parts it estimates are then zero.
//!
//! That is a statement about the continuous-time closed loop, and this test checks it there: the
//! paper's plant (Sec. III, eqs (3)-(5), written out here independently of the root package's)
//! and the law evaluated continuously, with the four UDEs as ODE states in their time-domain form
//! (`ϖ̇ = -k ϖ - k y - a`, (14)), all integrated together by RK4. A sampled controller differs
//! from this by its sampling error: the held command makes the plant leave the model between
//! samples, and the aware model's filters see that as a (true) disturbance of the sampled loop.

use controller::math::{e3, project_out, skew};
use controller::trajectory::{ConstantSpeed, Viviani};
use controller::ude::{ModelState, UdeFilters};
use controller::{DerivativeModel, Trajectory, UdeController, UdeParams};
use nalgebra::{Matrix3, Vector3};

/// Plant state `(p_L, v_L, n, ω)`, attitude `R`, and the UDE states `ϖ_L, ϖ_C, ϖ_X, ϖ_Y`.
#[derive(Clone, Copy)]
struct X {
    v: [Vector3<f64>; 8],
    r: Matrix3<f64>,
}

impl X {
    fn axpy(&self, k: &X, s: f64) -> X {
        X {
            v: std::array::from_fn(|i| self.v[i] + k.v[i] * s),
            r: self.r + k.r * s,
        }
    }
}

struct Loop<'a> {
    ctl: UdeController,
    traj: &'a dyn Trajectory,
}

impl Loop<'_> {
    fn rhs(&self, t: f64, x: &X) -> X {
        let p = &self.ctl.params;
        let (m, k) = (&p.model, &p.gains);
        let [_p_l, v_l, n, w, vl, vc, vx, vy] = x.v;
        let refp = self.traj.sample(t);
        // the disturbance-aware model's constants from their filters, c_L = k_X (v_L + ϖ_X), c_C = k_Y (S(n)ω + ϖ_Y);
        // the controller decides whether its model uses them
        let mut filters = UdeFilters::start(t, &v_l, &n.cross(&w));
        filters.c_l = (v_l + vx) * k.k_x;
        filters.c_c = (n.cross(&w) + vy) * k.k_y;
        let (c_l, f_c) = self.ctl.model_constants(&filters);
        let state = ModelState {
            e_p: x.v[0] - refp.p[0],
            e_v: v_l - refp.p[1],
            n,
            omega: w,
            varpi_l: vl,
            varpi_c: vc,
            c_l,
            f_c,
        };
        let r_axis = x.r * e3();
        let law = self.ctl.evaluate(&state, &refp, &r_axis);
        let cmd = self.ctl.command(&law, &x.r);
        let (f_xd, t_x, tau_x, f_x) = (
            law.f_xd.value(),
            law.t_x.value(),
            law.tau_x.value(),
            law.f_x.value(),
        );
        // plant, Sec. III: tension T_L, (4) the load, (3)-(4) the cable, Ṙ = R S(ω_Q)
        let thrust = cmd.thrust;
        let tension = m.m_l / (m.m_l + m.m_q)
            * (m.m_q * m.ell * w.norm_squared() - (r_axis * thrust).dot(&n));
        let v_l_dot = n * (tension / m.m_l) + e3() * m.g;
        let n_dot = w.cross(&n);
        let w_dot = n.cross(&(-r_axis * thrust / m.m_q)) / m.ell;
        // UDEs (14) and docs/control-law.md §4.3, in the paper's time-domain form
        let pi_r_fx = project_out(&r_axis, &f_x);
        let a_l = -n * n.dot(&pi_r_fx) / (m.m_l + m.m_q);
        let a_c = -n.cross(&pi_r_fx) / (m.m_q * m.ell);
        let y_c = n.cross(&w);
        let a_cable = n_dot.cross(&w) - project_out(&n, &tau_x);
        X {
            v: [
                v_l,
                v_l_dot,
                n_dot,
                w_dot,
                -vl * k.k_l - v_l * k.k_l - f_xd / m.m_l - e3() * m.g,
                -vc * k.k_c - y_c * k.k_c - a_cable,
                -vx * k.k_x - v_l * k.k_x - n * (t_x / m.m_l) - e3() * m.g - a_l,
                -vy * k.k_y - y_c * k.k_y - a_cable - n.cross(&a_c),
            ],
            r: x.r * skew(&cmd.body_rates),
        }
    }

    /// The load path sampled every `every` steps of RK4 with step `h`, from the paper's initial
    /// state (load at rest at `[0.5, 0, -1]`, cable vertical, `R = I`, every estimate zero).
    fn fly(&self, duration: f64, h: f64, every: usize) -> Vec<Vector3<f64>> {
        let (p0, v0, n0, w0) = (
            Vector3::new(0.5, 0.0, -1.0),
            Vector3::zeros(),
            -e3(),
            Vector3::zeros(),
        );
        let y_c = n0.cross(&w0);
        let mut x = X {
            v: [p0, v0, n0, w0, -v0, -y_c, -v0, -y_c],
            r: Matrix3::identity(),
        };
        let steps = (duration / h).round() as usize;
        let mut path = Vec::new();
        for i in 0..steps {
            if i % every == 0 {
                path.push(x.v[0]);
            }
            let t = i as f64 * h;
            let k1 = self.rhs(t, &x);
            let k2 = self.rhs(t + h / 2.0, &x.axpy(&k1, h / 2.0));
            let k3 = self.rhs(t + h / 2.0, &x.axpy(&k2, h / 2.0));
            let k4 = self.rhs(t + h, &x.axpy(&k3, h));
            let sum = k1.axpy(&k2, 2.0).axpy(&k3, 2.0).axpy(&k4, 1.0);
            x = x.axpy(&sum, h / 6.0);
        }
        path.push(x.v[0]);
        path
    }
}

fn controller(derivatives: DerivativeModel) -> UdeController {
    let mut p = UdeParams::default();
    p.options.derivatives = derivatives;
    UdeController::new(p)
}

#[test]
fn disturbance_aware_and_free_models_fly_the_same_continuous_loop_without_disturbance() {
    let traj = ConstantSpeed::new(Viviani, 0.5, Vector3::zeros());
    let fly = |d| {
        Loop {
            ctl: controller(d),
            traj: &traj,
        }
        .fly(60.0, 1e-3, 100)
    };
    let aware = fly(DerivativeModel::DisturbanceAware);
    let free = fly(DerivativeModel::DisturbanceFree);
    let gap = aware
        .iter()
        .zip(&free)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    let final_error = (aware.last().unwrap() - traj.sample(60.0).p[0]).norm();
    eprintln!(
        "largest gap between the two load paths over 60 s: {gap:e} m; final load error {final_error:e} m"
    );
    assert!(gap < 1e-9, "the two models' load paths differ by {gap:e} m");
    // and the loop does track (the 2 m initial error is gone)
    assert!(final_error < 1e-6, "final load error {final_error:e} m");
}
