//! `wbsph`: runs the well-balanced hybrid SPH scheme on the paper's cases, at any precision,
//! and reproduces the paper's table and figures (`wbsph_cli::command`).

fn main() -> std::process::ExitCode {
    wbsph_cli::command::main()
}
