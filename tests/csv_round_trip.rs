//! `timeseries.csv` keeps every value: each field reads back to the very `f64` the run logged
//! (the writer prints the shortest digits that round-trip).

use qsls::output::{columns_of, write_timeseries};

#[test]
fn every_csv_value_reads_back_to_the_same_f64() {
    let sets = ["duration_s=2".to_string(), "window_s=[0,2]".to_string()];
    let mut samples = qsls::scenario::load("sim-lissajous", &sets)
        .unwrap()
        .run()
        .unwrap()
        .samples;
    // values a run rarely logs: extremes of magnitude, signed zero, non-finite
    let odd = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -0.0,
        5e-324,
        1e-300,
        1.5e-7,
        1e21,
        -1.2345678901234568e17,
        f64::MAX,
    ];
    for (s, v) in samples.iter_mut().zip(odd) {
        s.tension = v;
    }
    let dir = std::env::temp_dir().join(format!("qsls-csv-round-trip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("timeseries.csv");
    write_timeseries(&path, &samples, 1).unwrap();
    let csv = std::fs::read_to_string(&path).unwrap();
    let cols = columns_of(&samples);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        cols.iter().map(|c| c.0.as_str()).collect::<Vec<_>>()
    );
    let mut rows = 0;
    for (line, sample) in lines.zip(&samples) {
        assert_eq!(line.split(',').count(), cols.len());
        for (text, (name, value)) in line.split(',').zip(&cols) {
            let (read, logged) = (text.parse::<f64>().unwrap(), value(sample));
            assert!(
                read.to_bits() == logged.to_bits() || (read.is_nan() && logged.is_nan()),
                "{name} at t = {}: logged {logged:e}, the CSV says {text}",
                sample.t
            );
        }
        rows += 1;
    }
    assert_eq!(rows, samples.len());
    std::fs::remove_dir_all(&dir).ok();
}
