use std::path::PathBuf;
use thiserror::Error;
use wbsph::swe::{ModelError, SimulationError};

/// Everything the tool reports as an error (never as a panic).
#[derive(Debug, Error)]
pub enum CliError {
    /// A command-line option with an invalid value.
    #[error("option --{option} = `{value}`: {reason}")]
    Option {
        /// Option name without dashes.
        option: &'static str,
        /// The value given.
        value: String,
        /// What is wrong.
        reason: String,
    },
    /// The model or initial state is invalid.
    #[error("{0}")]
    Model(#[from] ModelError),
    /// The run failed.
    #[error("{0}")]
    Simulation(#[from] SimulationError),
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A case file or one of its tables is invalid (the message names file, line, value).
    #[error("{0}")]
    Case(String),
    /// The run was interrupted (Ctrl-C) after writing a checkpoint.
    #[error("interrupted at step {steps}, t = {time}; checkpoint written to {}: continue with `wbsph resume {}`", checkpoint.display(), checkpoint.parent().map(|d| d.display().to_string()).unwrap_or_default())]
    Interrupted {
        /// Time reached.
        time: String,
        /// Steps taken.
        steps: u64,
        /// The checkpoint file.
        checkpoint: PathBuf,
    },
    /// A plot could not be drawn (its file and why).
    #[error(transparent)]
    Plot(#[from] wbsph_plot::PlotError),
}

impl CliError {
    /// An invalid option value.
    pub fn option(option: &'static str, value: &str, reason: &str) -> Self {
        CliError::Option {
            option,
            value: value.to_owned(),
            reason: reason.to_owned(),
        }
    }
}
