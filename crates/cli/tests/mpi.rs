//! `mpirun -n R wbsph run …` (the feature `mpi`): the outputs of planar runs shared by R
//! processes are the one-process run's bit for bit; a checkpoint taken on 3 processes
//! resumes on 2 to the same bits; a run that cannot be shared, or a process killed mid-run,
//! stops every process within seconds with a named error and no output. Run by
//! `scripts/test` (which builds the feature) when `mpirun` is there.
#![cfg(feature = "mpi")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wbsph-mpi-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `mpirun --oversubscribe`, allowed to run as root (CI runs as root; Open MPI refuses it
/// unless told).
fn mpirun_command() -> Command {
    let mut command = Command::new("mpirun");
    command.arg("--oversubscribe");
    command.env("OMPI_ALLOW_RUN_AS_ROOT", "1");
    command.env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    command
}

/// `wbsph` on `processes` processes.
fn mpirun(processes: usize) -> Command {
    let mut command = mpirun_command();
    command.args(["-n", &processes.to_string()]);
    command.arg(env!("CARGO_BIN_EXE_wbsph"));
    command
}

/// `wbsph ARGS --out DIR` on `processes` processes (1: without mpirun).
fn run(processes: usize, args: &[&str], dir: &Path) -> Output {
    let mut command = if processes == 1 {
        Command::new(env!("CARGO_BIN_EXE_wbsph"))
    } else {
        mpirun(processes)
    };
    command.args(args).arg("--quiet").arg("--out").arg(dir);
    let output = command.output().expect("runs");
    assert!(
        output.status.success(),
        "{processes} processes, {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// The summary without its wall times and the processes' traffic.
fn summary_numbers(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary");
    let mut summary: serde_json::Value = serde_json::from_str(&text).expect("json");
    let object = summary.as_object_mut().expect("an object");
    for key in [
        "wall_seconds",
        "loop_seconds",
        "setup_seconds",
        "diagnostics_seconds",
        "output_seconds",
        "processes",
    ] {
        object.remove(key);
    }
    summary
}

fn assert_same_outputs(alone: &Path, shared: &Path, label: &str) {
    for file in ["solution.csv", "gauges.csv"] {
        let a = std::fs::read(alone.join(file));
        let b = std::fs::read(shared.join(file));
        match (a, b) {
            (Ok(a), Ok(b)) => assert!(a == b, "{label}: {file} differs"),
            (Err(_), Err(_)) => {}
            _ => panic!("{label}: {file} written by one run only"),
        }
    }
    assert_eq!(
        summary_numbers(alone),
        summary_numbers(shared),
        "{label}: summary"
    );
}

fn same_bits(name: &str, args: &[&str], sizes: &[usize]) {
    let alone = out_dir(&format!("{name}-1"));
    run(1, args, &alone);
    for &r in sizes {
        let shared = out_dir(&format!("{name}-{r}"));
        run(r, args, &shared);
        assert_same_outputs(&alone, &shared, &format!("{name} on {r} processes"));
        let text = std::fs::read_to_string(shared.join("summary.json")).unwrap();
        let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
        let processes = &summary["processes"];
        assert_eq!(processes["count"], r, "{name}: {processes}");
        assert!(
            processes["halo_bytes_per_stage"].as_u64().unwrap() > 0,
            "{processes}"
        );
    }
}

#[test]
fn lake_with_islands_jittered_corrected_f64_and_113_bits() {
    let base: Vec<&str> = "run lake-islands-2d --scheme sph-hr --particles 24x24 --jitter 0.3 \
                           --seed 7 --weights corrected"
        .split_whitespace()
        .collect();
    let f64_args = [&base[..], &["--t-end", "0.5"]].concat();
    same_bits("islands", &f64_args, &[2, 3, 4]);
    let mp_args = [&base[..], &["--t-end", "0.05", "--precision", "mp113"]].concat();
    same_bits("islands-mp", &mp_args, &[3]);
}

#[test]
fn valley_dam_break_sph_hr2_with_maxima_and_gauges() {
    let case = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/cases/valley-dam-break-2d.toml"
    );
    same_bits("valley", &["run", case, "--t-end", "0.5"], &[2, 3]);
}

#[test]
fn radial_dam_break_and_threads_inside_processes() {
    let args = [
        "run",
        "radial-dam-break",
        "--particles",
        "60",
        "--threads",
        "2",
    ];
    same_bits("radial", &args, &[2, 4]);
}

#[test]
fn checkpoint_on_three_processes_resumes_on_two() {
    let args = [
        "run",
        "perturbed-lake-2d",
        "--particles",
        "60x30",
        "--checkpoint-every",
        "0.15",
        "--interrupt-after-steps",
        "40",
        "--weights",
        "kernel",
        "--smoothing-ratio",
        "1.3",
    ];
    let resume = |processes: usize, dir: &Path| {
        let mut command = if processes == 1 {
            Command::new(env!("CARGO_BIN_EXE_wbsph"))
        } else {
            mpirun(processes)
        };
        let output = command
            .arg("resume")
            .arg(dir)
            .arg("--quiet")
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    };
    let alone = out_dir("resume-1");
    // Interrupted: the run stops with its checkpoint, not an error.
    let _ = Command::new(env!("CARGO_BIN_EXE_wbsph"))
        .args(args)
        .args(["--quiet", "--out"])
        .arg(&alone)
        .output()
        .unwrap();
    resume(1, &alone);
    let shared = out_dir("resume-3-2");
    let _ = mpirun(3)
        .args(args)
        .args(["--quiet", "--out"])
        .arg(&shared)
        .output()
        .unwrap();
    assert!(
        shared.join("checkpoint.json").exists(),
        "the 3-process run left its checkpoint"
    );
    resume(2, &shared);
    assert_same_outputs(&alone, &shared, "checkpoint on 3, resumed on 2");
}

/// `command --quiet --out DIR`, started with its output captured.
fn spawn(mut command: Command, dir: &Path) -> std::process::Child {
    command.args(["--quiet", "--out"]).arg(dir);
    command.stdout(Stdio::piped()).stderr(Stdio::piped());
    command.spawn().expect("mpirun starts")
}

/// Waits for `child` at most `limit`; kills it and fails past that.
fn wait_within(mut child: std::process::Child, limit: Duration, label: &str) -> Output {
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{label}: still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Waits for the failing run `child` at most `limit`: it must end in error without writing
/// `DIR/solution.csv`. Returns what it printed on stderr.
fn failed_within(child: std::process::Child, dir: &Path, limit: Duration, label: &str) -> String {
    let output = wait_within(child, limit, label);
    assert!(!output.status.success(), "{label}: the run must fail");
    assert!(!dir.join("solution.csv").exists(), "{label}: no output");
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn too_many_processes_stop_every_process_with_a_named_error() {
    let dir = out_dir("too-many");
    let mut command = mpirun(3);
    command.args([
        "run",
        "lake-at-rest-2d",
        "--particles",
        "6x6",
        "--t-end",
        "0.1",
    ]);
    let child = spawn(command, &dir);
    let stderr = failed_within(child, &dir, Duration::from_secs(30), "too many processes");
    assert!(stderr.contains("3 processes for 36 particles"), "{stderr}");
}

/// A process killed mid-run: mpirun stops the others and exits with an error within 10 s.
#[test]
fn a_killed_process_stops_every_process_within_ten_seconds() {
    let dir = out_dir("killed");
    let mut command = mpirun(2);
    command.args([
        "run",
        "radial-dam-break",
        "--particles",
        "200",
        "--t-end",
        "1000",
    ]);
    let child = spawn(command, &dir);
    // Let both processes reach the time loop, then kill one of them (the newest wbsph).
    std::thread::sleep(Duration::from_secs(4));
    let pids = Command::new("pgrep")
        .args([
            "-n",
            "-f",
            "wbsph run radial-dam-break --particles 200 --t-end 1000",
        ])
        .output()
        .unwrap();
    let pid = String::from_utf8_lossy(&pids.stdout).trim().to_owned();
    assert!(!pid.is_empty(), "a wbsph process to kill");
    let killed = Instant::now();
    Command::new("kill").args(["-9", &pid]).status().unwrap();
    let stderr = failed_within(child, &dir, Duration::from_secs(10), "a killed process");
    assert!(killed.elapsed() < Duration::from_secs(10));
    assert!(
        stderr.contains("signal") || stderr.contains("killed") || stderr.contains("exited"),
        "{stderr}"
    );
}

/// An error one process meets alone (here: its case file is missing, as on a node that
/// cannot read it; mpirun's `:` gives each process its own arguments) stops every process
/// within seconds, the error named by its process, and nothing is written.
#[test]
fn an_error_on_one_process_stops_every_process() {
    let dir = out_dir("one-fails");
    let case = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/cases/valley-dam-break-2d.toml"
    );
    let missing = dir.with_extension("missing-case.toml");
    let bin = env!("CARGO_BIN_EXE_wbsph");
    let mut command = mpirun_command();
    command.args(["-n", "1", bin, "run", case, "--quiet", "--out"]);
    command
        .arg(&dir)
        .args([":", "-n", "1", bin, "run"])
        .arg(&missing);
    let child = spawn(command, &dir);
    let stderr = failed_within(child, &dir, Duration::from_secs(30), "one process failing");
    assert!(stderr.contains("process 1 of 2"), "{stderr}");
    assert!(stderr.contains("missing-case.toml"), "{stderr}");
}
