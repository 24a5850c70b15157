//! Case files: every example under data/cases/ checks and runs; a case file reproduces the
//! built-in case bit for bit; malformed files and tables are errors naming the file, the
//! line or key, and the value, never panics.

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::path::{Path, PathBuf};
use wbsph_cli::case_file::{read_case_file, read_table};

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/cases")
}

mod common;
use common::{scratch, wbsph};

#[test]
fn every_example_checks_and_runs() {
    let mut count = 0;
    for entry in std::fs::read_dir(cases_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            count += 1;
            let p = path.to_str().unwrap();
            let (ok, err) = wbsph(&["check", p]);
            assert!(ok, "{p}: {err}");
            let out = scratch(path.file_stem().unwrap().to_str().unwrap());
            let (ok, err) = wbsph(&["run", p, "--t-end", "0.5", "--out", out.to_str().unwrap()]);
            assert!(ok, "{p}: {err}");
            assert!(out.join("solution.csv").exists());
        }
    }
    assert!(count >= 6, "the paper's four cases and the table examples");
}

/// data/cases/g3.toml writes its numbers as decimals (0.2, 0.05, 4.42, 9.81 by default),
/// the built-in case builds them as ratios: both are correctly rounded, so the runs agree
/// byte for byte, in f64 and at 113 bits.
#[test]
fn case_file_reproduces_the_built_in_case() {
    for precision in ["f64", "mp113"] {
        let a = scratch(&format!("file-{precision}"));
        let b = scratch(&format!("builtin-{precision}"));
        let g3 = cases_dir().join("g3.toml");
        let common = [
            "--t-end",
            "3",
            "--particles",
            "60",
            "--precision",
            precision,
        ];
        let (ok, err) = wbsph(
            &[
                &["run", g3.to_str().unwrap(), "--out", a.to_str().unwrap()][..],
                &common,
            ]
            .concat(),
        );
        assert!(ok, "{err}");
        let (ok, err) =
            wbsph(&[&["run", "g3", "--out", b.to_str().unwrap()][..], &common].concat());
        assert!(ok, "{err}");
        let (fa, fb) = (
            std::fs::read(a.join("solution.csv")).unwrap(),
            std::fs::read(b.join("solution.csv")).unwrap(),
        );
        assert!(fa == fb, "{precision}: solutions differ");
    }
}

const VALID: &str = r#"
name = "t"
t_end = 1
[domain]
a = 0
b = 1
[particles]
count = 20
[topography]
profile = "flat"
level = 0
[initial]
kind = "constant"
h = 1
u = 0
[boundary]
left = { kind = "wall" }
right = { kind = "wall" }
"#;

/// Writes `text` as a case file (and `tables`) in a fresh directory and reads it.
fn read(name: &str, text: &str, tables: &[(&str, &str)]) -> Result<(), String> {
    let dir = scratch(name);
    for (file, content) in tables {
        std::fs::write(dir.join(file), content).unwrap();
    }
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    read_case_file(&path).map(|_| ()).map_err(|e| e.to_string())
}

/// Each malformed file is rejected with a message naming what and where.
#[test]
fn malformed_case_files_are_clear_errors() {
    assert_eq!(read("valid", VALID, &[]), Ok(()));
    let cases: &[(&str, String, &[&str])] = &[
        (
            "unknown-key",
            VALID.replace("t_end = 1", "t_end = 1\ncfll = 0.5"),
            &["cfll", "line 4"],
        ),
        (
            "unknown-nested",
            VALID.replace("count = 20", "count = 20\nspacing = 2"),
            &["spacing"],
        ),
        ("bad-toml", VALID.replace("[domain]", "[domain"), &["line"]),
        (
            "bad-number",
            VALID.replace("b = 1", "b = \"one\""),
            &["`one`", "key `b`"],
        ),
        (
            "both-particles",
            VALID.replace("count = 20", "count = 20\nfile = \"p.csv\""),
            &["exactly one"],
        ),
        (
            "few-particles",
            VALID.replace("count = 20", "count = 1"),
            &["count", "at least 2"],
        ),
        (
            "unknown-profile",
            VALID.replace("\"flat\"", "\"hill\""),
            &["hill", "line"],
        ),
        (
            "missing-param",
            VALID.replace("level = 0\n", ""),
            &["level"],
        ),
        (
            "foreign-param",
            VALID.replace("level = 0", "level = 0\namplitude = 3"),
            &["amplitude", "not a parameter"],
        ),
        (
            "bad-boundary",
            VALID.replace("{ kind = \"wall\" }\nright", "{ kind = \"door\" }\nright"),
            &["door"],
        ),
        (
            "periodic-one-side",
            VALID.replace(
                "left = { kind = \"wall\" }",
                "left = { kind = \"periodic\" }",
            ),
            &["periodic"],
        ),
        (
            "missing-table",
            VALID.replace(
                "profile = \"flat\"\nlevel = 0",
                "profile = \"table\"\nfile = \"nowhere.csv\"",
            ),
            &["nowhere.csv", "cannot read"],
        ),
        (
            "bad-series",
            format!("{VALID}\n[output]\nseries_every = 0\n"),
            &["series_every"],
        ),
    ];
    for (name, text, needles) in cases {
        let err = read(name, text, &[]).expect_err(name);
        for needle in *needles {
            assert!(err.contains(needle), "{name}: `{needle}` not in: {err}");
        }
        assert!(
            err.contains("case.toml"),
            "{name}: the file is named: {err}"
        );
    }
}

#[test]
fn malformed_tables_are_clear_errors() {
    let with_bottom = VALID.replace(
        "profile = \"flat\"\nlevel = 0",
        "profile = \"table\"\nfile = \"z.csv\"",
    );
    let cases: &[(&str, &str, &[&str])] = &[
        ("header", "x,depth\n0,1\n1,1\n", &["header", "x,z"]),
        (
            "not-a-number",
            "x,z\n0,0\n0.5,abc\n1,0\n",
            &["line 3", "`z`", "abc"],
        ),
        ("short-row", "x,z\n0,0\n0.5\n1,0\n", &["line 3"]),
        ("one-row", "x,z\n0,0\n", &["at least 2"]),
        ("infinite", "x,z\n0,0\n1,inf\n", &["inf"]),
    ];
    for (name, table, needles) in cases {
        let err = read(name, &with_bottom, &[("z.csv", table)]).expect_err(name);
        for needle in *needles {
            assert!(err.contains(needle), "{name}: `{needle}` not in: {err}");
        }
        assert!(err.contains("z.csv"), "{name}: {err}");
    }
    // Errors found when the case is built at the run's precision, through `wbsph check`.
    let build_cases: &[(&str, &str, &[&str])] = &[
        (
            "unsorted",
            "x,z\n0,0\n0.6,0\n0.4,0\n1,0\n",
            &["z.csv", "line 4", "does not increase"],
        ),
        (
            "short-cover",
            "x,z\n0,0\n0.5,0\n",
            &["z.csv", "covers [0, 0.5]", "particle 10"],
        ),
    ];
    for (name, table, needles) in build_cases {
        let dir = scratch(name);
        std::fs::write(dir.join("z.csv"), table).unwrap();
        std::fs::write(dir.join("case.toml"), &with_bottom).unwrap();
        let (ok, err) = wbsph(&["check", dir.join("case.toml").to_str().unwrap()]);
        assert!(!ok, "{name}");
        for needle in *needles {
            assert!(err.contains(needle), "{name}: `{needle}` not in: {err}");
        }
    }
    // Particles from a table: a negative volume and duplicated positions.
    let with_particles = VALID.replace("count = 20", "file = \"p.csv\"");
    for (name, table, needle) in [
        (
            "negative-volume",
            "x,volume\n0.2,0.5\n0.7,-0.5\n",
            "volume[1] = -0.5",
        ),
        (
            "duplicate",
            "x,volume\n0.5,0.5\n0.5,0.5\n",
            "increase strictly",
        ),
    ] {
        let dir = scratch(name);
        std::fs::write(dir.join("p.csv"), table).unwrap();
        std::fs::write(dir.join("case.toml"), &with_particles).unwrap();
        let (ok, err) = wbsph(&["check", dir.join("case.toml").to_str().unwrap()]);
        assert!(
            !ok && err.contains(needle) && err.contains("p.csv"),
            "{name}: {err}"
        );
    }
}

