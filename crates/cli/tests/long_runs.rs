//! Long runs: checkpoints that resume bit for bit (f64 and 113 bits, interrupted twice),
//! Ctrl-C stopping cleanly with a checkpoint, snapshots and the time series, and a blow-up
//! that stops with a clear error and keeps the last good state.

use std::path::Path;
use std::process::{Command, Stdio};

mod common;
use common::{scratch, wbsph};

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut list = Vec::new();
    for sub in [dir.to_path_buf(), dir.join("snapshots")] {
        for entry in std::fs::read_dir(&sub).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if path.is_file() && (name.ends_with(".csv")) {
                list.push((name, std::fs::read(&path).unwrap()));
            }
        }
    }
    list.sort();
    list
}

/// A run interrupted twice and resumed gives the same files, byte for byte, as the
/// uninterrupted run: the checkpoint holds every digit, and a step depends on nothing else.
#[test]
fn interrupted_and_resumed_runs_are_bitwise_identical() {
    for precision in ["f64", "mp113"] {
        let full = scratch(&format!("full-{precision}"));
        let parts = scratch(&format!("parts-{precision}"));
        let common = [
            "run",
            "g3",
            "--particles",
            "50",
            "--t-end",
            "3",
            "--precision",
            precision,
            "--snapshot-every",
            "1",
            "--series-every",
            "7",
            "--checkpoint-every",
            "2",
            "--quiet",
        ];
        let (ok, err) = wbsph(&[&common[..], &["--out", full.to_str().unwrap()]].concat());
        assert!(ok, "{err}");
        let (ok, err) = wbsph(
            &[
                &common[..],
                &[
                    "--out",
                    parts.to_str().unwrap(),
                    "--interrupt-after-steps",
                    "30",
                ],
            ]
            .concat(),
        );
        assert!(
            !ok && err.contains("interrupted at step 30") && err.contains("wbsph resume"),
            "{err}"
        );
        let (ok, err) = wbsph(&[
            "resume",
            parts.to_str().unwrap(),
            "--quiet",
            "--interrupt-after-steps",
            "25",
        ]);
        assert!(!ok && err.contains("interrupted at step 55"), "{err}");
        let (ok, err) = wbsph(&["resume", parts.to_str().unwrap(), "--quiet"]);
        assert!(ok, "{err}");
        let (a, b) = (files(&full), files(&parts));
        assert_eq!(
            a.iter().map(|f| &f.0).collect::<Vec<_>>(),
            b.iter().map(|f| &f.0).collect::<Vec<_>>()
        );
        for ((name, x), (_, y)) in a.iter().zip(&b) {
            assert!(x == y, "{precision}: {name} differs");
        }
        assert!(
            a.iter().any(|f| f.0 == "series.csv") && a.iter().any(|f| f.0 == "snapshot_0002.csv")
        );
    }
}

/// SIGINT (Ctrl-C) during a long run: the loop writes a checkpoint and stops with a message
/// saying how to continue; the run resumes from it.
#[test]
fn ctrl_c_stops_cleanly_with_a_checkpoint() {
    let dir = scratch("sigint");
    let child = Command::new(env!("CARGO_BIN_EXE_wbsph"))
        .args([
            "run",
            "g3",
            "--particles",
            "4000",
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("interrupted at step"),
        "{stderr}"
    );
    let checkpoint: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("checkpoint.json")).unwrap()).unwrap();
    let t: f64 = checkpoint["state"]["time"]
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    assert!(t > 0.0 && t < 600.0);
    assert_eq!(checkpoint["state"]["h"].as_array().unwrap().len(), 4000);
    let until = format!("{}", t + 0.05);
    let (ok, err) = wbsph(&[
        "resume",
        dir.to_str().unwrap(),
        "--t-end",
        &until,
        "--quiet",
    ]);
    assert!(ok, "{err}");
    let (ok, err) = wbsph(&[
        "resume",
        dir.to_str().unwrap(),
        "--t-end",
        "0.001",
        "--quiet",
    ]);
    assert!(
        !ok && err.contains("must be after the time reached"),
        "{err}"
    );
}

/// Two streams moving apart at 10 m/s with Roe's flux: the depth goes negative. The run
/// stops naming step, time and particle, writes the last good state, keeps the snapshots.
#[test]
fn a_blow_up_stops_with_the_last_good_state() {
    let dir = scratch("blowup");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("streams.csv"),
        "x,h,u\n0,1,-10\n0.49,1,-10\n0.51,1,10\n1,1,10\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("case.toml"),
        "t_end = 0.02\nflux = \"roe\"\n[domain]\na = 0\nb = 1\n[particles]\ncount = 50\n[topography]\nprofile = \"flat\"\nlevel = 0\n\
         [initial]\nkind = \"table\"\nfile = \"streams.csv\"\n[boundary]\nleft = { kind = \"transmissive\" }\nright = { kind = \"transmissive\" }\n\
         [output]\nsnapshot_every = 0.0005\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (ok, err) = wbsph(&[
        "run",
        dir.join("case.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        !ok && err.contains("blow-up at step")
            && err.contains("t = ")
            && err.contains("particle")
            && err.contains("negative depth"),
        "{err}"
    );
    let last = std::fs::read_to_string(out.join("last_good_state.csv")).unwrap();
    assert!(last
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap() >= 0.0));
    assert!(
        out.join("snapshots/snapshot_0000.csv").exists(),
        "snapshots before the blow-up are kept"
    );
    assert!(
        !out.join("solution.csv").exists(),
        "no solution from a failed run"
    );
}

