//! The `washboard` command line: parses arguments, calls the library, maps errors to exit codes
//! (0 success, 2 bad scenario or arguments, 1 a run that failed).

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use washboard::runner::{self, RunOptions};
use washboard::sweep::{self, ProgressMode, Shard, SweepOptions};

/// Vehicle–road interaction: every passing vehicle leaves a permanent imprint on the road.
#[derive(Parser)]
#[command(name = "washboard", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write summary.json, CSV tables and SVG plots.
    Run {
        /// The scenario JSON file.
        file: PathBuf,
        /// Output folder [default: out/<name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a field, e.g. `--set speed=20 --set vehicle.front.suspension.damping=900`.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Continue an interrupted multipass run from its checkpoint in the output folder.
        #[arg(long)]
        resume: bool,
        /// Run even where the cost estimate exceeds its documented limit.
        #[arg(long)]
        force: bool,
        /// Accept profile files outside the scenario file's folder (refused by default).
        #[arg(long)]
        allow_outside_paths: bool,
    },
    /// Run every case of a sweep file into DIR/cases/<id>/ and tabulate them in DIR/sweep.csv.
    Sweep {
        /// The sweep JSON file.
        file: PathBuf,
        /// Sweep folder [default: out/<sweep file stem>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Cases run at once [default: the available cores].
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
        jobs: Option<u16>,
        /// Run every N-th case from I (0-based) and write no table [default: from
        /// SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT when set].
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Accept profile files outside the base scenario's folder (refused by default).
        #[arg(long)]
        allow_outside_paths: bool,
    },
    /// Build DIR/sweep.csv and DIR/sweep.svg from the case folders of a (sharded) sweep.
    Merge {
        /// The sweep folder.
        dir: PathBuf,
    },
    /// Validate a scenario and print its dimensionless groups.
    Check {
        /// The scenario JSON file.
        file: PathBuf,
        /// Override a field, as for `run`.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Accept a cost estimate above its documented limit, as for `run`.
        #[arg(long)]
        force: bool,
        /// Accept profile files outside the scenario file's folder (refused by default).
        #[arg(long)]
        allow_outside_paths: bool,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Run {
            file,
            out,
            set,
            resume,
            force,
            allow_outside_paths,
        } => runner::load_with(&file, &set, load(allow_outside_paths)).and_then(|scenario| {
            let options = RunOptions {
                out,
                resume,
                progress: std::io::stderr().is_terminal(),
                force,
            };
            let report = runner::run(&scenario, &options).map_err(|e| e.in_file(&file))?;
            for warning in &report.warnings {
                eprintln!("warning: {warning}");
            }
            // The end-of-run answer on stderr: the headline numbers before → after, why the
            // run stopped, the count of warnings, where the files are.
            if let Some(lines) = washboard::studies::console_lines(&report.summary) {
                for line in lines {
                    eprintln!("{}: {line}", scenario.name);
                }
                eprintln!("{}: files in {}", scenario.name, report.out_dir.display());
            }
            println!("{}", report.out_dir.join("summary.json").display());
            Ok(())
        }),
        Command::Sweep {
            file,
            out,
            jobs,
            shard,
            allow_outside_paths,
        } => sweep(
            &file,
            out,
            jobs,
            shard.as_deref(),
            load(allow_outside_paths),
        ),
        Command::Merge { dir } => sweep::merge(&dir).and_then(|(table, total)| {
            for warning in &table.warnings {
                eprintln!("warning: {warning}");
            }
            println!("{}", table.path.display());
            let missing = table.missing;
            if missing > 0 {
                return Err(washboard::Error::SweepIncomplete { missing, total });
            }
            Ok(())
        }),
        Command::Check {
            file,
            set,
            force,
            allow_outside_paths,
        } => runner::load_with(&file, &set, load(allow_outside_paths)).and_then(|scenario| {
            // The plan: whatever `run` would reject is rejected here, with the same message.
            let plan = runner::plan(&scenario, force).map_err(|e| e.in_file(&file))?;
            let groups = plan.groups.to_json();
            for warning in washboard::ignored::warnings(&scenario) {
                eprintln!("warning: {warning}");
            }
            println!(
                "{}: ok ({} study)\n{}",
                file.display(),
                scenario.study.kind(),
                serde_json::to_string_pretty(&groups).unwrap_or_default()
            );
            Ok(())
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// Which files a scenario may name, from `--allow-outside-paths`.
fn load(allow_outside_paths: bool) -> runner::LoadOptions {
    runner::LoadOptions {
        allow_outside_paths,
    }
}

/// `washboard sweep`: validate every case (exit 2, nothing written), run, report.
fn sweep(
    file: &std::path::Path,
    out: Option<PathBuf>,
    jobs: Option<u16>,
    shard: Option<&str>,
    options: runner::LoadOptions,
) -> Result<(), washboard::Error> {
    let shard = match shard {
        Some(text) => Some(Shard::parse(text)?),
        None => Shard::from_slurm(|name| std::env::var(name).ok())?,
    };
    let mut spec = sweep::spec::load(file)?;
    spec.load = options;
    let plan = sweep::plan(spec, out.as_deref())?;
    let options = SweepOptions {
        jobs: jobs.map(usize::from),
        shard,
        progress: ProgressMode::detect(),
    };
    let report = sweep::run(&plan, &options)?;
    match (&report.table, shard) {
        (Some(table), _) => {
            for warning in &table.warnings {
                eprintln!("warning: {warning}");
            }
            println!("{}", table.path.display());
        }
        (None, Some(s)) => println!(
            "shard {}/{}: {} of {} cases in {}; run `washboard merge {}` when every shard has finished",
            s.index,
            s.count,
            report.selected,
            report.total,
            report.dir.display(),
            report.dir.display()
        ),
        (None, None) => {}
    }
    if report.failed > 0 {
        return Err(washboard::Error::SweepFailed {
            failed: report.failed,
            selected: report.selected,
        });
    }
    // A requested column a finished case lacks: named, as `merge` does.
    if let Some((file, source)) = report.table.and_then(|t| t.unreadable) {
        return Err(washboard::Error::Scenario { file, source });
    }
    Ok(())
}
