//! `modelDescription.xml`, the GUID and `documentation/index.html` of a model, all generated
//! from its variable table and its [`ModelInfo`].

use crate::variables::{Causality, EnumType, Kind, UNITS, Variability, Variable, Variables};
use sha2::{Digest, Sha256};
use std::fmt::Write;

/// What `modelDescription.xml` says of a model besides its variables.
#[derive(Clone, Debug)]
pub struct ModelInfo {
    /// The model identifier: the binary is `binaries/<platform>/<identifier>.so`.
    pub identifier: &'static str,
    /// One line: what the FMU is.
    pub description: &'static str,
    /// `generationTool`, e.g. `qsls-fmu 0.1.0`.
    pub generation_tool: &'static str,
    /// `DefaultExperiment`: stop time and step size [s].
    pub stop_time: f64,
    pub step_size: f64,
    /// The documentation page's introduction and semantics (HTML).
    pub html_intro: &'static str,
}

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

fn causality<B>(v: &Variable<B>) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability<B>(v: &Variable<B>) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
    }
}

/// `<UnitDefinitions>`, the same in both standards.
fn unit_definitions(x: &mut String) {
    *x += "  <UnitDefinitions>\n";
    for (name, [kg, m, s, rad]) in UNITS {
        let mut attrs = String::new();
        for (a, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if *e != 0 {
                let _ = write!(attrs, r#" {a}="{e}""#);
            }
        }
        let _ = writeln!(x, r#"    <Unit name="{name}"><BaseUnit{attrs}/></Unit>"#);
    }
    *x += "  </UnitDefinitions>\n";
}

/// The `<Item>`s of an enumeration type, each on its own line after `indent` (FMI 2 and 3 write
/// them alike; the value is the item's position).
fn enumeration_items(x: &mut String, t: &EnumType, indent: &str) {
    for (value, (name, desc)) in t.items.iter().enumerate() {
        let _ = writeln!(
            x,
            r#"{indent}<Item name="{name}" value="{value}" description="{}"/>"#,
            escape(desc)
        );
    }
}

/// `<LogCategories>`, their descriptions naming the statuses of `prefix` (`fmi2`, `fmi3`).
fn log_categories(x: &mut String, prefix: &str) {
    *x += "  <LogCategories>\n";
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape(&desc.replace("fmi2", prefix))
        );
    }
    *x += "  </LogCategories>\n";
}

