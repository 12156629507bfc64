//! The committed `modelDescription.xml` is the one the variable table generates, and its GUID
//! is the hash of its own content.

use qsls_fmu::description::{guid, model_description};
use qsls_fmu::variables::{Causality, UNITS, variables};
use sha2::{Digest, Sha256};

fn committed() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription.xml");
    std::fs::read_to_string(path).expect("modelDescription.xml at the top level")
}

#[test]
fn committed_model_description_is_current() {
    assert!(
        committed() == model_description(),
        "modelDescription.xml is stale: regenerate it with `make fmu` and commit it"
    );
}

#[test]
fn guid_is_the_hash_of_the_description_without_it() {
    let xml = committed();
    let g = guid();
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
            v.causality == Causality::Output || v.check(v.start).is_ok(),
            "{}: start out of range",
            v.name
        );
    }
    let ix = &vars.index;
    assert_eq!(vars.list[ix.thrust].name, "command.thrust");
    assert_eq!(vars.list[ix.attitude[0]].name, "quad.attitude[1]");
    assert_eq!(vars.list[ix.reference[5][2]].name, "reference.crackle[3]");
    assert_eq!(vars.list[ix.gains[7]].name, "gains.k_c");
}
