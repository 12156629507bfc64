//! `modelDescription.xml`, the GUID and `documentation/index.html`, all generated from the
//! variable table. The committed top-level `modelDescription.xml` is checked against this by a
//! test; regenerate it with `make fmu`.

use crate::variables::{Causality, Kind, UNITS, Variability, Variable, variables};
use sha2::{Digest, Sha256};
use std::fmt::Write;
use std::sync::OnceLock;

/// The FMU's model identifier: the binary is `binaries/linux64/QslsUdeController.so`.
pub const MODEL_IDENTIFIER: &str = "QslsUdeController";

/// Log categories: name and description. `logStatusError` messages are always passed on.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Life-cycle events: initialisation, reset, termination",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that return fmi2Discard (always logged)",
    ),
    (
        "logStatusError",
        "Calls that return fmi2Error (always logged)",
    ),
    ("logCalls", "Every FMI call with its arguments"),
];

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn fmt_num(x: f64) -> String {
    format!("{x:?}")
}

fn causality(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability(v: &Variable) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
    }
}

fn xml_with_guid(guid: &str) -> String {
    let vars = variables();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}" guid="{guid}" description="UDE-based robust controller for a quadrotor with a cable-slung load: measured load and quadrotor states in, thrust and body-rate command out" generationTool="qsls-fmu {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    x += "  <UnitDefinitions>\n";
    for (name, [kg, m, s, rad]) in UNITS {
        let mut attrs = String::new();
        for (a, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if *e != 0 {
                let _ = write!(attrs, r#" {a}="{e}""#);
            }
        }
        let _ = writeln!(x, r#"    <Unit name="{name}"><BaseUnit{attrs}/></Unit>"#);
    }
    x += "  </UnitDefinitions>\n";
    if !vars.types.is_empty() {
        x += "  <TypeDefinitions>\n";
        for t in &vars.types {
            let _ = writeln!(x, r#"    <SimpleType name="{}">"#, t.name);
            x += "      <Enumeration>\n";
            for (value, (name, desc)) in t.items.iter().enumerate() {
                let _ = writeln!(
                    x,
                    r#"        <Item name="{name}" value="{value}" description="{}"/>"#,
                    escape(desc)
                );
            }
            x += "      </Enumeration>\n    </SimpleType>\n";
        }
        x += "  </TypeDefinitions>\n";
    }
    x += "  <LogCategories>\n";
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape(desc)
        );
    }
    x += "  </LogCategories>\n";

    x += "  <DefaultExperiment startTime=\"0\" stopTime=\"60\" stepSize=\"0.001\"/>\n";
    x += "  <ModelVariables>\n";
    for (vr, v) in vars.list.iter().enumerate() {
        let initial = match v.causality {
            Causality::Parameter => r#" initial="exact""#,
            Causality::Output => r#" initial="calculated""#,
            Causality::Input => "",
        };
        let _ = writeln!(
            x,
            r#"    <!-- index {} --><ScalarVariable name="{}" valueReference="{vr}" causality="{}" variability="{}"{initial} description="{}">"#,
            vr + 1,
            escape(&v.name),
            causality(v),
            variability(v),
            escape(&v.description)
        );
        let mut attrs = String::new();
        if let Some(t) = v.enumeration {
            let _ = write!(attrs, r#" declaredType="{}""#, vars.types[t].name);
        }
        if v.kind == Kind::Real && !v.unit.is_empty() {
            let _ = write!(attrs, r#" unit="{}""#, v.unit);
        }
        if v.causality != Causality::Output {
            let start = if v.kind == Kind::Integer {
                format!("{}", v.start as i64)
            } else {
                fmt_num(v.start)
            };
            let _ = write!(attrs, r#" start="{start}""#);
        }
        // an enumeration's range is its items; a Real's or Integer's the finite ends of its bound
        if v.enumeration.is_none() {
            for (a, end) in [("min", v.bound.min), ("max", v.bound.max)] {
                if end.is_finite() {
                    let end = if v.kind == Kind::Integer {
                        format!("{}", end as i64)
                    } else {
                        fmt_num(end)
                    };
                    let _ = write!(attrs, r#" {a}="{end}""#);
                }
            }
        }
        let tag = match (v.kind, v.enumeration) {
            (_, Some(_)) => "Enumeration",
            (Kind::Real, None) => "Real",
            (Kind::Integer, None) => "Integer",
        };
        let _ = writeln!(x, "      <{tag}{attrs}/>\n    </ScalarVariable>");
    }
    x += "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
    let inputs: Vec<String> = vars
        .list
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input)
        .map(|(i, _)| (i + 1).to_string())
        .collect();
    let deps = inputs.join(" ");
    let outputs: Vec<usize> = vars
        .list
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}" dependencies="{deps}"/>"#);
    }
    x += "    </Outputs>\n    <InitialUnknowns>\n";
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}" dependencies="{deps}"/>"#);
    }
    x += "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
    x
}

