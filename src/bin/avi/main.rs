//! `avi`: the headless runner. `avi run`, `avi plan`, `avi scen`, `avi sweep`,
//! `avi suite`, `avi completions`; `avi --help` and `avi <command> --help` list
//! every option. The command line is declared with clap (derive) here and in
//! each command's module; bad options exit 2 with clap's message, bad input
//! files exit 2 with one line naming what is wrong, and runs that fail (a
//! planner finding no path, an output file that cannot be written) exit 1.

#[cfg(not(target_arch = "wasm32"))]
mod help;
#[cfg(not(target_arch = "wasm32"))]
mod plan;
#[cfg(not(target_arch = "wasm32"))]
mod report;
#[cfg(not(target_arch = "wasm32"))]
mod run;
#[cfg(not(target_arch = "wasm32"))]
mod scen;
#[cfg(not(target_arch = "wasm32"))]
mod suite;
#[cfg(not(target_arch = "wasm32"))]
mod sweep;

/// The runner is native only: its wasm32 build (which `cargo clippy --target
/// wasm32-unknown-unknown --all-targets` makes) says so and stops.
#[cfg(target_arch = "wasm32")]
fn main() {
    eprintln!("avi: the runner runs natively only");
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(not(target_arch = "wasm32"))]
mod cli {
    use crate::{plan, run, scen, suite, sweep};
    use avi_playground::formats::scenario::{DirSource, Scenario};
    use clap::{CommandFactory, Parser, Subcommand};
    use std::path::{Path, PathBuf};
    use std::process::ExitCode;

    /// The headless runner of the adaptive virtual impedance playground:
    /// runs scenes, plans paths, checks the planners against the Moving AI
    /// benchmarks and sweeps parameters.
    #[derive(Parser)]
    #[command(name = "avi", version, propagate_version = true, allow_negative_numbers = true)]
    struct Cli {
        #[command(subcommand)]
        command: Command,
    }

    #[derive(Subcommand)]
    enum Command {
        /// Runs one scenario file and prints each robot's metrics.
        Run(run::RunArgs),
        /// Plans one path on a map (a scenario, a Moving AI .map or a ROS .yaml).
        Plan(plan::PlanArgs),
        /// Checks a planner against a Moving AI scenario (.scen) file's published optimal lengths.
        Scen(scen::ScenArgs),
        /// Runs scenes x controllers x seeds x parameter values x variants on every core.
        Sweep(Box<sweep::SweepArgs>),
        /// The generalisation suite: generates its scenes, summarizes a sweep of them per family.
        #[command(subcommand)]
        Suite(suite::SuiteCommand),
        /// Prints a shell completion script, e.g. `avi completions bash > /etc/bash_completion.d/avi`.
        Completions {
            /// The shell.
            shell: clap_complete::Shell,
        },
    }

    /// A failure: exit code and one line for stderr.
    pub struct Fail(pub u8, pub String);

    /// A failure of the input (exit code 2).
    pub fn bad(msg: impl Into<String>) -> Fail {
        Fail(2, msg.into())
    }

    /// Parses the command line and runs the command; clap prints its own
    /// errors (exit 2) and help (exit 0).
    pub fn main() -> ExitCode {
        std::panic::set_hook(Box::new(|info| {
            let msg = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned());
            let msg = msg.unwrap_or_else(|| "panic".into());
            // A reader that stopped reading (`avi run --json | head`).
            if msg.starts_with("failed printing to stdout")
                && (msg.contains("os error 32") || msg.contains("Broken pipe"))
            {
                end_for_closed_pipe();
            }
            eprintln!("avi: internal error: {msg} (please report it)");
        }));
        let cli = Cli::parse();
        let result = match cli.command {
            Command::Run(a) => run::run(&a),
            Command::Plan(a) => plan::plan(&a),
            Command::Scen(a) => scen::scen(&a),
            Command::Sweep(a) => sweep::sweep(&a),
            Command::Suite(c) => suite::suite(&c),
            Command::Completions { shell } => {
                clap_complete::generate(shell, &mut Cli::command(), "avi", &mut std::io::stdout());
                Ok(())
            }
        };
        match result {
            Ok(()) => ExitCode::SUCCESS,
            Err(Fail(code, msg)) => {
                eprintln!("avi: {msg}");
                ExitCode::from(code)
            }
        }
    }

    /// Ends avi quietly when its stdout's reader stopped reading
    /// (`avi run --json | head`): not an error of avi's, so exit as a
    /// program killed by SIGPIPE would (128 + 13).
    pub fn end_for_closed_pipe() -> ! {
        std::process::exit(141)
    }

    /// The text of a file, or a failure naming it.
    pub fn read_text(path: &Path) -> Result<String, Fail> {
        std::fs::read_to_string(path).map_err(|e| bad(format!("{}: {e}", path.display())))
    }

    /// The folder a file is in (relative names resolve from it).
    pub fn dir_of(path: &Path) -> PathBuf {
        path.parent().map(Path::to_path_buf).unwrap_or_default()
    }

    /// A scenario file, its map files read from its folder.
    pub fn load_scenario(path: &Path) -> Result<Scenario, Fail> {
        let text = read_text(path)?;
        Scenario::from_json(&text, &DirSource(dir_of(path))).map_err(|e| bad(format!("{}: {e}", path.display())))
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn the_command_line_is_well_formed() {
            Cli::command().debug_assert();
        }
    }
}
