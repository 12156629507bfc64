//! The plant FMU's `modelDescription.xml`, GUID and documentation, generated once per process
//! from its variable table by the shared plumbing.

use crate::variables::variables;
use qsls_fmi::description::{Described, ModelInfo};
use qsls_fmi::unload::UntilUnload;

/// The FMU's model identifier: the binary is `binaries/linux64/QslsPlant.so`.
pub const MODEL_IDENTIFIER: &str = "QslsPlant";

/// The MuJoCo library the `mujoco` kind loads, carried in `binaries/linux64/` beside the plant.
pub const MUJOCO_LIBRARY: &str = "libmujoco.so.3.17.0";

/// What the description says of the plant FMU besides its variables.
pub fn info() -> &'static ModelInfo {
    static INFO: ModelInfo = ModelInfo {
        identifier: MODEL_IDENTIFIER,
        description: "A quadrotor with a cable-slung load: the paper's analytic model, a rigid-body model with rotors and a slack-capable cable, or the same in MuJoCo 3.17 (carried inside). Thrust and body-rate command in, measured state out",
        generation_tool: concat!("qsls-plant-fmu ", env!("CARGO_PKG_VERSION")),
        stop_time: 60.0,
        step_size: 0.001,
        html_intro: INTRO,
    };
    &INFO
}

const INTRO: &str = concat!(
    "<p>The plants of the qsls project as one FMU, chosen by <code>plant.kind</code>: ",
    "<code>analytic</code> (the paper's model, Sec. III, eqs 3-5), <code>rigid</code> (a rigid quadrotor ",
    "with four rotors, motor lag, a body-rate loop and a cable that can go slack) and <code>mujoco</code> ",
    "(the same vehicle in MuJoCo 3.17, whose library the FMU carries in binaries/linux64). ",
    "The inputs have the names of the controller FMU's outputs and the outputs the names of its inputs, ",
    "so the two connect by name. Frame: the inertial frame with e3 pointing <b>down</b>.</p>\n",
    "<h2>Semantics</h2><ul>",
    "<li><code>fmi2DoStep(t, h)</code> takes one physics step at every point of the grid startTime + k&middot;",
    "<code>plant.dt</code> in [t, t+h), the inputs held at their values set at <i>t</i>, and the Sec. VI ",
    "Brownian disturbance (if on) plus the <code>external.*</code> forces applied; the outputs are the state at the ",
    "end. With h a multiple of plant.dt the plant reaches t + h exactly.</li>",
    "<li>After <code>fmi2ExitInitializationMode</code> the outputs hold the initial state.</li>",
    "<li>A slack cable is reported (<code>cable.slack</code> = 1, <code>cable.tension</code> = 0), not an error.</li>",
    "<li>Non-finite inputs, parameters out of range, unknown value references and calls out of order return ",
    "fmi2Error with a message in the log; a plant state that is no longer finite makes fmi2DoStep return fmi2Discard.</li>",
    "<li>FMU state can be saved, restored and serialised; <code>fmi2Reset</code> returns the instance to how it was instantiated.</li></ul>\n",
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
