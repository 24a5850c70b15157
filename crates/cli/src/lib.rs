//! The engine of the `wbsph` tool: case files, runs at any precision, outputs and the
//! reproduction of the paper, and the command line itself ([`command`]); the binary
//! (`src/main.rs`) only calls [`command::main`].

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Errors carry every value as full-precision text; they are built once, on the way out.
#![allow(clippy::result_large_err)]

/// `wbsph bench`: particle updates per second.
pub mod bench;
/// Case files and their CSV tables.
pub mod case_file;
/// The columns of a run's state: solution.csv, snapshots, VTU.
pub mod columns;
/// The command line: arguments and commands.
pub mod command;
/// The time loop with snapshots, series, checkpoints and Ctrl-C.
pub mod driver;
/// The tool's errors.
pub mod error;
/// A graded cloud's rule as text (`--graded`, `[particles.graded]`).
pub mod grading;
/// The options of one run, line or plane, and what a checkpoint stores of them.
pub mod options;
/// What a finished run leaves: rows, summaries, profiles, fields, their files.
pub mod outcome;
/// Files written whole or not at all.
pub mod output;
/// `--precision` and the dispatch onto float types.
pub mod precision;
/// The processes a run is shared by (MPI with the feature `mpi`).
pub mod processes;
/// `wbsph reproduce`: the paper's table and figures.
pub mod reproduce;
/// `--scheme`.
pub mod scheme;
/// Cases made concrete at a precision.
pub mod setup;
/// The sides of a planar run as given: kinds and (forced) conditions.
pub mod sides;
/// One run at one precision, scheme, flux and geometry.
pub mod simulate;
/// A running simulation behind one vtable.
pub mod stepper;
/// Rows of formatted fields in one buffer (a run's solution rows).
pub mod table;
/// Gauges and per-particle maxima over a run.
pub mod watch;
