//! `package-ssp CONTROLLER_FMU PLANT_FMU OUT_SSP`: the closed loop as an SSP 1.0 package.
//!
//! - `SystemStructure.ssd` wires the two FMUs by name: every plant output to the controller
//!   input of the same name (`load.position[1]`, ..., `quad.attitude[4]`), every controller
//!   output to the plant input of the same name (`command.thrust`, `command.body_rates[1..3]`).
//! - `resources/` holds both FMUs and, for each built-in `sim-*` scenario, a parameter set per
//!   component (`<scenario>.controller.ssv`, `<scenario>.plant.ssv`, names relative to the
//!   component, as the SSD's `ParameterBinding`s use them) and one for the whole system
//!   (`<scenario>.ssv`, names prefixed `controller.` / `plant.`, as fmpy's `simulate_ssp` takes
//!   them). The SSD binds `sim-lissajous`'s.
//!
//! Only what the scenarios set differently from the FMUs' defaults goes into a parameter set;
//! a scenario that differs anywhere else is refused with the field named. Run by `make fmu`.

use controller::{Choice, LawSpec};
use qsls::scenario::{self, InitialConfig, PlantConfig, Scenario};
use std::fmt::Write as _;
use std::io::Read;
use std::path::Path;
use std::process::ExitCode;

/// A variable of a modelDescription.xml: name, causality, SSP type (`Real`, `Integer`).
struct Var {
    name: String,
    causality: String,
    ty: String,
}

fn attr(elem: &str, a: &str) -> Option<String> {
    let key = format!(" {a}=\"");
    let i = elem.find(&key)? + key.len();
    Some(elem[i..i + elem[i..].find('"')?].to_string())
}

/// The variables of the `modelDescription.xml` inside the FMU at `path`.
fn variables_of(path: &Path) -> Result<Vec<Var>, String> {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: no modelDescription.xml: {e}", path.display()))?
        .read_to_string(&mut xml)
        .map_err(|e| e.to_string())?;
    Ok(xml
        .split("<ScalarVariable ")
        .skip(1)
        .filter_map(|chunk| {
            let head = &chunk[..chunk.find('>')?];
            let body = &chunk[chunk.find('>')? + 1..chunk.find("</ScalarVariable>")?];
            let ty = ["Real", "Integer", "Enumeration"]
                .into_iter()
                .find(|t| body.trim_start().starts_with(&format!("<{t}")))?;
            Some(Var {
                name: attr(&format!(" {head}"), "name")?,
                causality: attr(&format!(" {head}"), "causality")?,
                ty: if ty == "Real" { "Real" } else { "Integer" }.into(),
            })
        })
        .collect())
}

/// A parameter value for an SSV file.
enum Value {
    Real(f64),
    Integer(i64),
}

/// The parameters of `s` for each component, by variable name; an error names the first field
/// of the scenario that the parameter sets cannot express.
fn parameters(s: &Scenario) -> Result<(Vec<(String, Value)>, Vec<(String, Value)>), String> {
    let name = &s.name;
    let refuse = |what: &str| {
        Err(format!(
            "scenario {name}: {what} differs from the FMUs' defaults, which its parameter set does not carry"
        ))
    };
    if s.controller != LawSpec::default() {
        return refuse("controller");
    }
    let defaults = PlantConfig::default();
    if s.plant.model != defaults.model
        || s.plant.airframe != defaults.airframe
        || s.plant.rate_loop != defaults.rate_loop
    {
        return refuse("plant");
    }
    if s.initial != InitialConfig::default() {
        return refuse("initial");
    }
    if s.sensing.motion_capture {
        return refuse("sensing");
    }
    let d = &s.disturbance;
    let dd = qsls::disturbance::DisturbanceConfig::default();
    if d.noise_power != dd.noise_power
        || d.sample_time_s != dd.sample_time_s
        || !d.impulses.is_empty()
        || !d.wind.is_empty()
        || d.constant_load_n != [0.0; 3]
        || d.constant_quad_n != [0.0; 3]
    {
        return refuse("disturbance (beyond brownian and seed)");
    }
    let (kind, offset, velocity, speed) = s.trajectory.parts();
    let mut c = vec![
        ("control.period".into(), Value::Real(s.control_period_s)),
        // a master's connections may carry zeros before its first transfer (fmpy's do)
        ("control.invalid_input".into(), Value::Integer(1)),
        ("trajectory.kind".into(), Value::Integer(kind.value())),
        ("trajectory.speed".into(), Value::Real(speed)),
    ];
    for k in 0..3 {
        c.push((
            format!("trajectory.offset[{}]", k + 1),
            Value::Real(offset[k]),
        ));
        c.push((
            format!("trajectory.velocity[{}]", k + 1),
            Value::Real(velocity[k]),
        ));
    }
    let p = vec![
        ("plant.kind".into(), Value::Integer(s.plant.kind.value())),
        ("plant.dt".into(), Value::Real(s.plant_dt_s)),
        (
            "disturbance.brownian".into(),
            Value::Integer(d.brownian as i64),
        ),
        ("disturbance.seed".into(), Value::Integer(d.seed as i64)),
    ];
    Ok((c, p))
}

