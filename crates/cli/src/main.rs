//! `slither`: argument parsing and wiring only; the work lives in the crates.

mod commands;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Hierarchical RL navigation of a simulated COBRA snake robot.
#[derive(Parser)]
#[command(name = "slither", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The main job: what the system can do so far, run end to end.
    Demo {
        /// Random seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output directory.
        #[arg(long, default_value = "slither-out")]
        out: PathBuf,
    },
    /// Open-loop gaits: CoM trajectory and joint plots.
    Gait {
        /// sidewind, turn-left or turn-right.
        #[arg(long, default_value = "sidewind")]
        preset: String,
        /// Any 7 CPG parameters instead of a preset:
        /// R_yaw,R_pitch,omega,lag_yaw,lag_pitch,offset_yaw,offset_pitch (rad, rad/tick).
        #[arg(long, value_delimiter = ',', num_args = 7, allow_hyphen_values = true)]
        params: Option<Vec<f64>>,
        /// Duration of the gait, s.
        #[arg(long, default_value_t = 20.0)]
        seconds: f64,
        /// Output directory.
        #[arg(long, default_value = "slither-out/gait")]
        out: PathBuf,
        /// Print one JSON object as the last line.
        #[arg(long)]
        json: bool,
        /// Instead: sweep amplitudes and lags at full ω and report the fastest gaits.
        #[arg(long)]
        sweep: bool,
    },
    /// Benchmarks (SPEC §7).
    Bench {
        /// What to time.
        what: BenchWhat,
        /// Print one JSON object as the last line.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum BenchWhat {
    /// Physics step time.
    Sim,
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo { seed, out } => commands::demo(seed, &out),
        Command::Gait { sweep: true, seconds, out, json, .. } => commands::gait_sweep(seconds, &out, json),
        Command::Gait { preset, params, seconds, out, json, .. } => commands::gait(&preset, params, seconds, &out, json),
        Command::Bench { what: BenchWhat::Sim, json } => commands::bench_sim(json),
    };
    if let Err(e) = result {
        eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
        std::process::exit(1);
    }
}
