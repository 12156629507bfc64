//! The committed `modelDescription.xml` is the one the variable table generates, and its GUID
//! is the hash of its own content.

use qsls_fmi::model::FmuModel;
use qsls_fmu::model::Model;
use qsls_fmu::variables::{Causality, UNITS, variables};
use sha2::{Digest, Sha256};

fn committed() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription.xml");
    std::fs::read_to_string(path).expect("modelDescription.xml at the top level")
}

#[test]
fn committed_model_description_is_current() {
    assert!(
        committed() == Model::model_description(),
        "modelDescription.xml is stale: regenerate it with `make fmu` and commit it"
    );
}

#[test]
fn guid_is_the_hash_of_the_description_without_it() {
    let xml = committed();
    let g = Model::guid();
    assert!(xml.contains(&format!("guid=\"{g}\"")));
    let blank = xml.replacen(&format!("guid=\"{g}\""), "guid=\"\"", 1);
    let h: String = Sha256::digest(blank.as_bytes())
        .iter()
        .take(4)
        .map(|b| format!("{b:02x}"))
        .collect();
    assert!(g.starts_with(&format!("{{{h}")), "{g} vs hash {h}");
}

#[test]
fn variable_table_is_consistent() {
    let vars = variables();
    let mut names = std::collections::HashSet::new();
    for v in &vars.list {
        assert!(names.insert(v.name.clone()), "duplicate name {}", v.name);
        assert!(
            v.unit.is_empty() || UNITS.iter().any(|(u, _)| *u == v.unit),
            "{}: undeclared unit {}",
            v.name,
            v.unit
        );
        assert!(
            v.causality == Causality::Output || v.check(v.start, &vars.types).is_ok(),
            "{}: start out of range",
            v.name
        );
    }
    let ix = &vars.index;
    assert_eq!(vars.list[ix.thrust].name, "command.thrust");
    assert_eq!(vars.list[ix.attitude[0]].name, "quad.attitude[1]");
    assert_eq!(vars.list[ix.reference[5][2]].name, "reference.crackle[3]");
    assert_eq!(vars.list[vars.vr("gains.k_c").unwrap()].name, "gains.k_c");
}

/// `(name, start, min, max)` of every ScalarVariable of a modelDescription.xml.
fn declared(xml: &str) -> Vec<(String, Option<String>, Option<String>, Option<String>)> {
    let attr = |elem: &str, a: &str| {
        let key = format!(" {a}=\"");
        elem.find(&key).map(|i| {
            let rest = &elem[i + key.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
    };
    xml.split("<ScalarVariable ")
        .skip(1)
        .map(|chunk| {
            let elem = &chunk[..chunk.find("</ScalarVariable>").unwrap()];
            let head = &elem[..elem.find('>').unwrap()];
            let name = attr(&format!(" {head}"), "name").unwrap();
            let typed = &elem[elem.find('>').unwrap()..];
            (
                name,
                attr(typed, "start"),
                attr(typed, "min"),
                attr(typed, "max"),
            )
        })
        .collect()
}

#[test]
fn every_start_value_and_range_in_the_xml_is_the_rust_default_and_validation() {
    let spec = controller::LawSpec::default();
    let vars = variables();
    let xml = committed();
    let decl = declared(&xml);
    assert_eq!(decl.len(), vars.list.len());
    let mut bound_count = 0;
    for (v, (name, start, min, max)) in vars.list.iter().zip(&decl) {
        assert_eq!(&v.name, name);
        let Some(bind) = &v.bind else { continue };
        bound_count += 1;
        let rust_default = bind.read(&spec);
        let xml_start: f64 = start
            .as_ref()
            .expect("parameters have a start")
            .parse()
            .unwrap();
        assert_eq!(
            xml_start, rust_default,
            "{name}: XML start vs the Rust Default"
        );
        if v.enumeration.is_none() {
            let parse = |x: &Option<String>| x.as_ref().map(|s| s.parse::<f64>().unwrap());
            assert_eq!(
                parse(min),
                Some(v.bound.min).filter(|m| m.is_finite()),
                "{name}: min"
            );
            assert_eq!(
                parse(max),
                Some(v.bound.max).filter(|m| m.is_finite()),
                "{name}: max"
            );
        }
    }
    // model (4), gains (10), yaw, options (17: numdiff cut-off, actuator lag, velocity cut-off,
    // three rate loop gains, measurement latency, delay reserve, velocity jump, observer cut-off, derivatives,
    // cable feedforward, gain schedule, cable length, load mass, attitude prediction, velocity
    // estimate), law, geometric (5)
    assert_eq!(bound_count, 38);
}

#[test]
fn enumerations_list_every_rust_choice_in_order() {
    use controller::{
        CableLengthSource, Choice, DerivativeModel, GainSchedule, LawKind, LoadMassSource,
        TrajectoryKind,
    };
    let xml = committed();
    for (ty, names) in [
        (
            "LawKind",
            LawKind::ALL.iter().map(|c| c.name()).collect::<Vec<_>>(),
        ),
        (
            "DerivativeModel",
            DerivativeModel::ALL.iter().map(|c| c.name()).collect(),
        ),
        (
            "TrajectoryKind",
            TrajectoryKind::ALL.iter().map(|c| c.name()).collect(),
        ),
        (
            "GainSchedule",
            GainSchedule::ALL.iter().map(|c| c.name()).collect(),
        ),
        (
            "CableLengthSource",
            CableLengthSource::ALL.iter().map(|c| c.name()).collect(),
        ),
        (
            "LoadMassSource",
            LoadMassSource::ALL.iter().map(|c| c.name()).collect(),
        ),
    ] {
        let at = xml.find(&format!("<SimpleType name=\"{ty}\">")).expect(ty);
        let body = &xml[at..at + xml[at..].find("</SimpleType>").unwrap()];
        for (value, name) in names.iter().enumerate() {
            assert!(
                body.contains(&format!("<Item name=\"{name}\" value=\"{value}\"")),
                "{ty}: item {value} {name}"
            );
        }
        assert_eq!(body.matches("<Item ").count(), names.len(), "{ty}");
    }
    assert!(xml.contains(r#"<Enumeration declaredType="LawKind" start="0"/>"#));
}