fn ssv(set: &str, params: &[(String, Value)], prefix: &str) -> String {
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="{set}">"#
    );
    x += "  <ssv:Parameters>\n";
    for (name, v) in params {
        let value = match v {
            Value::Real(r) => format!(r#"<ssv:Real value="{r:?}"/>"#),
            Value::Integer(i) => format!(r#"<ssv:Integer value="{i}"/>"#),
        };
        let _ = writeln!(
            x,
            r#"    <ssv:Parameter name="{prefix}{name}">{value}</ssv:Parameter>"#
        );
    }
    x += "  </ssv:Parameters>\n</ssv:ParameterSet>\n";
    x
}

fn run(args: &[String]) -> Result<(), String> {
    let [controller_fmu, plant_fmu, out] = args else {
        return Err("usage: package-ssp CONTROLLER_FMU PLANT_FMU OUT_SSP".into());
    };
    let (cvars, pvars) = (
        variables_of(Path::new(controller_fmu))?,
        variables_of(Path::new(plant_fmu))?,
    );
    // connections by name: (from component, to component, variable)
    let mut connections: Vec<(&str, &str, &Var)> = Vec::new();
    for v in pvars.iter().filter(|v| v.causality == "output") {
        if cvars
            .iter()
            .any(|c| c.name == v.name && c.causality == "input")
        {
            connections.push(("plant", "controller", v));
        }
    }
    for v in cvars.iter().filter(|v| v.causality == "output") {
        if pvars
            .iter()
            .any(|p| p.name == v.name && p.causality == "input")
        {
            connections.push(("controller", "plant", v));
        }
    }
    if connections.len() != 16 + 4 {
        return Err(format!(
            "expected 20 connections by name (16 measurements, 4 commands), found {}",
            connections.len()
        ));
    }
    let connectors = |component: &str| {
        let mut x = String::new();
        for (from, to, v) in &connections {
            let kind = if *from == component {
                "output"
            } else if *to == component {
                "input"
            } else {
                continue;
            };
            let _ = writeln!(
                x,
                r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:{}/></ssd:Connector>"#,
                v.name, v.ty
            );
        }
        x
    };
    let default_set = "sim-lissajous";
    let mut ssd = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    ssd += r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="qsls-closed-loop">"#;
    ssd += "\n  <ssd:System name=\"closed-loop\" description=\"The qsls UDE controller flying the qsls plant: measurements and commands connected by name\">\n    <ssd:Elements>\n";
    for (component, file) in [
        ("controller", "QslsUdeController.fmu"),
        ("plant", "QslsPlant.fmu"),
    ] {
        let _ = writeln!(
            ssd,
            r#"      <ssd:Component name="{component}" type="application/x-fmu-sharedlibrary" source="resources/{file}">"#
        );
        ssd += "        <ssd:Connectors>\n";
        ssd += &connectors(component);
        ssd += "        </ssd:Connectors>\n";
        let _ = writeln!(
            ssd,
            "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding source=\"resources/{default_set}.{component}.ssv\"/>\n        </ssd:ParameterBindings>"
        );
        ssd += "      </ssd:Component>\n";
    }
    ssd += "    </ssd:Elements>\n    <ssd:Connections>\n";
    for (from, to, v) in &connections {
        let _ = writeln!(
            ssd,
            r#"      <ssd:Connection startElement="{from}" startConnector="{0}" endElement="{to}" endConnector="{0}"/>"#,
            v.name
        );
    }
    ssd += "    </ssd:Connections>\n  </ssd:System>\n";
    ssd += "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"60\"/>\n</ssd:SystemStructureDescription>\n";

    let mut files: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), ssd.into_bytes())];
    for (name, path) in [
        ("QslsUdeController.fmu", controller_fmu),
        ("QslsPlant.fmu", plant_fmu),
    ] {
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read {path}: {e}"))?;
        files.push((format!("resources/{name}"), bytes));
    }
    let mut sets = 0;
    for name in scenario::builtin_names()
        .into_iter()
        .filter(|n| n.starts_with("sim-"))
    {
        let s = scenario::load(name, &[]).map_err(|e| e.to_string())?;
        let (c, p) = parameters(&s)?;
        files.push((
            format!("resources/{name}.controller.ssv"),
            ssv(name, &c, "").into_bytes(),
        ));
        files.push((
            format!("resources/{name}.plant.ssv"),
            ssv(name, &p, "").into_bytes(),
        ));
        let mut all: Vec<(String, Value)> = Vec::new();
        for (n, v) in c {
            all.push((format!("controller.{n}"), v));
        }
        for (n, v) in p {
            all.push((format!("plant.{n}"), v));
        }
        files.push((
            format!("resources/{name}.ssv"),
            ssv(name, &all, "").into_bytes(),
        ));
        sets += 1;
    }
    let out = Path::new(out);
    qsls_fmi::package::write_zip(out, files)?;
    println!(
        "wrote {} ({} connections, parameter sets for {sets} scenarios)",
        out.display(),
        connections.len()
    );
    Ok(())
}

fn main() -> ExitCode {
    qsls_fmi::package::main_with(run)
}