#[test]
fn invalid_values_in_a_case_file_are_errors() {
    let dir = scratch("values");
    for (name, text, needle) in [
        (
            "cfl",
            VALID.replace("t_end = 1", "t_end = 1\ncfl = 1.5"),
            "--cfl = `1.5`",
        ),
        (
            "t_end",
            VALID.replace("t_end = 1", "t_end = -2"),
            "--t-end = `-2`",
        ),
        (
            "precision",
            VALID.replace("t_end = 1", "t_end = 1\nprecision = \"mp8\""),
            "24..=4096",
        ),
        ("depth", VALID.replace("h = 1", "h = -1"), "h[0] = -1"),
        (
            "surface",
            VALID.replace("level = 0", "level = -3"),
            "H = h + z",
        ),
    ] {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, &text).unwrap();
        let (ok, err) = wbsph(&["check", path.to_str().unwrap()]);
        assert!(!ok && err.contains(needle), "{name}: {err}");
    }
    let (ok, err) = wbsph(&["check", "/no/such/case.toml"]);
    assert!(
        !ok && err.contains("/no/such/case.toml") && err.contains("cannot read"),
        "{err}"
    );
}

/// Random damage to a valid file or table: always an error or a valid case, never a panic.
#[test]
fn readers_never_panic_on_garbage() {
    let config = Config::with_cases(256);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let dir = scratch("garbage");
    let case_path = dir.join("case.toml");
    let table_path = dir.join("t.csv");
    runner
        .run(
            &(
                0usize..VALID.len(),
                0usize..8,
                any::<String>(),
                any::<Vec<u8>>(),
            ),
            |(at, cut, insert, bytes)| {
                let mut text = VALID.to_owned();
                let at = (0..=at)
                    .rev()
                    .find(|i| text.is_char_boundary(*i))
                    .unwrap_or(0);
                let end = (at + cut).min(text.len());
                let end = (end..=text.len())
                    .find(|i| text.is_char_boundary(*i))
                    .unwrap();
                text.replace_range(at..end, &insert);
                std::fs::write(&case_path, &text).unwrap();
                let _ = read_case_file(&case_path);
                std::fs::write(&table_path, &bytes).unwrap();
                let _ = read_table(&table_path, &["x", "z"]);
                Ok(())
            },
        )
        .unwrap();
}