/// `--threads 2` and `--threads 3` run the SPH evaluation (blocks of 2048 particles) and,
/// from 32 768 particles, the update in parallel, and write the same files, byte for byte,
/// as one thread: in f64 with 40 000 particles (20 blocks, parallel update) and at 113
/// bits with 5 000 (3 blocks). Reproducibility for precision studies. The summary records
/// the threads used.
#[test]
fn threads_do_not_change_the_results() {
    for (precision, particles) in [("f64", "40000"), ("mp113", "5000")] {
        let common = [
            "run",
            "g2",
            "--particles",
            particles,
            "--t-end",
            "0.05",
            "--precision",
            precision,
            "--quiet",
            "--parallel-min-pairs",
            "1",
        ];
        let mut solutions = Vec::new();
        for threads in ["1", "2", "3"] {
            let out = scratch(&format!("threads{threads}-{precision}"));
            let args = ["--out", out.to_str().unwrap(), "--threads", threads];
            let (ok, err) = wbsph(&[&common[..], &args].concat());
            assert!(ok, "{err}");
            solutions.push(std::fs::read(out.join("solution.csv")).unwrap());
            let summary: serde_json::Value =
                serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
            assert_eq!(summary["threads"].to_string(), threads, "threads recorded");
        }
        assert!(
            solutions[0] == solutions[1] && solutions[0] == solutions[2],
            "{precision}: threads changed the result"
        );
    }
}

/// Checkpoints and the series never change the trajectory: for the paper's scheme and
/// sph-fwb, in f64 and at 113 bits, run A (no side outputs), run B (checkpoints every 2 s,
/// a series row every 10 steps) and run C (B interrupted twice and resumed) write the same
/// `solution.csv`, byte for byte. A checkpoint that shortened a step to land on t = 2 would
/// make B differ from A.
#[test]
fn checkpoints_and_series_never_change_the_trajectory() {
    for precision in ["f64", "mp113"] {
        for scheme in ["sph", "sph-fwb"] {
            let tag = format!("{scheme}-{precision}");
            let [a, b, c] = ["plain", "outputs", "resumed"].map(|k| scratch(&format!("{k}-{tag}")));
            let common = [
                "run",
                "g3",
                "--particles",
                "50",
                "--t-end",
                "5",
                "--precision",
                precision,
                "--scheme",
                scheme,
                "--quiet",
            ];
            let outputs = ["--checkpoint-every", "2", "--series-every", "10"];
            let (ok, err) = wbsph(&[&common[..], &["--out", a.to_str().unwrap()]].concat());
            assert!(ok, "{err}");
            let (ok, err) =
                wbsph(&[&common[..], &outputs, &["--out", b.to_str().unwrap()]].concat());
            assert!(ok, "{err}");
            let interrupt = ["--interrupt-after-steps", "40"];
            let (ok, err) = wbsph(
                &[
                    &common[..],
                    &outputs,
                    &interrupt,
                    &["--out", c.to_str().unwrap()],
                ]
                .concat(),
            );
            assert!(
                !ok && err.contains("interrupted at step 40"),
                "{tag}: {err}"
            );
            let (ok, err) =
                wbsph(&[&["resume", c.to_str().unwrap(), "--quiet"][..], &interrupt].concat());
            assert!(
                !ok && err.contains("interrupted at step 80"),
                "{tag}: {err}"
            );
            let (ok, err) = wbsph(&["resume", c.to_str().unwrap(), "--quiet"]);
            assert!(ok, "{tag}: {err}");
            let read = |d: &std::path::Path| std::fs::read(d.join("solution.csv")).unwrap();
            assert!(read(&a) == read(&b), "{tag}: checkpoints changed the run");
            assert!(read(&a) == read(&c), "{tag}: the resumed run differs");
            assert!(b.join("checkpoint.json").exists() && b.join("series.csv").exists());
        }
    }
}

/// Resuming a run that reached its end time says so and how to extend it (not an option the
/// user did not pass); `--t-end` extends it.
#[test]
fn resuming_a_complete_run_says_how_to_extend_it() {
    let dir = scratch("complete");
    let d = dir.to_str().unwrap();
    let (ok, err) = wbsph(&[
        "run",
        "g3",
        "--particles",
        "40",
        "--t-end",
        "1",
        "--checkpoint-every",
        "1",
        "--quiet",
        "--out",
        d,
    ]);
    assert!(ok, "{err}");
    let (ok, err) = wbsph(&["resume", d, "--quiet"]);
    assert!(!ok, "a complete run resumed");
    assert!(
        err.contains("is complete") && err.contains("--t-end T") && !err.contains("option"),
        "{err}"
    );
    let (ok, err) = wbsph(&["resume", d, "--quiet", "--t-end", "2"]);
    assert!(ok, "{err}");
}