/// A variable's `min` and `max` (the finite ends of its bound; an enumeration's range is its
/// items), the same in both standards.
fn range_attrs<B>(attrs: &mut String, v: &Variable<B>) {
    if v.enumeration.is_some() {
        return;
    }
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

/// `modelDescription.xml` of `info` and `vars` with `guid`.
pub fn xml_with_guid<B>(info: &ModelInfo, vars: &Variables<B>, guid: &str) -> String {
    let id = info.identifier;
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape(info.description),
        escape(info.generation_tool)
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    unit_definitions(&mut x);
    if !vars.types.is_empty() {
        x += "  <TypeDefinitions>\n";
        for t in &vars.types {
            let _ = writeln!(x, r#"    <SimpleType name="{}">"#, t.name);
            x += "      <Enumeration>\n";
            enumeration_items(&mut x, t, "        ");
            x += "      </Enumeration>\n    </SimpleType>\n";
        }
        x += "  </TypeDefinitions>\n";
    }
    log_categories(&mut x, "fmi2");

    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="{}" stepSize="{}"/>"#,
        info.stop_time, info.step_size
    );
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
        range_attrs(&mut attrs, v);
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

/// One FMI 3.0 variable of a table: a scalar, or an array of the table's consecutive Float64
/// elements `name[1]` .. `name[n]` (same causality, variability, unit and range), whose value
/// reference is its first element's.
#[derive(Clone, Debug, PartialEq)]
pub struct Var3 {
    /// Its name: the elements' without `[i]`, or the scalar's.
    pub name: String,
    /// The table index of its first element, and how many it has (1 for a scalar).
    pub first: usize,
    pub len: usize,
    /// Whether it is an array (`<Dimension>`), even of one element.
    pub array: bool,
}

/// `name[i]` as (`name`, `i`).
fn element(name: &str) -> Option<(&str, usize)> {
    let open = name.rfind('[')?;
    let i: usize = name.strip_suffix(']')?[open + 1..].parse().ok()?;
    Some((&name[..open], i))
}

/// The table's variables as FMI 3.0 variables: runs `name[1]`, `name[2]`, ... of Float64
/// elements alike in all but their value become arrays.
pub fn layout3<B>(vars: &Variables<B>) -> Vec<Var3> {
    let list = &vars.list;
    let mut out = Vec::new();
    let mut i = 0;
    while i < list.len() {
        let v = &list[i];
        let mut len = 1;
        if let (Some((base, 1)), Kind::Real, None) = (element(&v.name), v.kind, v.enumeration) {
            while let Some(w) = list.get(i + len) {
                let alike = element(&w.name) == Some((base, len + 1))
                    && w.kind == Kind::Real
                    && w.enumeration.is_none()
                    && w.causality == v.causality
                    && w.variability == v.variability
                    && w.unit == v.unit
                    && w.bound.min.to_bits() == v.bound.min.to_bits()
                    && w.bound.max.to_bits() == v.bound.max.to_bits();
                if !alike {
                    break;
                }
                len += 1;
            }
            out.push(Var3 {
                name: base.to_string(),
                first: i,
                len,
                array: true,
            });
        } else {
            out.push(Var3 {
                name: v.name.clone(),
                first: i,
                len: 1,
                array: false,
            });
        }
        i += len;
    }
    out
}

/// An array's description: its first element's without the element's ", component 1".
fn array_description(d: &str) -> &str {
    d.strip_suffix(", component 1").unwrap_or(d)
}

/// The FMI 3.0 `modelDescription.xml` of `info` and `vars` with the instantiation token
/// `token`: the same variables, vectors as arrays ([`layout3`]) under their first element's
/// value reference, enumerations as `<Enumeration>` variables (accessed as Int64), plus the
/// independent variable `time` after them.
pub fn xml3_with_token<B>(info: &ModelInfo, vars: &Variables<B>, token: &str) -> String {
    let id = info.identifier;
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{token}" description="{}" generationTool="{}" variableNamingConvention="structured">"#,
        escape(info.description),
        escape(info.generation_tool)
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#
    );
    unit_definitions(&mut x);
    if !vars.types.is_empty() {
        x += "  <TypeDefinitions>\n";
        for t in &vars.types {
            let _ = writeln!(x, r#"    <EnumerationType name="{}">"#, t.name);
            enumeration_items(&mut x, t, "      ");
            x += "    </EnumerationType>\n";
        }
        x += "  </TypeDefinitions>\n";
    }
    log_categories(&mut x, "fmi3");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="{}" stepSize="{}"/>"#,
        info.stop_time, info.step_size
    );
    x += "  <ModelVariables>\n";
    let layout = layout3(vars);
    for var in &layout {
        let (vr, v) = (var.first, &vars.list[var.first]);
        let elements = &vars.list[var.first..var.first + var.len];
        let tag = match (v.kind, v.enumeration) {
            (_, Some(_)) => "Enumeration",
            (Kind::Real, None) => "Float64",
            (Kind::Integer, None) => "Int32",
        };
        let description = if var.array {
            array_description(&v.description)
        } else {
            &v.description
        };
        let mut attrs = format!(
            r#" name="{}" valueReference="{vr}" causality="{}" variability="{}""#,
            escape(&var.name),
            causality(v),
            variability(v)
        );
        if let Some(t) = v.enumeration {
            let _ = write!(attrs, r#" declaredType="{}""#, vars.types[t].name);
        }
        if v.kind == Kind::Real && !v.unit.is_empty() {
            let _ = write!(attrs, r#" unit="{}""#, v.unit);
        }
        range_attrs(&mut attrs, v);
        match v.causality {
            Causality::Output => attrs += r#" initial="calculated""#,
            _ => {
                let start: Vec<String> = elements
                    .iter()
                    .map(|e| {
                        if e.kind == Kind::Integer {
                            format!("{}", e.start as i64)
                        } else {
                            fmt_num(e.start)
                        }
                    })
                    .collect();
                if v.causality == Causality::Parameter {
                    attrs += r#" initial="exact""#;
                }
                let _ = write!(attrs, r#" start="{}""#, start.join(" "));
            }
        }
        let _ = write!(attrs, r#" description="{}""#, escape(description));
        if var.array {
            let _ = writeln!(
                x,
                "    <{tag}{attrs}>\n      <Dimension start=\"{}\"/>\n    </{tag}>",
                var.len
            );
        } else {
            let _ = writeln!(x, "    <{tag}{attrs}/>");
        }
    }
    let _ = writeln!(
        x,
        r#"    <Float64 name="time" valueReference="{}" causality="independent" variability="continuous" unit="s" description="Simulation time"/>"#,
        vars.list.len()
    );
    x += "  </ModelVariables>\n  <ModelStructure>\n";
    let is = |var: &Var3, c: Causality| vars.list[var.first].causality == c;
    let inputs: Vec<String> = layout
        .iter()
        .filter(|v| is(v, Causality::Input))
        .map(|v| v.first.to_string())
        .collect();
    let deps = if inputs.is_empty() {
        String::new()
    } else {
        format!(r#" dependencies="{}""#, inputs.join(" "))
    };
    let outputs: Vec<usize> = layout
        .iter()
        .filter(|v| is(v, Causality::Output))
        .map(|v| v.first)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, r#"    <Output valueReference="{i}"{deps}/>"#);
    }
    for i in &outputs {
        let _ = writeln!(x, r#"    <InitialUnknown valueReference="{i}"{deps}/>"#);
    }
    x += "  </ModelStructure>\n</fmiModelDescription>\n";
    x
}

/// A model's GUID and its `modelDescription.xml` with that GUID, computed together (an FMU
/// crate keeps one in a static: once per process).
pub struct Described {
    pub guid: String,
    pub xml: String,
    /// FMI 3.0 only: by value reference, the first element and length of the variable it names
    /// (None for an array's later elements, which have no value reference of their own).
    pub by_vr3: Vec<Option<(usize, usize)>>,
}

impl Described {
    pub fn new<B>(info: &ModelInfo, vars: &Variables<B>) -> Self {
        let guid = guid_of(info, vars);
        let xml = xml_with_guid(info, vars, &guid);
        Described {
            guid,
            xml,
            by_vr3: Vec::new(),
        }
    }

    /// The FMI 3.0 description and its instantiation token (`guid`): the first 128 bits of
    /// SHA-256 of the 3.0 description written without one, so it differs from the FMI 2 GUID.
    pub fn new3<B>(info: &ModelInfo, vars: &Variables<B>) -> Self {
        let h = Sha256::digest(xml3_with_token(info, vars, "").as_bytes());
        let guid = braced(&h);
        let xml = xml3_with_token(info, vars, &guid);
        let mut by_vr3 = vec![None; vars.list.len()];
        for v in layout3(vars) {
            by_vr3[v.first] = Some((v.first, v.len));
        }
        Described { guid, xml, by_vr3 }
    }
}

fn braced(h: &[u8]) -> String {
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

/// The GUID: the first 128 bits of SHA-256 of the description written without one.
pub fn guid_of<B>(info: &ModelInfo, vars: &Variables<B>) -> String {
    let h = Sha256::digest(xml_with_guid(info, vars, "").as_bytes());
    braced(&h)
}

/// `documentation/index.html`: what the FMU is and every variable.
pub fn documentation_html<B>(info: &ModelInfo, vars: &Variables<B>) -> String {
    let id = info.identifier;
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>"
    );
    h += "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto}td,th{border:1px solid #ccc;padding:2px 6px}table{border-collapse:collapse}</style></head><body>\n";
    let _ = writeln!(h, "<h1>{id}: FMI 2.0 Co-Simulation FMU</h1>");
    h += info.html_intro;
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