/// The GUID: the first 128 bits of SHA-256 of the description written without one. Computed
/// once per process.
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(compute_guid)
}

fn compute_guid() -> String {
    let h = Sha256::digest(xml_with_guid("").as_bytes());
    let hex: String = h.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// `modelDescription.xml` (computed once per process).
pub fn model_description() -> &'static str {
    static XML: OnceLock<String> = OnceLock::new();
    XML.get_or_init(|| xml_with_guid(guid()))
}

/// `documentation/index.html`: what the FMU is and every variable.
pub fn documentation_html() -> String {
    let vars = variables();
    let mut h = String::new();
    h += "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>QslsUdeController</title>\n";
    h += "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto}td,th{border:1px solid #ccc;padding:2px 6px}table{border-collapse:collapse}</style></head><body>\n";
    h += "<h1>QslsUdeController: FMI 2.0 Co-Simulation FMU</h1>\n";
    h += "<p>The UDE-based backstepping controller of the qsls project for a quadrotor carrying a point-mass load on a cable. \
Connect the measured load and quadrotor states (positions, velocities, attitude quaternion [w, x, y, z], \
in the inertial frame with e3 pointing <b>down</b>) to the inputs; apply <code>command.thrust</code> (along -R e3) \
and <code>command.body_rates</code> (body frame) to your quadrotor's rate controller. \
<code>controller.law</code> = geometric runs the geometric baseline (Sreenath, Lee and Kumar, CDC 2013) instead, \
with its gains <code>geometric.*</code>; the other items are the UDE law's baselines.</p>\n";
    h += "<h2>Semantics</h2><ul>\
<li><code>fmi2DoStep(t, h)</code> samples the inputs set at <i>t</i> on every point of the grid startTime + k&middot;<code>control.period</code> in [t, t+h) and updates the law there; the outputs are the command of the last sample. With h = control.period this is the usual sample-and-hold controller; any h is allowed.</li>\
<li>After <code>fmi2ExitInitializationMode</code> the outputs already hold the command for the initial inputs.</li>\
<li>A control law that cannot be evaluated (e.g. a singular configuration) makes <code>fmi2DoStep</code> return fmi2Discard; <code>fmi2GetRealStatus(fmi2LastSuccessfulTime)</code> says how far it got.</li>\
<li>Non-finite inputs, parameters out of range, unknown value references and calls out of order return fmi2Error with a message in the log.</li>\
<li>FMU state can be saved, restored and serialised; <code>fmi2Reset</code> returns the instance to how it was instantiated.</li></ul>\n";
    h += "<h2>Variables</h2><table><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>\n";
    for (vr, v) in vars.list.iter().enumerate() {
        let _ = writeln!(
            h,
            "<tr><td>{vr}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&v.name),
            causality(v),
            variability(v),
            v.unit,
            if v.causality == Causality::Output {
                String::new()
            } else {
                fmt_num(v.start)
            },
            escape(&v.description)
        );
    }
    h += "</table></body></html>\n";
    h
}