/// A 113-bit run sees a table's numbers exactly as written: z = 0.1 at a table node is 0.1
/// correctly rounded to 113 bits, not the double nearest 0.1 widened.
#[test]
fn tables_are_read_at_the_run_precision() {
    let dir = scratch("exact-decimals");
    std::fs::write(
        dir.join("p.csv"),
        "x,volume\n0.125,0.25\n0.375,0.25\n0.625,0.25\n0.875,0.25\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("z.csv"),
        "x,z\n0,0.1\n0.125,0.1\n0.875,0.3\n1,0.3\n",
    )
    .unwrap();
    let case = VALID.replace("count = 20", "file = \"p.csv\"").replace(
        "profile = \"flat\"\nlevel = 0",
        "profile = \"table\"\nfile = \"z.csv\"",
    );
    std::fs::write(dir.join("case.toml"), case).unwrap();
    let out = dir.join("out");
    let (ok, err) = wbsph(&[
        "run",
        dir.join("case.toml").to_str().unwrap(),
        "--precision",
        "mp113",
        "--t-end",
        "0.01",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let csv = std::fs::read_to_string(out.join("solution.csv")).unwrap();
    let z = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .to_owned();
    use wbsph::real::{Quad, Real};
    let z = Quad::parse_decimal(&z).unwrap();
    assert_eq!(z, Quad::from_ratio(1, 10), "0.1 rounded once, at 113 bits");
    assert_ne!(z, Quad::from_f64_rounded(0.1), "not the widened double");
}

/// The dry-land case files reproduce their built-in cases byte for byte (the same numbers,
/// written as decimals), with sph-hr in f64 and at 113 bits and with sph-hr2 and SSP-RK2;
/// Thacker's file starts from its plane
/// written in decimals, the built-in from the formula, so they agree to round-off only and
/// are left to `every_example_checks_and_runs`.
#[test]
fn dry_land_case_files_reproduce_the_built_in_cases() {
    for (file, case) in [
        ("ritter.toml", "ritter"),
        ("stoker.toml", "stoker"),
        ("lake-emerged.toml", "lake-emerged"),
    ] {
        for (precision, scheme) in [
            ("f64", &["sph-hr"][..]),
            ("mp113", &["sph-hr"][..]),
            ("f64", &["sph-hr2", "--integrator", "ssp-rk2"][..]),
        ] {
            let tag = format!("{case}-{precision}-{}", scheme[0]);
            let a = scratch(&format!("dry-file-{tag}"));
            let b = scratch(&format!("dry-builtin-{tag}"));
            let path = cases_dir().join(file);
            let common = [
                &["--t-end", "0.3", "--precision", precision, "--scheme"][..],
                scheme,
            ]
            .concat();
            let (ok, err) = wbsph(
                &[
                    &["run", path.to_str().unwrap(), "--out", a.to_str().unwrap()][..],
                    &common,
                ]
                .concat(),
            );
            assert!(ok, "{err}");
            let (ok, err) =
                wbsph(&[&["run", case, "--out", b.to_str().unwrap()][..], &common].concat());
            assert!(ok, "{err}");
            let (fa, fb) = (
                std::fs::read(a.join("solution.csv")).unwrap(),
                std::fs::read(b.join("solution.csv")).unwrap(),
            );
            assert!(fa == fb, "{tag}: solutions differ");
        }
    }
}

/// A dry particle given to a scheme that cannot take it is an error naming the ones that
/// can; the same file runs with them.
#[test]
fn dry_case_file_refused_by_the_paper_scheme() {
    let path = cases_dir().join("ritter.toml");
    let out = scratch("dry-refused");
    let (ok, err) = wbsph(&[
        "run",
        path.to_str().unwrap(),
        "--scheme",
        "sph",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        err.contains("cannot take dry particles") && err.contains("sph-hr or sph-hr2"),
        "{err}"
    );
}

/// data/cases/lake-at-rest-2d.toml is the built-in planar case with the same options, bit
/// for bit; planar files with an unknown key, an unknown case or a bad value are errors
/// naming the file and the key.
#[test]
fn planar_case_files_reproduce_the_built_in_case() {
    let file = cases_dir().join("lake-at-rest-2d.toml");
    let from_file = scratch("planar-file");
    let built_in = scratch("planar-built-in");
    let (ok, err) = wbsph(&[
        "run",
        file.to_str().unwrap(),
        "--t-end",
        "0.5",
        "--out",
        from_file.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (ok, err) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--particles",
        "48x48",
        "--jitter",
        "0.3",
        "--seed",
        "7",
        "--weights",
        "corrected",
        "--t-end",
        "0.5",
        "--out",
        built_in.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let a = std::fs::read(from_file.join("solution.csv")).unwrap();
    let b = std::fs::read(built_in.join("solution.csv")).unwrap();
    assert!(a == b, "the case file differs from the built-in case");
    let dir = scratch("planar-bad");
    std::fs::create_dir_all(&dir).unwrap();
    for (text, needle) in [
        (
            "dimension = 2\ncase = \"lake-at-rest-2d\"\ncolour = 1\n",
            "colour",
        ),
        ("dimension = 2\ncase = \"pond\"\n", "case = `pond`"),
        (
            "dimension = 2\ncase = \"lake-at-rest-2d\"\n[particles]\ncounts = [1, 5]\n",
            "counts = [1, 5]",
        ),
        (
            "dimension = 2\ncase = \"lake-at-rest-2d\"\nweights = \"heavy\"\n",
            "weights = `heavy`",
        ),
        (
            "dimension = 3\ncase = \"lake-at-rest-2d\"\n",
            "dimension = 3",
        ),
        (
            "dimension = 2\ncase = \"lake-at-rest-2d\"\nscheme = \"hr\"\n",
            "planar cases run sph-hu",
        ),
        (
            "dimension = 2\ncase = \"lake-at-rest-2d\"\nscheme = \"sph-x\"\n",
            "scheme = `sph-x`",
        ),
    ] {
        let path = dir.join("bad.toml");
        std::fs::write(&path, text).unwrap();
        let (ok, err) = wbsph(&["check", path.to_str().unwrap()]);
        assert!(!ok && err.contains(needle), "{text}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // The file's scheme is the run's.
    let path = dir.join("sph.toml");
    let text = "dimension = 2\ncase = \"lake-at-rest-2d\"\nscheme = \"sph\"\nt_end = 0.2\n[particles]\ncounts = [8, 8]\n";
    std::fs::write(&path, text).unwrap();
    let out = scratch("planar-sph-file");
    let (ok, err) = wbsph(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["scheme"], "sph");
}

/// Runs the case file `file` (line or plane) with the options `extra` into a scratch directory
/// `name`; returns the directory and its summary.
fn run_case_file(file: &Path, extra: &[&str], name: &str) -> (PathBuf, serde_json::Value) {
    let out = scratch(name);
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let (ok, err) = wbsph(&args);
    assert!(ok, "{err}");
    let summary = serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap());
    (out, summary.unwrap())
}

/// Runs `wbsph ARGS` whole into a scratch directory `name`-full, then interrupted after
/// `steps` steps with checkpoints every `every` s into `name`-part and resumed there, and
/// asserts that the resumed run wrote each of `files` byte for byte as the whole run did.
/// Returns the whole run's directory.
fn assert_resumed_run_is_whole(
    args: &[&str],
    every: &str,
    steps: &str,
    files: &[&str],
    name: &str,
) -> PathBuf {
    let run = |dir: &Path, extra: &[&str]| {
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--out", dir.to_str().unwrap()]);
        all.extend(extra);
        wbsph(&all)
    };
    let (full, part) = (
        scratch(&format!("{name}-full")),
        scratch(&format!("{name}-part")),
    );
    let (ok, err) = run(&full, &[]);
    assert!(ok, "{err}");
    let (ok, err) = run(
        &part,
        &[
            "--checkpoint-every",
            every,
            "--interrupt-after-steps",
            steps,
        ],
    );
    assert!(!ok && err.contains("checkpoint"), "{err}");
    let (ok, err) = wbsph(&["resume", part.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    for file in files {
        assert!(
            std::fs::read(full.join(file)).unwrap() == std::fs::read(part.join(file)).unwrap(),
            "{name}: the resumed run's {file} differs"
        );
    }
    full
}

/// The particles of `out`'s solution.csv at rest under `level`: (dry, wet), asserting that
/// those with Z ≥ level are dry bit for bit (h written `0`) and the others wet.
fn dry_and_wet(out: &Path, level: f64) -> (usize, usize) {
    let text = std::fs::read_to_string(out.join("solution.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let (z, h) = (column("z"), column("h"));
    let (mut dry, mut wet) = (0, 0);
    for line in lines {
        let row: Vec<&str> = line.split(',').collect();
        if row[z].parse::<f64>().unwrap() >= level {
            dry += 1;
            assert_eq!(row[h], "0", "a particle above the level got wet: {line}");
        } else {
            wet += 1;
            assert!(row[h].parse::<f64>().unwrap() > 0.0, "{line}");
        }
    }
    (dry, wet)
}

/// data/cases/lake-islands-2d.toml: `sph-hr` keeps the lake with islands at rest on the
/// jittered cloud with corrected weights (max|u| ≤ 1e-13 after 2 s; 6e-15 is measured after
/// the case's 20 s) and every particle on the islands (Z ≥ H = 1) exactly dry, with the mass
/// to round-off; `sph-hu` refuses the dry particles by name, and `sph-fwb` the plane.
#[test]
fn planar_islands_stay_dry_and_at_rest() {
    let file = cases_dir().join("lake-islands-2d.toml");
    let extra = ["--t-end", "2", "--snapshot-every", "1"];
    let (out, summary) = run_case_file(&file, &extra, "planar-islands");
    assert!(summary["max_abs_u"].as_f64().unwrap() <= 1e-13, "{summary}");
    assert!(
        summary["relative_mass_change"].as_f64().unwrap() <= 1e-13,
        "{summary}"
    );
    let (islands, _) = dry_and_wet(&out, 1.0);
    assert!(islands > 40, "{islands} island particles");
    // The snapshots carry `wet` (1 where h > 0): as many zeros as dry particles.
    let vtu = std::fs::read_to_string(out.join("snapshot-00002.vtu")).unwrap();
    let start = vtu
        .find("Name=\"wet\" format=\"ascii\">")
        .expect("a wet array");
    let values = &vtu[start..];
    let values = &values[values.find('>').unwrap() + 1..values.find("</DataArray>").unwrap()];
    let zeros = values.split(' ').filter(|v| *v == "0").count();
    assert_eq!(zeros, islands, "wet = 0 at the dry particles");
    let (ok, err) = wbsph(&[
        "run",
        "lake-islands-2d",
        "--scheme",
        "sph-hu",
        "--t-end",
        "0.1",
    ]);
    assert!(
        !ok && err.contains("h[") && err.contains("takes no dry particles"),
        "{err}"
    );
    let (ok, err) = wbsph(&["run", "lake-islands-2d", "--scheme", "sph-fwb"]);
    assert!(!ok && err.contains("no planar form"), "{err}");
}

/// The lake with islands in the double-word (`--precision dd`): on the case file's jittered
/// cloud with corrected weights and on the built-in lattice, max|u| and the mass to 1e-29
/// (≈ 800 u², u² = 2⁻¹⁰⁶, as 1e-13 is for f64), the islands exactly dry.
#[test]
fn planar_islands_at_rest_in_double_word() {
    let file = cases_dir().join("lake-islands-2d.toml");
    let dd = ["--precision", "dd", "--t-end", "0.5"];
    let (out, summary) = run_case_file(&file, &dd, "planar-islands-dd");
    assert_eq!(summary["precision"], "dd", "{summary}");
    assert!(summary["max_abs_u"].as_f64().unwrap() <= 1e-29, "{summary}");
    assert!(
        summary["relative_mass_change"].as_f64().unwrap() <= 1e-29,
        "{summary}"
    );
    let (islands, _) = dry_and_wet(&out, 1.0);
    assert!(islands > 40, "{islands} island particles");
    let lattice = scratch("planar-islands-dd-lattice");
    let islands_dd = [
        "run",
        "lake-islands-2d",
        "--scheme",
        "sph-hr",
        "--precision",
        "dd",
    ];
    let out = ["--t-end", "0.5", "--out", lattice.to_str().unwrap()];
    let (ok, err) = wbsph(&[&islands_dd[..], &out[..]].concat());
    assert!(ok, "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(lattice.join("summary.json")).unwrap()).unwrap();
    assert!(summary["max_abs_u"].as_f64().unwrap() <= 1e-29, "{summary}");
    assert!(dry_and_wet(&lattice, 1.0).0 > 40);
    // A checkpoint holds every digit of the double-word state: resumed, the same bits.
    let args = [&islands_dd[..], &["--t-end", "0.3", "--quiet"]].concat();
    assert_resumed_run_is_whole(
        &args,
        "0.1",
        "8",
        &["solution.csv"],
        "planar-islands-dd-resume",
    );
}

/// data/cases/valley-lake-2d.toml: a bottom from an Esri ASCII grid and an initial level of
/// one's own (and valley-lake-tif-2d.toml: the same grid as a GeoTIFF, the same bits). `sph-hr` keeps the valley lake at rest (max|u| ≤ 1e-13: round-off; 9.9e-15 is
/// measured after the file's 10 s) with exactly the particles above the level dry; the
/// summary names the grid and the level. The same grid placed by its centres
/// (`xllcenter`, `yllcenter` half a cell in) gives the same bits; a run interrupted and
/// resumed reads the grid again and ends bit for bit where the whole run does; bad grids and
/// keys are errors naming the file and the key, line, row and column.
#[test]
fn planar_terrain_files_and_levels() {
    let file = cases_dir().join("valley-lake-2d.toml");
    let (out, summary) = run_case_file(&file, &["--t-end", "1"], "planar-valley");
    assert!(summary["max_abs_u"].as_f64().unwrap() <= 1e-13, "{summary}");
    assert!(summary["topography"]
        .as_str()
        .unwrap()
        .ends_with("valley.asc"));
    assert_eq!(summary["level"], "1");
    let (dry, wet) = dry_and_wet(&out, 1.0);
    assert!(dry > 300 && wet > 300, "{dry} dry, {wet} wet");
    let text = std::fs::read_to_string(out.join("solution.csv")).unwrap();

    // The same grid by its centres, in a case file of its own beside it.
    let dir = scratch("planar-valley-centres");
    std::fs::create_dir_all(&dir).unwrap();
    let grid = std::fs::read_to_string(cases_dir().join("terrain/valley.asc")).unwrap();
    let centred = grid
        .replace("xllcorner 0", "xllcenter 0.25")
        .replace("yllcorner 0", "YLLCENTER 0.25");
    assert_ne!(centred, grid);
    std::fs::write(dir.join("centred.asc"), centred).unwrap();
    let case = std::fs::read_to_string(&file)
        .unwrap()
        .replace("terrain/valley.asc", "centred.asc");
    std::fs::write(dir.join("valley.toml"), case).unwrap();
    let centred = dir.join("valley.toml");
    let (centred_out, _) = run_case_file(&centred, &["--t-end", "1"], "planar-valley-run");
    assert!(
        std::fs::read(centred_out.join("solution.csv")).unwrap() == text.as_bytes(),
        "the grid by its centres differs from the grid by its corners"
    );

    // The same grid as a GeoTIFF (data/cases/terrain/valley.tif: valley.asc's numbers as
    // f64): the same bits in f64.
    let case = std::fs::read_to_string(&file)
        .unwrap()
        .replace("terrain/valley.asc", "terrain/valley.tif");
    let tif_case = cases_dir().join("valley-lake-tif-2d.toml");
    assert_eq!(
        std::fs::read_to_string(&tif_case)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .collect::<Vec<_>>(),
        case.lines()
            .filter(|l| !l.starts_with('#'))
            .collect::<Vec<_>>(),
        "the .tif case file is the .asc one but for the grid"
    );
    let (tif_out, tif_summary) = run_case_file(&tif_case, &["--t-end", "1"], "planar-valley-tif");
    assert!(tif_summary["topography"]
        .as_str()
        .unwrap()
        .ends_with("valley.tif"));
    assert!(
        std::fs::read(tif_out.join("solution.csv")).unwrap() == text.as_bytes(),
        "the GeoTIFF gives other bits than the Esri grid"
    );

    // Interrupted and resumed: the checkpoint names the grid, and the bits are the whole run's.
    let grid_path = cases_dir().join("terrain/valley.asc");
    let common = [
        "run",
        "lake-at-rest-2d",
        "--scheme",
        "sph-hr",
        "--particles",
        "16x16",
        "--topography",
        grid_path.to_str().unwrap(),
        "--topography-scale",
        "0.5",
        "--topography-offset",
        "0.25",
        "--level",
        "0.8",
        "--t-end",
        "1",
    ];
    assert_resumed_run_is_whole(&common, "0.5", "10", &["solution.csv"], "valley");

    // Bad grids and keys.
    let bad_grid = dir.join("bad.asc");
    std::fs::write(&bad_grid, grid.replacen("0.5175", "-9999", 1)).unwrap();
    let (ok, err) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--scheme",
        "sph-hr",
        "--topography",
        bad_grid.to_str().unwrap(),
        "--level",
        "1",
    ]);
    assert!(
        !ok && err.contains("bad.asc") && err.contains("row 1, column 10 is NODATA"),
        "{err}"
    );
    for (text, needle) in [
        (
            "[topography]\nfile = \"centred.asc\"\nscale = \"x\"\n",
            "topography.scale",
        ),
        ("[topography]\nfiles = \"centred.asc\"\n", "files"),
        ("[initial]\nlevel = \"high\"\n", "initial.level"),
        (
            "[topography]\nfile = \"none.asc\"\n",
            "none.asc: cannot read it",
        ),
    ] {
        let path = dir.join("bad.toml");
        let body =
            format!("dimension = 2\ncase = \"lake-at-rest-2d\"\nscheme = \"sph-hr\"\n{text}");
        std::fs::write(&path, body).unwrap();
        let (ok, err) = wbsph(&["run", path.to_str().unwrap(), "--t-end", "0.1"]);
        assert!(!ok && err.contains(needle), "{needle}: {err}");
    }
}

/// `wbsph run CASE --particles NxN --integrator ssp-rk2 ARGS…` into a scratch directory;
/// its relative depth error after the case's period, once mass is checked to round-off.
fn thacker_error(case: &str, n: usize, args: &[&str]) -> f64 {
    let out = scratch(&format!("{case}-{}-{n}", args.join("-")));
    let counts = format!("{n}x{n}");
    let mut all = vec![
        "run",
        case,
        "--particles",
        &counts,
        "--integrator",
        "ssp-rk2",
    ];
    all.extend(args);
    all.extend(["--out", out.to_str().unwrap()]);
    let (ok, err) = wbsph(&all);
    assert!(ok, "{case}: {err}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["relative_mass_change"].as_f64().unwrap() <= 1e-13, "{s}");
    s["relative_depth_l1"].as_f64().unwrap()
}

/// `thacker-2d` on `sph-hr` (first order), SSP-RK2, one period: mass to round-off, and the
/// relative depth error against Thacker's solution falls with the spacing. Bounds: the
/// figures measured on 2026-12-17 (76.9 % at 25², 51.6 % at 50²) plus 2 %.
#[test]
fn planar_thacker_converges() {
    let mut errors = Vec::new();
    for (n, bound) in [(25, 0.79), (50, 0.536)] {
        let e = thacker_error("thacker-2d", n, &["--scheme", "sph-hr"]);
        assert!(e <= bound, "{n}²: relative depth error {e}");
        errors.push(e);
    }
    assert!(errors[1] < 0.75 * errors[0], "{errors:?}");
}

/// `sph-hr2` with normalized weights at ℓ = Δx, SSP-RK2, one period, on both of Thacker's
/// cases: mass to round-off and second-order convergence. Bounds: the figures measured on
/// 2026-12-17 plus 5 % of them (planar 15.8 % at 25², 4.8 % at 50²; radial 11.3 %, 4.3 %),
/// and an observed order above 1.2 (1.72 and 1.38 measured).
#[test]
fn planar_thacker_second_order() {
    let args = [
        "--scheme",
        "sph-hr2",
        "--weights",
        "normalized",
        "--smoothing-ratio",
        "1",
    ];
    for (case, bounds) in [
        ("thacker-2d", [0.166, 0.0507]),
        ("thacker-radial-2d", [0.119, 0.0457]),
    ] {
        let mut errors = Vec::new();
        for (n, bound) in [25, 50].into_iter().zip(bounds) {
            let e = thacker_error(case, n, &args);
            assert!(e <= bound, "{case} {n}²: relative depth error {e}");
            errors.push(e);
        }
        let order = (errors[0] / errors[1]).log2();
        assert!(order > 1.2, "{case}: order {order} ({errors:?})");
    }
}

/// The rows of a CSV file as (header, rows of fields).
fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// data/cases/valley-dam-break-2d.toml, a flood of one's own: a reservoir laid as a region
/// over a pond under a level, gauges and per-particle maxima. Checked on a coarse cloud for
/// 1 s: the mass to round-off (≤ 1e-13, closed walls), h ≥ 0 everywhere; the region took the
/// particles north of the dam; each gauge's rows are its particle's state (the last one
/// equals that particle's row of solution.csv, digit for digit), read at t = 0, every 5
/// steps and at the end; max_depth ≥ the final h, and a particle has an arrival time exactly
/// when its max_depth reached the arrival depth. Watching changes no bit of the solution; a
/// run interrupted and resumed writes the same solution, maxima and gauges; bad regions and
/// gauges are errors naming the key and value.
#[test]
fn planar_flood_regions_gauges_and_maxima() {
    let file = cases_dir().join("valley-dam-break-2d.toml");
    let extra = ["--particles", "24x24", "--t-end", "1"];
    let (out, summary) = run_case_file(&file, &extra, "flood");
    assert!(
        summary["relative_mass_change"].as_f64().unwrap() <= 1e-13,
        "{summary}"
    );
    let regions = summary["regions"].as_array().unwrap();
    assert_eq!(regions.len(), 1);
    assert_eq!(regions[0]["shape"], "rectangle");
    // y ≥ 7 on a 24 × 24 lattice of [0, 10]²: rows 17..23 (centres 7.29 … 9.79).
    assert_eq!(regions[0]["particles"], 24 * 7);
    let steps = summary["steps"].as_u64().unwrap();

    let (header, rows) = csv_rows(&out.join("solution.csv"));
    let column = |name: &str| header.iter().position(|c| c == name).unwrap();
    let (h, max_depth, arrival) = (column("h"), column("max_depth"), column("arrival_time"));
    let value = |row: &[String], k: usize| row[k].parse::<f64>().unwrap();
    let mut reached = 0;
    for row in &rows {
        assert!(
            value(row, h) >= 0.0 && value(row, max_depth) >= value(row, h),
            "{row:?}"
        );
        let arrived = !row[arrival].is_empty();
        assert_eq!(arrived, value(row, max_depth) >= 0.01, "{row:?}");
        reached += usize::from(arrived);
    }
    assert!(
        reached > 24 * 7 && reached < rows.len(),
        "{reached} reached"
    );

    let (gauge_header, gauge_rows) = csv_rows(&out.join("gauges.csv"));
    assert_eq!(gauge_header, ["t", "gauge", "h", "u", "v", "H"]);
    let gauges = summary["gauges"].as_array().unwrap();
    assert_eq!(gauges.len(), 4);
    let readings = 1 + steps / 5 + u64::from(steps % 5 != 0);
    assert_eq!(gauge_rows.len() as u64, 4 * readings);
    for (k, g) in gauges.iter().enumerate() {
        let particle = &rows[g["particle"].as_u64().unwrap() as usize];
        let first = &gauge_rows[k];
        let last = &gauge_rows[gauge_rows.len() - 4 + k];
        assert_eq!((first[0].as_str(), &first[1]), ("0", &last[1]));
        assert_eq!(last[0], "1");
        for (name, reading) in ["h", "u", "v", "H"].iter().zip(&last[2..]) {
            assert_eq!(
                &particle[column(name)],
                reading,
                "gauge {}: {name}",
                last[1]
            );
        }
    }
    // The reservoir's gauge starts under its region's level (H = (1.5 − Z) + Z, to ε).
    let reservoir: f64 = gauge_rows[0][5].parse().unwrap();
    assert!(
        (reservoir - 1.5).abs() <= 2.0 * f64::EPSILON * 1.5,
        "{reservoir}"
    );

    // `reproduce wetdry2d`'s job is this case file's run, bit for bit, on the grid it makes.
    assert_eq!(
        wbsph_cli::reproduce::valley_grid(),
        std::fs::read_to_string(cases_dir().join("terrain/valley.asc")).unwrap(),
        "reproduce's valley grid is not the shipped valley.asc"
    );
    let job_dir = scratch("flood-job");
    let job = wbsph_cli::reproduce::valley_flood(&job_dir, (24, 24), "1").unwrap();
    let outcome = wbsph_cli::simulate::simulate_planar(&job).unwrap();
    assert!(
        outcome.rows == rows,
        "reproduce's valley flood differs from the case file's"
    );
    assert!(outcome.gauge_rows == gauge_rows);

    // Unwatched: the same file without gauges and maxima gives the same state, bit for bit.
    let dir = scratch("flood-files");
    let text = std::fs::read_to_string(&file).unwrap();
    let unwatched = text[..text.find("[[gauges]]").unwrap()].replace(
        "file = \"terrain/valley.asc\"",
        &format!(
            "file = \"{}\"",
            cases_dir().join("terrain/valley.asc").display()
        ),
    );
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, unwatched).unwrap();
    let (plain_out, _) = run_case_file(&plain, &extra, "flood-plain");
    let (plain_header, plain_rows) = csv_rows(&plain_out.join("solution.csv"));
    assert_eq!(plain_header[..], header[..9]);
    assert!(rows.iter().zip(&plain_rows).all(|(a, b)| a[..9] == b[..]));
    assert!(!plain_out.join("gauges.csv").exists());

    // Interrupted and resumed: the same solution, maxima and gauges.
    let mut args = vec!["run", file.to_str().unwrap()];
    args.extend(extra);
    let whole =
        assert_resumed_run_is_whole(&args, "0.2", "7", &["solution.csv", "gauges.csv"], "flood");
    assert!(
        std::fs::read(whole.join("solution.csv")).unwrap()
            == std::fs::read(out.join("solution.csv")).unwrap()
    );

    // Bad regions and gauges.
    let head = "dimension = 2\ncase = \"lake-at-rest-2d\"\nscheme = \"sph-hr\"\n";
    for (text, needle) in [
        (
            "[[initial.regions]]\nshape = \"square\"\nlower = [0, 0]\nupper = [1, 1]\nlevel = 1\n",
            "shape = \"square\": expected rectangle, disc or polygon",
        ),
        (
            "[[initial.regions]]\nshape = \"rectangle\"\nlower = [0, 0]\nlevel = 1\n",
            "initial.regions[0].upper",
        ),
        (
            "[[initial.regions]]\nshape = \"disc\"\ncentre = [1, 1]\nradius = 1\nlevel = 1\ndepth = 1\n",
            "give exactly one of `level`",
        ),
        (
            "[[initial.regions]]\nshape = \"disc\"\ncentre = [1, 1]\nradius = 1\nupper = [2, 2]\ndepth = 1\n",
            "`upper` is not a parameter of a disc region",
        ),
        (
            "[[initial.regions]]\nshape = \"disc\"\ncentre = [1, 1]\nradius = -1\ndepth = 1\n",
            "initial region 0 (line 5): radius = -1: must be positive and finite",
        ),
        (
            "[[initial.regions]]\nshape = \"polygon\"\nvertices = [[0, 0], [1, 1]]\ndepth = 1\n",
            "vertices = 2 vertices: a polygon needs at least 3",
        ),
        (
            "[[initial.regions]]\nshape = \"rectangle\"\nlower = [0, 0]\nupper = [1, 1]\ndepth = -0.5\n",
            "depth = -0.5: must be finite and not negative",
        ),
        (
            "[[gauges]]\nname = \"far\"\nx = 12\ny = 5\n",
            "(12, 5) lies outside the run's rectangle [0, 10] × [0, 10]",
        ),
        ("[[gauges]]\nname = \"a,b\"\nx = 1\ny = 5\n", "hold no comma"),
        ("[output]\narrival_depth = 0.1\n", "applies with `maxima = true`"),
    ] {
        let path = dir.join("bad.toml");
        std::fs::write(&path, format!("{head}{text}")).unwrap();
        let (ok, err) = wbsph(&["check", path.to_str().unwrap()]);
        assert!(!ok && err.contains(needle), "{needle}: {err}");
    }
    // A region that leaves particles dry is refused by a scheme without dry states.
    let path = dir.join("dry.toml");
    let dry = "dimension = 2\ncase = \"lake-at-rest-2d\"\n[[initial.regions]]\nshape = \"disc\"\ncentre = [5, 5]\nradius = 1\ndepth = 0\n";
    std::fs::write(&path, dry).unwrap();
    let (ok, err) = wbsph(&["check", path.to_str().unwrap()]);
    assert!(!ok && err.contains("takes no dry particles"), "{err}");
    // Gauges are planar; on the line they are refused by name.
    let (ok, err) = wbsph(&["run", "g1", "--gauge", "a,1,2"]);
    assert!(
        !ok && err.contains("--gauge") && err.contains("planar"),
        "{err}"
    );
}

/// Thacker's planar shoreline (`reproduce wetdry2d`'s reading): on 50 × 50, `sph-hr2` with
/// normalized weights keeps the water deeper than τ = 1e-3 within two spacings of the exact
/// extent at every step of the period (the issue's bound; 1.37 spacings measured), and the
/// run is the table's (relative depth error 4.8 %, ≤ 6 % asserted).
#[test]
fn planar_thacker_shoreline_within_two_spacings() {
    let track = wbsph_cli::reproduce::track_planar_shoreline(50).unwrap();
    let dx = 4.0 / 50.0;
    assert!(
        track.worst[1] <= 2.0 * dx,
        "{} spacings",
        track.worst[1] / dx
    );
    assert!(
        track.rows.len() > 100 && track.relative_error <= 0.06,
        "{}",
        track.relative_error
    );
}

/// `[initial] level_file` and `depth_file`: the initial state at rest from a grid, read at
/// the run's precision. A grid of levels 1 over the valley is the valley lake (at rest to
/// round-off, max|u| ≤ 1e-13, the banks above 1 m exactly dry); a grid of depths 0.25 over
/// lake-at-rest-2d's [0, 10]² holds 25 m³ (to a few ε); a negative depth (here the
/// bilinear value near a cell of −0.5), a grid that does not cover the rectangle and two
/// initial states at once are errors naming them.
#[test]
fn planar_initial_states_from_grids() {
    let dir = scratch("initial-grids");
    let grid = |value: &str| {
        let row = format!("{value} {value} {value}\n");
        format!(
            "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 5\n{}",
            row.repeat(3)
        )
    };
    std::fs::write(dir.join("levels.asc"), grid("1")).unwrap();
    std::fs::write(dir.join("depths.asc"), grid("0.25")).unwrap();
    std::fs::write(
        dir.join("negative.asc"),
        grid("0.25").replacen("0.25", "-0.5", 1),
    )
    .unwrap();
    std::fs::write(
        dir.join("small.asc"),
        "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 1\n1 1\n",
    )
    .unwrap();
    let valley = cases_dir().join("terrain/valley.asc");
    let write_case = |name: &str, initial: &str| {
        let path = dir.join(name);
        let text = format!(
            "dimension = 2\ncase = \"lake-at-rest-2d\"\nscheme = \"sph-hr\"\n[particles]\ncounts = [20, 20]\n[topography]\nfile = \"{}\"\n[initial]\n{initial}\n",
            valley.display()
        );
        std::fs::write(&path, text).unwrap();
        path
    };
    let levels = write_case("levels.toml", "level_file = \"levels.asc\"");
    let (out, summary) = run_case_file(&levels, &["--t-end", "1"], "initial-levels");
    assert!(summary["max_abs_u"].as_f64().unwrap() <= 1e-13, "{summary}");
    assert!(summary["initial_file"]
        .as_str()
        .unwrap()
        .starts_with("levels from"));
    let (dry, wet) = dry_and_wet(&out, 1.0);
    assert!(dry > 0 && wet > 0, "{dry} dry, {wet} wet");
    // The command line's --level wins over the file's initial state.
    let extra = ["--t-end", "0.1", "--level", "0.5"];
    let (_, summary) = run_case_file(&levels, &extra, "initial-levels-cli");
    assert!(
        summary.get("initial_file").is_none() && summary["level"] == "0.5",
        "{summary}"
    );

    let depths = write_case("depths.toml", "depth_file = \"depths.asc\"");
    let (_, summary) = run_case_file(&depths, &["--t-end", "0.1"], "initial-depths");
    let mass = summary["mass_initial"].as_f64().unwrap();
    assert!((mass - 25.0).abs() <= 400.0 * f64::EPSILON * 25.0, "{mass}");

    for (name, initial, needle) in [
        (
            "negative.toml",
            "depth_file = \"negative.asc\"",
            "negative.asc: particle 360 at (0.25, 9.25): depth -0.0125",
        ),
        (
            "small.toml",
            "level_file = \"small.asc\"",
            "small.asc: the grid's extent [0, 2] × [0, 2] does not cover",
        ),
        (
            "both.toml",
            "level = 1\nlevel_file = \"levels.asc\"",
            "at most one of `level`, `level_file`, `depth_file` and `particles`",
        ),
    ] {
        let path = write_case(name, initial);
        let (ok, err) = wbsph(&["check", path.to_str().unwrap()]);
        assert!(!ok && err.contains(needle), "{needle}: {err}");
    }
}

/// `[initial] particles = "state.csv"` (x,y,h,u,v per particle): a flood's state at t = 1 s
/// written as such a file from its solution.csv starts a run whose mass is that state's to
/// the last digit (the depths are read back exactly); a file of another cloud, rows out of
/// order and a negative depth are errors naming the line.
#[test]
fn planar_initial_state_from_a_particle_file() {
    let file = cases_dir().join("valley-dam-break-2d.toml");
    let extra = ["--particles", "24x24", "--t-end", "1"];
    let (out, first) = run_case_file(&file, &extra, "flood-state");
    let (header, rows) = csv_rows(&out.join("solution.csv"));
    let column = |name: &str| header.iter().position(|c| c == name).unwrap();
    let picked = ["x", "y", "h", "u", "v"].map(column);
    let lines: Vec<String> = rows
        .iter()
        .map(|r| picked.map(|k| r[k].as_str()).join(","))
        .collect();
    let dir = scratch("flood-state-files");
    let write = |name: &str, lines: &[String]| {
        let path = dir.join(name);
        std::fs::write(&path, format!("x,y,h,u,v\n{}\n", lines.join("\n"))).unwrap();
        path
    };
    write("state.csv", &lines);
    let text = std::fs::read_to_string(&file).unwrap();
    let body = text[..text.find("[initial]").unwrap()].replace(
        "file = \"terrain/valley.asc\"",
        &format!(
            "file = \"{}\"",
            cases_dir().join("terrain/valley.asc").display()
        ),
    );
    let case = dir.join("from-state.toml");
    std::fs::write(
        &case,
        format!("{body}[initial]\nparticles = \"state.csv\"\n"),
    )
    .unwrap();
    let (_, second) = run_case_file(
        &case,
        &["--particles", "24x24", "--t-end", "0.1"],
        "from-state",
    );
    assert!(first["full_precision"]["mass_final"].is_string());
    assert_eq!(
        second["full_precision"]["mass_initial"], first["full_precision"]["mass_final"],
        "the state read back has another mass"
    );
    assert_eq!(
        second["initial_file"].as_str().unwrap().split(' ').next(),
        Some("particles")
    );

    let mut swapped = lines.clone();
    swapped.swap(0, 1);
    write("swapped.csv", &swapped);
    let mut negative = lines.clone();
    let mut fields: Vec<String> = negative[3].split(',').map(str::to_owned).collect();
    fields[2] = "-0.25".to_owned();
    negative[3] = fields.join(",");
    write("negative.csv", &negative);
    for (state, args, needle) in [
        (
            "state.csv",
            vec!["--particles", "25x25"],
            "576 rows for 625 particles",
        ),
        (
            "swapped.csv",
            vec!["--particles", "24x24"],
            "line 2: (0.625",
        ),
        (
            "negative.csv",
            vec!["--particles", "24x24"],
            "line 5: h = -0.25: must be finite and not negative",
        ),
    ] {
        std::fs::write(&case, format!("{body}[initial]\nparticles = \"{state}\"\n")).unwrap();
        let mut all = vec!["check", case.to_str().unwrap()];
        all.extend(args);
        let (ok, err) = wbsph(&all);
        assert!(!ok && err.contains(needle), "{needle}: {err}");
    }
}

/// data/cases/valley-own-2d.toml: a planar case file without a built-in case is
/// `terrain-2d`, a walled rectangle that is by default its grid's extent ([0, 10.5]² for
/// valley.asc), on `sph-hr`: at rest to round-off (max|u| ≤ 1e-13) with the banks above 1 m
/// exactly dry. `[domain]` cuts a rectangle of one's own out of the grid; a run on it,
/// interrupted and resumed, ends bit for bit where the whole run does (the checkpoint keeps
/// the rectangle); a rectangle the grid does not cover, a bad `[domain]` and terrain-2d with
/// neither grid nor rectangle are errors naming them.
#[test]
fn planar_terrain_of_ones_own() {
    let file = cases_dir().join("valley-own-2d.toml");
    let (out, summary) = run_case_file(&file, &["--particles", "21x21", "--t-end", "1"], "own");
    assert_eq!(summary["case"], "terrain-2d");
    assert_eq!(summary["scheme"], "sph-hr");
    assert_eq!(
        summary["domain"],
        serde_json::json!([[0.0, 0.0], [10.5, 10.5]])
    );
    assert!(summary["max_abs_u"].as_f64().unwrap() <= 1e-13, "{summary}");
    let (dry, wet) = dry_and_wet(&out, 1.0);
    assert!(dry > 0 && wet > 0, "{dry} dry, {wet} wet");

    let dir = scratch("own-files");
    let grid = cases_dir().join("terrain/valley.asc");
    let body = |domain: &str| {
        format!(
            "dimension = 2\nt_end = 1\n{domain}\n[topography]\nfile = \"{}\"\n[initial]\nlevel = 1\n",
            grid.display()
        )
    };
    let cut = dir.join("cut.toml");
    std::fs::write(&cut, body("[domain]\nlower = [1, 1]\nupper = [9, 5]")).unwrap();
    let (_, summary) = run_case_file(&cut, &["--particles", "16x8"], "own-cut");
    assert_eq!(
        summary["domain"],
        serde_json::json!([[1.0, 1.0], [9.0, 5.0]])
    );
    assert!(summary["max_abs_u"].as_f64().unwrap() <= 1e-13, "{summary}");

    let common = [
        "run",
        "terrain-2d",
        "--topography",
        grid.to_str().unwrap(),
        "--domain",
        "1,1,9,5",
        "--particles",
        "16x8",
        "--level",
        "1.5",
        "--t-end",
        "1",
    ];
    assert_resumed_run_is_whole(&common, "0.5", "5", &["solution.csv"], "own");

    for (domain, needle) in [
        (
            "[domain]\nlower = [1, 1]\nupper = [12, 5]",
            "does not cover the run's rectangle [1, 12] × [1, 5]",
        ),
        (
            "[domain]\nlower = [1, 1]\nupper = [0, 5]",
            "option --domain",
        ),
        ("[domain]\nlower = [1, 1]\nuper = [9, 5]", "uper"),
    ] {
        std::fs::write(&cut, body(domain)).unwrap();
        let (ok, err) = wbsph(&["check", cut.to_str().unwrap()]);
        assert!(!ok && err.contains(needle), "{needle}: {err}");
    }
    let (ok, err) = wbsph(&["check", "terrain-2d"]);
    assert!(
        !ok && err.contains("terrain-2d needs a bottom or a rectangle"),
        "{err}"
    );
}

/// `data/cases/conical-island.toml` drives its wave maker from conical-island/wave.csv,
/// which is the built-in case's series in decimals (checked byte for byte), so its f64 run
/// is `reproduce wetdry2d`'s job bit for bit, gauges included; by t = 8 s the wave maker has
/// let in the volume of the simple wave it imposes, to the discretization's 3 % (measured
/// +2.6 %, +1.7 %, +1.4 % at 40 × 42, 80 × 84, 130 × 138: the ghosts spread the side over a
/// kernel support).
/// `data/cases/conical-island/wave-measured.csv`, the measured incident wave of case B
/// (H/d = 0.096) that `conical-island-graded.toml` reads, is that series in decimals
/// (checked byte for byte).
#[test]
fn conical_island_measured_wave_is_its_series() {
    let shipped = cases_dir().join("conical-island/wave-measured.csv");
    let generated = wbsph_cli::reproduce::conical_measured_wave_csv();
    if std::fs::read_to_string(&shipped).ok().as_deref() != Some(generated.as_str()) {
        let fresh = scratch("conical-measured-wave").join("wave-measured.csv");
        std::fs::write(&fresh, &generated).unwrap();
        panic!(
            "{} is not the measured wave's series: the generated one is in {}",
            shipped.display(),
            fresh.display()
        );
    }
}

#[test]
fn conical_island_case_file_is_the_built_in_case() {
    let shipped = cases_dir().join("conical-island/wave.csv");
    let generated = wbsph_cli::reproduce::conical_wave_csv();
    if std::fs::read_to_string(&shipped).ok().as_deref() != Some(generated.as_str()) {
        let fresh = scratch("conical-wave").join("wave.csv");
        std::fs::write(&fresh, &generated).unwrap();
        panic!(
            "{} is not the built-in case's series: the generated one is in {}",
            shipped.display(),
            fresh.display()
        );
    }
    let file = cases_dir().join("conical-island.toml");
    let extra = ["--particles", "40x42", "--t-end", "8"];
    let (out, summary) = run_case_file(&file, &extra, "conical-file");
    let (_, rows) = csv_rows(&out.join("solution.csv"));
    let (_, gauge_rows) = csv_rows(&out.join("gauges.csv"));
    assert_eq!(summary["gauges"].as_array().unwrap().len(), 4);
    assert_eq!(
        summary["sides"][1],
        "x-lower=level:".to_owned()
            + file
                .parent()
                .unwrap()
                .join("conical-island/wave.csv")
                .to_str()
                .unwrap()
    );

    let dir = scratch("conical-job");
    let mut job = wbsph_cli::reproduce::conical_island_run(&dir, (40, 42));
    job.t_end = Some("8".to_owned());
    let outcome = wbsph_cli::simulate::simulate_planar(&job).unwrap();
    assert!(
        outcome.rows == rows,
        "reproduce's conical island differs from the case file's"
    );
    assert!(outcome.gauge_rows == gauge_rows);

    // The volume the wave maker let in, against the discharge of the simple wave it makes,
    // q = (d + η) 2 (√(g (d + η)) − √(g d)) (the outgoing invariant of the still water
    // kept), over the series: width × ∫ q dt by the trapezoid rule on 1 ms.
    let island = wbsph::swe::PlanarCase::conical_island::<f64>();
    let (d, g) = (island.depth, island.gravity);
    let discharge = |t: f64| {
        let h = island.wave_level(&t);
        h * 2.0 * ((g * h).sqrt() - (g * d).sqrt())
    };
    let dt = 1e-3;
    let steps = (2.0 * island.crest_time / dt).round() as usize;
    let integral: f64 = (0..steps)
        .map(|k| 0.5 * dt * (discharge(k as f64 * dt) + discharge((k + 1) as f64 * dt)))
        .sum();
    let figures = &outcome.summary.figures;
    let gained = figures.mass_final - figures.mass_initial;
    let expected = wbsph::swe::ConicalIsland::<f64>::basin()[1] * integral;
    let error = gained / expected - 1.0;
    assert!(
        error.abs() <= 0.03,
        "gained {gained}, expected {expected}: {error:e}"
    );
}

/// Sides of one's own in the plane (`--side`, `[sides]`): a constant level series keeps a
/// lake at rest (u to round-off: every particle's H is the level, so every pair is
/// hydrostatic), a rising one lets water in and a checkpointed run resumes to the same bits
/// (the stage times come from the resumed time); bad words and files are named.
#[test]
fn planar_sides_of_ones_own() {
    let dir = scratch("sides-files");
    let level = dir.join("level.csv");
    std::fs::write(&level, "t,level\n0,1\n1,1\n").unwrap();
    let rising = dir.join("rising.csv");
    std::fs::write(&rising, "t,level\n0,1\n0.4,1.05\n2,1.05\n").unwrap();
    let side = |file: &Path| format!("x-lower=level:{}", file.display());
    let base = [
        "run",
        "terrain-2d",
        "--domain",
        "0,0,6,1",
        "--particles",
        "30x5",
        "--level",
        "1",
        "--t-end",
        "1",
    ];
    // At rest under its own level, with the far side an outflow at the same depth.
    let out = scratch("sides-rest");
    let still = side(&level);
    let mut args = base.to_vec();
    args.extend(["--side", &still, "--side", "x-upper=outflow:1"]);
    args.extend(["--out", out.to_str().unwrap()]);
    let (ok, err) = wbsph(&args);
    assert!(ok, "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    // The kernel weights' vector row sums vanish to round-off on the lattice: 22 ε with
    // walls, 208 ε with transmissive sides, 64 ε here (measured).
    let u = summary["max_abs_u"].as_f64().unwrap();
    assert!(u <= 128.0 * f64::EPSILON, "max |u| = {u:e}");
    assert_eq!(summary["sides"][0].as_str().unwrap(), still);

    // Rising: water comes in; interrupted and resumed, the same bits.
    let up = side(&rising);
    let mut args = base.to_vec();
    args.extend(["--side", &up]);
    let whole = assert_resumed_run_is_whole(&args, "0.2", "9", &["solution.csv"], "sides");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(whole.join("summary.json")).unwrap()).unwrap();
    assert!(summary["relative_mass_change"].as_f64().unwrap() > 1e-3);

    // Bad words, files and keys.
    let missing = dir.join("missing.csv");
    let backwards = dir.join("backwards.csv");
    std::fs::write(&backwards, "t,level\n0,1\n2,1.1\n1,1\n").unwrap();
    let wrong_column = dir.join("wrong.csv");
    std::fs::write(&wrong_column, "t,depth\n0,1\n").unwrap();
    for (sides, needle) in [
        (vec!["z=open"], "axis `z`: expected x or y".to_owned()),
        (vec!["x=closed"], "kind `closed`".to_owned()),
        (
            vec!["x-left=level:1"],
            "side `left`: expected lower or upper".to_owned(),
        ),
        (vec!["x-lower"], "expected AXIS=KIND".to_owned()),
        (
            vec!["x=walls", "x-lower=level:1"],
            "a side condition on x needs an open axis, not walls".to_owned(),
        ),
        (vec!["x-lower=level"], "level needs a value".to_owned()),
        (vec!["x-lower=wall"], "condition `wall`".to_owned()),
        (
            vec!["x-upper=outflow:deep"],
            "outflow depth `deep` is not a decimal".to_owned(),
        ),
        (
            vec![&format!("x-lower=level:{}", missing.display())],
            format!("{}", missing.display()),
        ),
        (
            vec![&format!("x-lower=level:{}", backwards.display())],
            "does not increase".to_owned(),
        ),
        (
            vec![&format!("x-lower=level:{}", wrong_column.display())],
            "level".to_owned(),
        ),
        (vec!["x-upper=outflow:-1"], "outflow depth -1".to_owned()),
    ] {
        let mut args = base.to_vec();
        for s in &sides {
            args.extend(["--side", s]);
        }
        let (ok, err) = wbsph(&args);
        assert!(!ok && err.contains(&needle), "{sides:?}: {err}");
    }
    let (ok, err) = wbsph(&["run", "g3", "--side", "x=open"]);
    assert!(
        !ok && err.contains("--side") && err.contains("planar"),
        "{err}"
    );
    let file = dir.join("bad-sides.toml");
    std::fs::write(
        &file,
        "dimension = 2\ncase = \"lake-at-rest-2d\"\n[sides]\nx_lower = { kind = \"wall\" }\n",
    )
    .unwrap();
    let (ok, err) = wbsph(&["check", file.to_str().unwrap()]);
    assert!(
        !ok && err.contains("sides.x_lower.kind") && err.contains("an axis's kind"),
        "{err}"
    );
}

/// On the line, a case file's `level` side (constant, or a table) keeps a lake at rest over
/// a bottom that reaches the side, and an `inflow` from a constant `t,discharge` table is
/// the constant inflow bit for bit.
#[test]
fn line_level_and_hydrograph_sides() {
    let dir = scratch("line-sides");
    std::fs::write(dir.join("q.csv"), "t,discharge\n0,4.42\n1,4.42\n").unwrap();
    std::fs::write(dir.join("level.csv"), "t,level\n0,2\n5,2\n").unwrap();
    let g3 = std::fs::read_to_string(cases_dir().join("g3.toml")).unwrap();
    let hydrograph = g3.replace(
        "{ kind = \"inflow\", discharge = 4.42 }",
        "{ kind = \"inflow\", file = \"q.csv\" }",
    );
    assert_ne!(hydrograph, g3, "g3.toml's inflow is written as expected");
    let (a, b) = (dir.join("g3.toml"), dir.join("g3-hydrograph.toml"));
    std::fs::write(&a, &g3).unwrap();
    std::fs::write(&b, &hydrograph).unwrap();
    let run = |file: &Path, name: &str| {
        let out = scratch(name);
        let (ok, err) = wbsph(&[
            "run",
            file.to_str().unwrap(),
            "--t-end",
            "5",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
        out
    };
    let (ra, rb) = (run(&a, "line-inflow"), run(&b, "line-hydrograph"));
    assert!(
        std::fs::read(ra.join("solution.csv")).unwrap()
            == std::fs::read(rb.join("solution.csv")).unwrap()
    );
    for (left, right) in [
        (
            "{ kind = \"level\", level = 2 }",
            "{ kind = \"level\", file = \"level.csv\" }",
        ),
        (
            "{ kind = \"level\", file = \"level.csv\" }",
            "{ kind = \"wall\" }",
        ),
    ] {
        let lake = format!(
            "t_end = 5\n[domain]\na = 0\nb = 25\n[particles]\ncount = 100\n[topography]\nprofile = \"sine-exponential\"\namplitude = 0.5\n[initial]\nkind = \"lake-at-rest\"\nlevel = 2\n[boundary]\nleft = {left}\nright = {right}\n"
        );
        let file = dir.join("lake.toml");
        std::fs::write(&file, lake).unwrap();
        let out = run(&file, "line-level");
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        let u = summary["max_abs_u"].as_f64().unwrap();
        assert!(u <= 1e-14, "{left} | {right}: max |u| = {u:e}");
    }
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        g3.replace(
            "{ kind = \"inflow\", discharge = 4.42 }",
            "{ kind = \"level\", level = 2, depth = 1 }",
        ),
    )
    .unwrap();
    let (ok, err) = wbsph(&["check", bad.to_str().unwrap()]);
    assert!(
        !ok && err.contains("`depth` is not a parameter of left boundary level"),
        "{err}"
    );
}

/// A graded cloud (#37) three ways, the same bits: a case file's `[particles.graded]`, the
/// same rule as `--graded`, and the `cloud.csv` the run wrote read back with `--cloud`
/// (every digit of positions, volumes and ℓ_i); bad rules and clashing layouts are errors
/// naming the option.
#[test]
fn graded_clouds_round_trip() {
    let dir = scratch("graded");
    let file = dir.join("graded.toml");
    std::fs::write(
        &file,
        "dimension = 2\ncase = \"lake-islands-2d\"\nscheme = \"sph-hr\"\nweights = \"corrected\"\n\
         [particles.graded]\ncoarsest = 1.6\nratio = 1.25\n\
         [[particles.graded.regions]]\nshape = \"shore\"\ndepth = 0.3\nheight = 0.3\nspacing = 0.2\n\
         [[particles.graded.regions]]\nshape = \"disc\"\ncentre = [7, 3]\nradius = 1\nspacing = 0.2\n",
    )
    .unwrap();
    let run = |name: &str, args: &[&str]| {
        let out = dir.join(name);
        let (ok, err) = wbsph(
            &[
                &["run"][..],
                args,
                &["--t-end", "0.5", "--quiet", "--out", out.to_str().unwrap()],
            ]
            .concat(),
        );
        assert!(ok, "{name}: {err}");
        out
    };
    let from_file = run("file", &[file.to_str().unwrap()]);
    let rule = "coarsest=1.6,ratio=1.25;shore:0.3,0.3=0.2;disc:7,3,1=0.2";
    let flags = ["--scheme", "sph-hr", "--weights", "corrected"];
    let from_flag = run(
        "flag",
        &[&["lake-islands-2d", "--graded", rule][..], &flags].concat(),
    );
    let cloud = from_file.join("cloud.csv");
    let from_cloud = run(
        "cloud",
        &[
            &["lake-islands-2d", "--cloud", cloud.to_str().unwrap()][..],
            &flags,
        ]
        .concat(),
    );
    let solution = |d: &Path| std::fs::read(d.join("solution.csv")).unwrap();
    assert!(
        solution(&from_file) == solution(&from_flag),
        "file and --graded differ"
    );
    assert!(
        solution(&from_file) == solution(&from_cloud),
        "--cloud cloud.csv differs"
    );
    // Snapshots carry each particle's ℓ_i.
    let snapped = run(
        "snapped",
        &[
            &[
                "lake-islands-2d",
                "--graded",
                rule,
                "--snapshot-every",
                "0.25",
            ][..],
            &flags,
        ]
        .concat(),
    );
    let vtu = std::fs::read_to_string(snapped.join("snapshot-00000.vtu")).unwrap();
    assert!(vtu.contains("Name=\"smoothing_length\""), "no ℓ in the VTU");
    // Unnamed weights on a graded cloud are the corrected ones (the same run).
    let unnamed = run(
        "unnamed",
        &["lake-islands-2d", "--graded", rule, "--scheme", "sph-hr"],
    );
    assert!(
        solution(&from_file) == solution(&unnamed),
        "default weights on a graded cloud"
    );
    let header = std::fs::read_to_string(&cloud).unwrap();
    assert!(
        header.starts_with("x,y,volume,smoothing_length\n"),
        "{header:.40}"
    );
    for (args, said) in [
        (vec!["--graded", rule, "--particles", "20x20"], "particles"),
        (
            vec!["--graded", "coarsest=1;cone:1,2,3=0.1"],
            "unknown shape `cone`",
        ),
        (
            vec!["--graded", "coarsest=1;disc:5,5,1=2"],
            "at most coarsest",
        ),
        (vec!["--graded", rule, "--volumes", "voronoi"], "volumes"),
        (vec!["--graded", "coarsest=1,ratio=3"], "ratio = 3"),
        (
            vec!["--graded", "coarsest=1", "--cloud", "c.csv"],
            "give one of them",
        ),
    ] {
        let (ok, err) =
            wbsph(&[&["run", "lake-islands-2d", "--scheme", "sph-hr"][..], &args].concat());
        assert!(!ok && err.contains(said), "{args:?}: {err}");
    }
    // A planar rule on a line case: refused by the line's grammar, not ignored.
    let (ok, err) = wbsph(&["run", "g3", "--graded", rule]);
    assert!(
        !ok && err.contains("graded") && err.contains("interval:LO,HI=SPACING"),
        "{err}"
    );
}

/// `--graded` on a built-in line case: `ritter --graded …` is the case file
/// `ritter-graded.toml` (the same case and rule written as `[particles.graded]`) bit for bit,
/// through the other path (the options, not the file); a checkpointed run resumed lays the
/// same particles again and ends on the whole run's bits; clashes are refused by name.
#[test]
fn graded_line_on_the_command_line() {
    let rule = "coarsest=0.05,ratio=1.1;interval:3,8.6=0.0125";
    let args = [
        "run", "ritter", "--scheme", "sph-hr", "--graded", rule, "--quiet",
    ];
    // The whole run, and the same interrupted and resumed on the particles laid again.
    let whole = assert_resumed_run_is_whole(&args, "0.1", "150", &["solution.csv"], "graded-line");
    let (file, _) = run_case_file(
        &cases_dir().join("ritter-graded.toml"),
        &["--quiet"],
        "graded-line-file",
    );
    let solution = |dir: &Path| std::fs::read(dir.join("solution.csv")).unwrap();
    assert!(
        solution(&whole) == solution(&file),
        "--graded and [particles.graded]"
    );
    for (extra, said) in [
        (vec!["--particles", "100"], "particles"),
        (vec!["--jitter", "0.1"], "jitter"),
    ] {
        let (ok, err) = wbsph(&[&args[..], &extra].concat());
        assert!(
            !ok && err.contains(said) && err.contains("--graded"),
            "{extra:?}: {err}"
        );
    }
    let (ok, err) = wbsph(&["run", "ritter", "--graded", "coarsest=0.05;interval:3=0.01"]);
    assert!(!ok && err.contains("two bounds LO,HI"), "{err}");
    let (ok, err) = wbsph(&["run", "ritter", "--graded", "ratio=1.1"]);
    assert!(!ok && err.contains("coarsest=S"), "{err}");
}

/// A graded line's case file (`data/cases/ritter-graded.toml`, `[particles.graded]`): its
/// particles are `LineGrading`'s, bit for bit (positions in solution.csv), the mass is kept
/// to round-off, and `--particles` clashes with the rule by name.
#[test]
fn graded_line_case_file_runs_on_its_rule() {
    let file = cases_dir().join("ritter-graded.toml");
    let (out, json) = run_case_file(&file, &["--quiet"], "ritter-graded");
    let rule = wbsph::sph::LineGrading {
        coarsest: 0.05,
        regions: vec![(3.0, 8.6, 0.0125)],
        ratio: 1.1,
    };
    let expected = rule.particles(&0.0f64, &10.0).unwrap();
    let text = std::fs::read_to_string(out.join("solution.csv")).unwrap();
    let x: Vec<f64> = (text.lines().skip(1))
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(
        x,
        expected.positions(),
        "the case file's particles are the rule's"
    );
    let drift = json["relative_mass_change"].as_f64().unwrap();
    assert!(drift <= 64.0 * f64::EPSILON, "mass {drift}");
    let (ok, err) = wbsph(&["run", file.to_str().unwrap(), "--particles", "100"]);
    assert!(
        !ok && err.contains("particles") && err.contains("graded"),
        "{err}"
    );
}
