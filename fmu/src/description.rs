//! The controller FMU's `modelDescription.xml`, GUID and documentation, generated once per
//! process from its variable table (`crate::variables`) by the shared plumbing. The committed
//! top-level `modelDescription.xml` is checked against this by a test; regenerate it with
//! `make fmu`.

use crate::variables::variables;
use qsls_fmi::description::{Described, ModelInfo};
use qsls_fmi::unload::UntilUnload;

/// The FMU's model identifier: the binary is `binaries/linux64/QslsUdeController.so`.
pub const MODEL_IDENTIFIER: &str = "QslsUdeController";

/// What the description says of the controller FMU besides its variables.
pub fn info() -> &'static ModelInfo {
    static INFO: ModelInfo = ModelInfo {
        identifier: MODEL_IDENTIFIER,
        description: "UDE-based robust controller for a quadrotor with a cable-slung load: measured load and quadrotor states in, thrust and body-rate command out",
        generation_tool: concat!("qsls-fmu ", env!("CARGO_PKG_VERSION")),
        stop_time: 60.0,
        step_size: 0.001,
        html_intro: INTRO,
    };
    &INFO
}

const INTRO: &str = concat!(
    "<p>The UDE-based backstepping controller of the qsls project for a quadrotor carrying a point-mass load on a cable. \
Connect the measured load and quadrotor states (positions, velocities, attitude quaternion [w, x, y, z], \
in the inertial frame with e3 pointing <b>down</b>) to the inputs; apply <code>command.thrust</code> (along -R e3) \
and <code>command.body_rates</code> (body frame) to your quadrotor's rate controller. \
<code>controller.law</code> = geometric runs the geometric baseline (Sreenath, Lee and Kumar, CDC 2013) instead, \
with its gains <code>geometric.*</code>; the other items are the UDE law's baselines.</p>\n",
    "<h2>Semantics</h2><ul>\
<li><code>fmi2DoStep(t, h)</code> samples the inputs set at <i>t</i> on every point of the grid startTime + k&middot;<code>control.period</code> in [t, t+h) and updates the law there; the outputs are the command of the last sample. With h = control.period this is the usual sample-and-hold controller; any h is allowed.</li>\
<li>After <code>fmi2ExitInitializationMode</code> the outputs already hold the command for the initial inputs.</li>\
<li>A control law that cannot be evaluated (e.g. a singular configuration) makes <code>fmi2DoStep</code> return fmi2Discard; <code>fmi2GetRealStatus(fmi2LastSuccessfulTime)</code> says how far it got.</li>\
<li>Non-finite inputs, parameters out of range, unknown value references and calls out of order return fmi2Error with a message in the log.</li>\
<li>FMU state can be saved, restored and serialised; <code>fmi2Reset</code> returns the instance to how it was instantiated.</li></ul>\n",
);

/// The description and GUID, computed once per load of the library (see `FmuModel::described`).
pub fn described() -> &'static Described {
    static DESCRIBED: UntilUnload<Described> = UntilUnload::new();
    DESCRIBED.get_or_init(|| Described::new(info(), &variables().table))
}

/// The FMI 3.0 description and instantiation token, computed once per load of the library.
pub fn described3() -> &'static Described {
    static DESCRIBED3: UntilUnload<Described> = UntilUnload::new();
    DESCRIBED3.get_or_init(|| Described::new3(info(), &variables().table))
}
