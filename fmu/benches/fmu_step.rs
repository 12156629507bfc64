//! One control step through the C ABI, as a host pays for it: `fmi2SetReal` (16 inputs),
//! `fmi2DoStep` (one control period), `fmi2GetReal` (4 command outputs).

use criterion::{Criterion, criterion_group, criterion_main};
use qsls_fmi::host::{FmiLibrary, HostInstance};
use qsls_fmi::model::FmuModel;
use qsls_fmu::model::Model;
use qsls_fmu::variables::variables;
use std::hint::black_box;

fn library() -> FmiLibrary {
    // cargo bench does not build cdylibs: build this tree's (a no-op when up to date).
    let status = std::process::Command::new(env!("CARGO"))
        .args(["build", "--quiet", "--release", "-p", "qsls-fmu", "--lib"])
        .status()
        .unwrap();
    assert!(status.success());
    let so =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/release/libqsls_fmu.so");
    FmiLibrary::load(&so).unwrap()
}

fn do_step(c: &mut Criterion) {
    let lib = library();
    let ix = variables().index;
    let inst = HostInstance::new(&lib, "bench", Model::guid(), false).unwrap();
    let mut inputs: Vec<u32> = Vec::new();
    for g in [
        ix.load_position,
        ix.load_velocity,
        ix.quad_position,
        ix.quad_velocity,
    ] {
        inputs.extend(g.map(|v| v as u32));
    }
    inputs.extend(ix.attitude.map(|v| v as u32));
    let mut values = vec![0.0; 16];
    values[2] = -1.0; // load z
    values[8] = -1.6; // quad z
    values[12] = 1.0; // quaternion w
    let outputs = [
        ix.thrust,
        ix.body_rates[0],
        ix.body_rates[1],
        ix.body_rates[2],
    ]
    .map(|v| v as u32);
    assert_eq!(inst.initialize(0.0, &[], &[]), 0);
    let (mut t, h): (f64, f64) = (0.0, 1e-3);
    let mut out = [0.0; 4];
    c.bench_function("fmi2_set_dostep_get", |b| {
        b.iter(|| {
            values[0] = 0.5 * (t * 0.3).sin(); // keep the inputs moving
            inst.set_real(&inputs, &values);
            assert_eq!(inst.do_step(t, h), 0);
            t += h;
            inst.get_real(&outputs, &mut out);
            black_box(out)
        })
    });
}

criterion_group!(benches, do_step);
criterion_main!(benches);
