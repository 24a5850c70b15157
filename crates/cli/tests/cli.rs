//! The `wbsph` binary as a user runs it: outputs, precision options, and clear errors
//! (exit status 1, a message naming the option and value, never a panic).

use std::process::Command;

mod common;
use common::{scratch, wbsph_output as wbsph};

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn run_writes_solution_and_summary() {
    let dir = scratch("f64");
    let (ok, stdout, stderr) = wbsph(&[
        "run",
        "lake-at-rest",
        "--particles",
        "40",
        "--t-end",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("max|u|"), "{stdout}");
    let csv = std::fs::read_to_string(dir.join("solution.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x,z,h,u,q,H"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 40);
    for row in &rows {
        assert_eq!(row.len(), 6);
        assert!((row[1] + row[2] - row[5]).abs() < 1e-15, "H = z + h");
    }
    let s = summary(&dir);
    for key in [
        "case",
        "precision_bits",
        "particles",
        "steps",
        "t_end",
        "wall_seconds",
        "loop_seconds",
        "threads",
        "max_abs_u",
        "max_abs_free_surface_deviation",
        "mass_initial",
        "mass_final",
        "momentum_initial",
        "momentum_final",
    ] {
        assert!(s.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(s["case"], "lake-at-rest");
    assert_eq!(s["precision_bits"], 53);
    assert_eq!(s["t_end"], 2.0);
    // The time steps are part of the whole run, and the run used the one thread asked for.
    let (wall, steps) = (
        s["wall_seconds"].as_f64().unwrap(),
        s["loop_seconds"].as_f64().unwrap(),
    );
    assert!(
        0.0 < steps && steps <= wall,
        "loop {steps} s, wall {wall} s"
    );
    // Set-up and steps are parts of the run apart; the output is timed after it.
    let setup = s["setup_seconds"].as_f64().unwrap();
    assert!(0.0 < setup && setup + steps <= wall, "set-up {setup} s");
    // The final diagnostics follow the steps, inside the run.
    let diagnostics = s["diagnostics_seconds"].as_f64().unwrap();
    assert!(
        0.0 < diagnostics && setup + steps + diagnostics <= wall,
        "diagnostics {diagnostics} s"
    );
    assert!(s["output_seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(s["threads"], 1);
    assert!(s["max_abs_u"].as_f64().unwrap() < 1e-13);
    assert!(!dir.read_dir().unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains(".tmp")));
}

/// Values are printed with every digit of the run's precision (MPFR: enough to read the
/// value back; f32/f64: the shortest text that reads back), and any precision in
/// 24..=4096 bits runs.
#[test]
fn mp_precisions_print_all_their_digits() {
    for (precision, bits, digits) in [
        ("mp113", 113, 34),
        ("mp300", 300, 90),
        ("mp24", 24, 8),
        ("f32", 24, 0),
    ] {
        let dir = scratch(precision);
        let (ok, _, stderr) = wbsph(&[
            "run",
            "lake-at-rest",
            "--particles",
            "20",
            "--t-end",
            "0.5",
            "--precision",
            precision,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(ok, "{precision}: {stderr}");
        let s = summary(&dir);
        assert_eq!(s["precision_bits"], bits);
        let mass = s["full_precision"]["mass_final"]
            .as_str()
            .unwrap()
            .to_owned();
        let significant = mass
            .chars()
            .take_while(|c| *c != 'e')
            .filter(|c| c.is_ascii_digit())
            .count();
        assert!(significant >= digits, "{precision}: {mass}");
        let csv = std::fs::read_to_string(dir.join("solution.csv")).unwrap();
        let x0 = csv
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .to_owned();
        assert!(
            x0.chars().filter(|c| c.is_ascii_digit()).count() >= digits,
            "{precision}: x = {x0}"
        );
    }
}

#[test]
fn bad_options_are_clear_errors() {
    let cases: &[(&[&str], &str)] = &[
        (&["--cfl", "0"], "--cfl = `0`"),
        (&["--cfl", "1.5"], "(0, 1]"),
        (&["--cfl", "abc"], "--cfl = `abc`"),
        (&["--t-end", "-1"], "--t-end = `-1`"),
        (&["--smoothing-ratio", "nan"], "--smoothing-ratio = `nan`"),
        (
            &["--smoothing-ratio", "0.2"],
            "--smoothing-ratio = `0.2`: too small",
        ),
        (
            &["--smoothing-ratio", "0.5"],
            "Give --smoothing-ratio above 0.5:",
        ),
        (&["--particles", "1"], "--particles = `1`"),
        (&["--particles", "5000000000"], "at most 4294967295"),
        (&["--series-every", "0"], "--series-every = `0`"),
        (
            &["--scheme", "hr", "--kernel", "quintic"],
            "--kernel = `quintic`: applies to the particle schemes",
        ),
        (&["--scheme", "hu", "--smoothing-ratio", "2"], "not to hu"),
        (&["--precision", "mp10"], "24..=4096"),
        (&["--precision", "mp5000"], "24..=4096"),
        (&["--precision", "f16"], "f16"),
        (&["--kernel", "gaussian"], "gaussian"),
        (&["--flux", "hllc"], "hllc"),
        (&["--integrator", "rk4"], "rk4"),
    ];
    for (extra, expected) in cases {
        let dir = scratch("bad");
        let mut args = vec!["run", "lake-at-rest", "--out", dir.to_str().unwrap()];
        for (option, value) in [("--particles", "10"), ("--t-end", "0.1")] {
            if !extra.contains(&option) {
                args.extend([option, value]);
            }
        }
        args.extend_from_slice(extra);
        let (ok, _, stderr) = wbsph(&args);
        assert!(!ok, "{extra:?} must fail");
        assert!(stderr.contains(expected), "{extra:?}: {stderr}");
        assert!(!dir.join("summary.json").exists(), "no output on error");
    }
    let (ok, _, stderr) = wbsph(&["run", "no-such-case"]);
    assert!(!ok && stderr.contains("no-such-case"), "{stderr}");
}

#[test]
fn unwritable_output_is_an_error_naming_the_file() {
    let dir = scratch("blocked").join("not-a-directory");
    std::fs::write(&dir, b"a file where the directory should be").unwrap();
    let (ok, _, stderr) = wbsph(&[
        "run",
        "lake-at-rest",
        "--particles",
        "10",
        "--t-end",
        "0.1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        !ok && stderr.contains("cannot write") && stderr.contains("not-a-directory"),
        "{stderr}"
    );
    let _ = std::fs::remove_file(&dir);
}

/// `wbsph exact` writes the exact solution at the particles: constant discharge and the
/// outflow depth for G3, the SWASHES Stoker plateau for the dam break.
#[test]
fn exact_writes_the_exact_solution() {
    let dir = scratch("exact");
    let (ok, _, stderr) = wbsph(&[
        "exact",
        "g3",
        "--particles",
        "50",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let csv = std::fs::read_to_string(dir.join("exact.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 50);
    assert!(rows.iter().all(|r| r[4] == 4.42), "q = q_in everywhere");
    assert!(
        (rows[49][2] - 2.0).abs() < 1e-3,
        "depth near the outflow: {}",
        rows[49][2]
    );
    let dir = scratch("exact-dam");
    let (ok, _, stderr) = wbsph(&[
        "exact",
        "dam-break",
        "--particles",
        "20",
        "--precision",
        "mp113",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let csv = std::fs::read_to_string(dir.join("exact.csv")).unwrap();
    // x = 5.25 lies on the star plateau at t = 6 s: h_* = 0.0025393571722833351308628588351.
    let row = csv.lines().nth(11).unwrap();
    assert!(
        row.starts_with("5.25") && row.contains(",2.539357172283335130862858835"),
        "{row}"
    );
    let (ok, _, stderr) = wbsph(&["exact", "g4"]);
    assert!(!ok && stderr.contains("g4"), "{stderr}");
}

#[test]
fn every_case_and_scheme_runs() {
    for case in ["lake-at-rest", "g1", "g2", "g3", "dam-break"] {
        for scheme in ["sph", "hr", "hu"] {
            let dir = scratch(&format!("{case}-{scheme}"));
            let (ok, _, stderr) = wbsph(&[
                "run",
                case,
                "--scheme",
                scheme,
                "--particles",
                "30",
                "--t-end",
                "0.5",
                "--out",
                dir.to_str().unwrap(),
            ]);
            assert!(ok, "{case} {scheme}: {stderr}");
            let s = summary(&dir);
            for key in [
                "discharge_l2",
                "discharge_linf",
                "depth_l1",
                "depth_linf",
                "steady_residual",
            ] {
                assert!(
                    s[key].as_f64().unwrap().is_finite(),
                    "{case} {scheme}: {key}"
                );
            }
            assert_eq!(s["scheme"], scheme);
        }
    }
}

#[test]
fn bench_prints_rates_and_the_precision_ratio() {
    let out = Command::new(env!("CARGO_BIN_EXE_wbsph"))
        .args([
            "bench",
            "--seconds",
            "0.01",
            "--largest",
            "1000",
            "--rounds",
            "2",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("particle-updates/s")
            && stdout.contains("cost per particle update at N = 200 against f64: 113 bits")
            && stdout.contains(", dd "),
        "{stdout}"
    );
    assert!(stdout.contains("best of 2 rounds"), "{stdout}");
    assert!(
        stdout.contains("2D: cost per particle update at N = 10082 against f64: 113 bits")
            && stdout.contains("pairs/s"),
        "{stdout}"
    );
    let (ok, _, stderr) = wbsph(&["bench", "--seconds", "-1"]);
    assert!(!ok && stderr.contains("--seconds"), "{stderr}");
    let (ok, _, stderr) = wbsph(&["bench", "--rounds", "0"]);
    assert!(!ok && stderr.contains("--rounds"), "{stderr}");
}

#[test]
fn planar_run_writes_solution_summary_and_snapshots() {
    let dir = scratch("planar");
    let (ok, stdout, stderr) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--particles",
        "10x8",
        "--jitter",
        "0.3",
        "--seed",
        "3",
        "--weights",
        "corrected",
        "--t-end",
        "1",
        "--snapshot-every",
        "0.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("80 particles (10x8 square, jitter 0.3"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(dir.join("solution.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x,y,z,h,u,v,qx,qy,H"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 80);
    for row in &rows {
        assert!((row[2] + row[3] - row[8]).abs() < 1e-15, "H = z + h");
        assert!(
            row[4].abs() < 1e-13 && row[5].abs() < 1e-13,
            "at rest: {row:?}"
        );
    }
    let s = summary(&dir);
    for key in [
        "case",
        "dimension",
        "max_abs_u",
        "relative_mass_change",
        "momentum_final",
        "row_residual_corrected",
        "wall_seconds",
        "loop_seconds",
        "setup_seconds",
        "diagnostics_seconds",
        "output_seconds",
        "threads",
    ] {
        assert!(s.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(s["dimension"], 2);
    assert_eq!(s["t_end"], 1.0);
    let pvd = std::fs::read_to_string(dir.join("snapshots.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 3, "{pvd}");
    let vtu = std::fs::read_to_string(dir.join("snapshot-00002.vtu")).unwrap();
    assert!(vtu.contains("NumberOfPoints=\"80\""), "{vtu}");
    for map in ["map_free_surface.png", "map_speed.png"] {
        let bytes = std::fs::read(dir.join(map)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 1000, "{map}");
    }
}

/// `--scheme sph` in the plane: the paper's source per axis keeps the lake at rest on a
/// lattice (max|u| ≤ 1e-13, the f64 bound) and says so in summary.json.
#[test]
fn planar_sph_scheme_runs() {
    let dir = scratch("planar-sph");
    let (ok, _, stderr) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--scheme",
        "sph",
        "--particles",
        "16x16",
        "--t-end",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let s = summary(&dir);
    assert_eq!(s["scheme"], "sph");
    let u = s["max_abs_u"].as_f64().unwrap();
    assert!(u <= 1e-13, "max|u| = {u}");
}

#[test]
fn planar_options_that_do_not_apply_are_named() {
    for (args, expected) in [
        (
            vec!["--scheme", "hr"],
            "--scheme = `hr`: planar cases run sph-hu",
        ),
        (
            vec!["--scheme", "sph-fwb"],
            "the others have no planar form yet",
        ),
        (vec!["--particles", "1x5"], "--particles"),
        (vec!["--particles", "abc"], "--particles"),
        (vec!["--volumes", "random", "--jitter", "0.1"], "--volumes"),
        (vec!["--checkpoint-every", "0"], "--checkpoint-every"),
        (vec!["--jitter", "0.7"], "jitter = 0.7"),
        (vec!["--cfl", "2"], "--cfl = `2`: must lie in (0, 1]"),
    ] {
        let mut all = vec!["run", "lake-at-rest-2d", "--t-end", "0.1"];
        all.extend(args.iter());
        let (ok, _, stderr) = wbsph(&all);
        assert!(!ok && stderr.contains(expected), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn planar_cloud_files_run_and_bad_ones_are_named() {
    let dir = scratch("cloud");
    std::fs::create_dir_all(&dir).unwrap();
    // A 6 × 6 cloud of the walled 10 m square, volumes (10/6)².
    let mut text = String::from("x,y,volume\n");
    for j in 0..6 {
        for i in 0..6 {
            let (x, y) = (
                (i as f64 + 0.5 + 0.1 * ((i + j) % 3) as f64) * 10.0 / 6.0,
                (j as f64 + 0.5) * 10.0 / 6.0,
            );
            text.push_str(&format!("{x},{y},{}\n", 100.0 / 36.0));
        }
    }
    let cloud = dir.join("cloud.csv");
    std::fs::write(&cloud, text).unwrap();
    let out = dir.join("run");
    let (ok, stdout, stderr) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--cloud",
        cloud.to_str().unwrap(),
        "--weights",
        "corrected",
        "--t-end",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("36 particles (from"), "{stdout}");
    assert!(summary(&out)["max_abs_u"].as_f64().unwrap() < 1e-13);
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "x,y,volume\n1,2,0.1\n3,abc,0.1\n").unwrap();
    let (ok, _, stderr) = wbsph(&["run", "lake-at-rest-2d", "--cloud", bad.to_str().unwrap()]);
    assert!(!ok && stderr.contains("line 3: y = `abc`"), "{stderr}");
    let outside = dir.join("outside.csv");
    std::fs::write(&outside, "x,y,volume\n1,2,0.1\n11,2,0.1\n").unwrap();
    let (ok, _, stderr) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--cloud",
        outside.to_str().unwrap(),
    ]);
    assert!(!ok && stderr.contains("particle 1 at (11, 2)"), "{stderr}");
    let (ok, _, stderr) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--cloud",
        "/nonexistent/cloud.csv",
    ]);
    assert!(
        !ok && stderr.contains("cannot read the cloud file"),
        "{stderr}"
    );
    let (ok, _, stderr) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--cloud",
        cloud.to_str().unwrap(),
        "--jitter",
        "0.1",
    ]);
    assert!(!ok && stderr.contains("--jitter"), "{stderr}");
    let (ok, _, stderr) = wbsph(&["run", "g3", "--cloud", cloud.to_str().unwrap()]);
    assert!(!ok && stderr.contains("--cloud"), "{stderr}");
}

/// Voronoi volumes on a planar cloud (they tile the square: mass = Σ ω h with H = 1 over the
/// case's bottom), the channel's 1D error norms, and the radial dam break's errors against
/// its reference, each in summary.json.
#[test]
fn planar_voronoi_channel_and_radial_runs() {
    let dir = scratch("planar-more");
    let voronoi = dir.join("voronoi");
    let (ok, _, stderr) = wbsph(&[
        "run",
        "lake-at-rest-2d",
        "--particles",
        "12x12",
        "--jitter",
        "0.3",
        "--volumes",
        "voronoi",
        "--weights",
        "corrected",
        "--t-end",
        "0.5",
        "--out",
        voronoi.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let s = summary(&voronoi);
    assert_eq!(s["volumes"], "voronoi");
    assert!(s["max_abs_u"].as_f64().unwrap() < 1e-13, "{s}");
    let (ok, _, stderr) = wbsph(&["run", "lake-at-rest-2d", "--volumes", "random"]);
    assert!(
        !ok && stderr.contains("unknown planar volumes `random`"),
        "{stderr}"
    );
    let channel = dir.join("channel");
    let (ok, _, stderr) = wbsph(&[
        "run",
        "channel-g3-2d",
        "--particles",
        "50x2",
        "--t-end",
        "5",
        "--out",
        channel.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let s = summary(&channel);
    assert_eq!(s["smoothing_ratio"], 0.7);
    assert!(s["discharge_l2"].as_f64().unwrap() > 0.0, "{s}");
    let radial = dir.join("radial");
    let (ok, _, stderr) = wbsph(&[
        "run",
        "radial-dam-break",
        "--particles",
        "20",
        "--t-end",
        "0.05",
        "--out",
        radial.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let s = summary(&radial);
    let l1 = s["depth_l1"].as_f64().unwrap();
    assert!(l1 > 0.0 && l1 < 1.0, "{s}");
}

/// A planar run interrupted (as Ctrl-C would) and resumed ends bit for bit where the
/// uninterrupted one does, snapshots continued; checkpoints do not change a bit.
#[test]
fn planar_resume_is_bit_for_bit() {
    let full = scratch("planar-full");
    let part = scratch("planar-part");
    let common = [
        "run",
        "lake-at-rest-2d",
        "--scheme",
        "sph",
        "--particles",
        "12x10",
        "--jitter",
        "0.3",
        "--seed",
        "5",
        "--weights",
        "corrected",
        "--integrator",
        "ssp-rk2",
        "--t-end",
        "2",
        "--snapshot-every",
        "1",
        "--checkpoint-every",
        "0.5",
    ];
    let with_out = |dir: &std::path::Path, extra: &[&str]| {
        let mut all: Vec<&str> = common.to_vec();
        all.extend(["--out", dir.to_str().unwrap()]);
        all.extend(extra);
        wbsph(&all)
    };
    let (ok, _, stderr) = with_out(&full, &[]);
    assert!(ok, "{stderr}");
    let (ok, _, stderr) = with_out(&part, &["--interrupt-after-steps", "10"]);
    assert!(!ok && stderr.contains("checkpoint"), "{stderr}");
    assert!(part.join("checkpoint.json").exists());
    // The resumed run must start from the saved state: the same checkpoint with one depth
    // changed ends elsewhere.
    let edited = scratch("planar-edited");
    std::fs::create_dir_all(&edited).unwrap();
    let mut document: serde_json::Value =
        serde_json::from_slice(&std::fs::read(part.join("checkpoint.json")).unwrap()).unwrap();
    assert_eq!(
        document["run"]["scheme"], "sph",
        "the checkpoint keeps the scheme"
    );
    let h0: f64 = document["state"]["h"][0].as_str().unwrap().parse().unwrap();
    document["state"]["h"][0] = serde_json::Value::String((h0 + 1e-3).to_string());
    std::fs::write(edited.join("checkpoint.json"), document.to_string()).unwrap();
    let (ok, _, stderr) = wbsph(&["resume", edited.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{stderr}");
    assert!(
        std::fs::read(edited.join("solution.csv")).unwrap()
            != std::fs::read(full.join("solution.csv")).unwrap(),
        "the resumed run ignored its saved state"
    );
    let (ok, _, stderr) = wbsph(&["resume", part.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{stderr}");
    for file in ["solution.csv", "snapshot-00002.vtu", "snapshots.pvd"] {
        let a = std::fs::read(full.join(file)).unwrap();
        let b = std::fs::read(part.join(file)).unwrap();
        assert!(a == b, "{file} differs after resume");
    }
    let plain = scratch("planar-plain");
    let mut all: Vec<&str> = common[..common.len() - 2].to_vec();
    all.extend(["--out", plain.to_str().unwrap()]);
    let (ok, _, stderr) = wbsph(&all);
    assert!(ok, "{stderr}");
    assert!(
        std::fs::read(plain.join("solution.csv")).unwrap()
            == std::fs::read(full.join("solution.csv")).unwrap(),
        "checkpoints changed the run"
    );
}
