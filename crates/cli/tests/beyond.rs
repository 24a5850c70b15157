//! The options past the paper as a user runs them: jittered particles, corrected weights,
//! sph-hu and sph-fwb, their errors, and checkpoint/resume with them.

mod common;
use common::{scratch, wbsph_output as wbsph};

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

fn run(dir: &std::path::Path, args: &[&str]) -> serde_json::Value {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.extend(["--quiet", "--out", dir.to_str().unwrap()]);
    let (ok, _, stderr) = wbsph(&all);
    assert!(ok, "{args:?}: {stderr}");
    summary(dir)
}

/// The lake at rest on jittered particles: kept with corrected weights, lost without; the
/// same seed gives the same particles, another seed others.
#[test]
fn jittered_lake_at_rest_needs_corrected_weights() {
    let dir = scratch("jitter");
    let common = [
        "lake-at-rest",
        "--jitter",
        "0.3",
        "--seed",
        "5",
        "--t-end",
        "20",
    ];
    for scheme in ["sph", "sph-hu", "sph-fwb"] {
        let mut args = common.to_vec();
        args.extend(["--scheme", scheme, "--weights", "corrected"]);
        let s = run(&dir, &args);
        assert!(s["max_abs_u"].as_f64().unwrap() < 1e-13, "{scheme}: {s}");
    }
    let s = run(&dir, &common);
    assert!(
        s["max_abs_u"].as_f64().unwrap() > 1e-3,
        "kernel weights: {s}"
    );
    let x = |args: &[&str]| {
        run(&dir, args);
        std::fs::read_to_string(dir.join("solution.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().to_owned())
            .collect::<Vec<_>>()
    };
    let short = ["lake-at-rest", "--jitter", "0.3", "--t-end", "0.1"];
    let a = x(&[&short[..], &["--seed", "5"]].concat());
    let b = x(&[&short[..], &["--seed", "5", "--precision", "mp113"]].concat());
    let c = x(&[&short[..], &["--seed", "6"]].concat());
    // The same draws at every precision (dyadic): the positions are one formula rounded to
    // each type, equal up to the f64 rounding (x ≤ 25: 2 ulp ≤ 7.2e-15).
    let value = |v: &[String]| {
        v.iter()
            .map(|x| x.parse::<f64>().unwrap())
            .collect::<Vec<_>>()
    };
    for (p, q) in value(&a).iter().zip(value(&b)) {
        assert!((p - q).abs() <= 7.2e-15, "{p} {q}");
    }
    assert_ne!(a, c);
}

#[test]
fn sph_fwb_keeps_g3_moving_steady_state() {
    let dir = scratch("fwb");
    let s = run(
        &dir,
        &[
            "g3",
            "--scheme",
            "sph-fwb",
            "--initial",
            "exact",
            "--t-end",
            "50",
        ],
    );
    assert!(s["discharge_l2"].as_f64().unwrap() < 1e-12, "{s}");
    assert_eq!(s["scheme"], "sph-fwb");
}

#[test]
fn bad_options_past_the_paper_are_errors() {
    for (args, needle) in [
        (
            vec!["g1", "--jitter", "0.5"],
            "--jitter = `0.5`: must lie in [0, 0.5)",
        ),
        (vec!["g1", "--jitter", "-0.1"], "--jitter = `-0.1`"),
        (vec!["g1", "--jitter", "nan"], "--jitter = `nan`"),
        (
            vec!["g1", "--scheme", "hr", "--weights", "corrected"],
            "--weights = `corrected`",
        ),
        (vec!["g1", "--scheme", "hu", "--jitter", "0.2"], "not to hu"),
        (vec!["g1", "--weights", "fancy"], "unknown weights `fancy`"),
        (
            vec!["g1", "--jitter", "0.2", "--volumes", "cubes"],
            "unknown volumes `cubes`",
        ),
        (vec!["g1", "--seed", "3"], "--jitter"),
        (vec!["g1", "--volumes", "random"], "add --jitter"),
        (vec!["g1", "--scheme", "sph-x"], "sph-fwb"),
    ] {
        let mut all = vec!["run"];
        all.extend(args.iter());
        let (ok, _, stderr) = wbsph(&all);
        assert!(!ok, "{args:?} succeeded");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

/// A jittered, corrected-weights sph-fwb run interrupted and resumed ends bit for bit where
/// the uninterrupted one does: the checkpoint records the particle layout and weights.
#[test]
fn resume_keeps_jitter_and_weights() {
    let full = scratch("beyond-full");
    let part = scratch("beyond-part");
    let args = [
        "g3",
        "--scheme",
        "sph-fwb",
        "--weights",
        "corrected",
        "--jitter",
        "0.25",
        "--seed",
        "9",
        "--volumes",
        "random",
        "--t-end",
        "3",
    ];
    run(&full, &args);
    let mut interrupted = vec!["run"];
    interrupted.extend(args);
    interrupted.extend([
        "--quiet",
        "--interrupt-after-steps",
        "50",
        "--out",
        part.to_str().unwrap(),
    ]);
    let (ok, _, stderr) = wbsph(&interrupted);
    assert!(!ok && part.join("checkpoint.json").exists(), "{stderr}");
    let (ok, _, stderr) = wbsph(&["resume", part.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{stderr}");
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("solution.csv")).unwrap();
    assert_eq!(read(&full), read(&part));
}
