//! The engine of the `wbsph` tool: case files, runs at any precision, outputs and the
//! reproduction of the paper. The binary (`src/main.rs`) is a thin command-line layer on it.

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Errors carry every value as full-precision text; they are built once, on the way out.
#![allow(clippy::result_large_err)]

/// `wbsph bench`: particle updates per second.
pub mod bench;
/// Case files and their CSV tables.
pub mod case_file;
/// The time loop with snapshots, series, checkpoints and Ctrl-C.
pub mod driver;
/// The tool's errors.
pub mod error;
/// Files written whole or not at all.
pub mod output;
/// Planar runs: options, the engine, files.
pub mod planar;
/// `--precision` and the dispatch onto float types.
pub mod precision;
/// `wbsph reproduce`: the paper's table and figures.
pub mod reproduce;
/// Files of a run and of an exact solution.
pub mod run;
/// `--scheme`.
pub mod scheme;
/// Cases made concrete at a precision.
pub mod setup;
/// One run: options, the engine, its summary.
pub mod simulate;
