//! `slither`: argument parsing and wiring only; the work lives in the crates.

mod commands;
mod figures;
mod learning;
mod navigation;

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

use slither_nav::WorldFlags;

/// Hierarchical RL navigation of a simulated COBRA snake robot.
#[derive(Parser)]
#[command(
    name = "slither",
    version = slither_nav::provenance::VERSION_LINE,
    about,
    arg_required_else_help = true,
    after_help = "Exit status: 0 success; 1 the robot did not reach the goal (navigate, demo); 2 bad input or any other error.\nWith --json, stdout holds exactly one JSON object; everything for people goes to stderr."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Image format of the line plots (gait, navigate --plots, training and compare curves);
    /// map figures and `slither figures` always write both.
    #[arg(long = "format", global = true, value_enum, default_value = "png")]
    figure_format: FigureFormat,
}

#[derive(Clone, Copy, ValueEnum)]
enum FigureFormat {
    Png,
    Svg,
}

/// The extension every line plot is written with (`--format`).
static FIGURE_EXT: std::sync::OnceLock<&'static str> = std::sync::OnceLock::new();

/// `dir/stem.png` or `dir/stem.svg`, as `--format` says.
pub fn figure_path(dir: &std::path::Path, stem: &str) -> PathBuf {
    dir.join(format!("{stem}.{}", FIGURE_EXT.get().copied().unwrap_or("png")))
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
        /// Policy file (default: the shipped policy).
        #[arg(long)]
        policy: Option<PathBuf>,
        /// Print the run's summary as one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Planner, navigator and world settings (TOML; see crates/nav/src/params.rs).
        #[arg(long)]
        params: Option<PathBuf>,
        #[command(flatten)]
        terrain: TerrainArg,
        #[command(flatten)]
        knowledge: KnowledgeArg,
        #[command(flatten)]
        cell: CellArg,
        #[command(flatten)]
        clutter: ClutterArg,
        #[command(flatten)]
        realism: RealismArg,
        #[command(flatten)]
        record: RecordArg,
    },
    /// Open-loop gaits: CoM trajectory and joint plots.
    Gait {
        /// sidewind, turn-left or turn-right.
        #[arg(long, default_value = "sidewind")]
        preset: String,
        /// Any 7 CPG parameters instead of a preset:
        /// R_yaw,R_pitch,omega,lag_yaw,lag_pitch,offset_yaw,offset_pitch (rad, rad/tick).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        params: Option<Vec<f64>>,
        /// Duration of the gait, s.
        #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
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
        #[command(flatten)]
        terrain: TerrainArg,
        #[command(flatten)]
        record: RecordArg,
    },
    /// The global plan alone: plan.png and plan.json.
    Plan {
        #[command(flatten)]
        target: Target,
        #[command(flatten)]
        cell: CellArg,
        #[command(flatten)]
        clutter: ClutterArg,
        /// Output directory.
        #[arg(long, default_value = "slither-out/plan")]
        out: PathBuf,
        /// Print the plan's summary as one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Planner and world settings (TOML; see crates/nav/src/params.rs).
        #[arg(long)]
        params: Option<PathBuf>,
    },
    /// Train the local-navigation policy (SPEC §4).
    Train {
        /// TOML config (defaults otherwise; the effective one is written to OUT/config.toml).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Method: rlpd (default: TD3 with the teacher's prior data), td3, ddpg, dagger, bc, dagger-td3bc.
        #[arg(long, visible_alias = "method")]
        algo: Option<slither_train::Method>,
        #[arg(long)]
        seed: Option<u64>,
        /// Wall-time budget, minutes (overrides the config).
        #[arg(long)]
        minutes: Option<f64>,
        #[arg(long, default_value = "slither-out/train")]
        out: PathBuf,
        /// Continue from the checkpoint in OUT.
        #[arg(long)]
        resume: bool,
    },
    /// Navigate a maze or a map with the hierarchical navigator (SPEC §6).
    Navigate {
        #[command(flatten)]
        target: Target,
        /// Policy file (default: the shipped policy).
        #[arg(long)]
        policy: Option<PathBuf>,
        #[arg(long, default_value = "slither-out/navigate")]
        out: PathBuf,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        world: WorldArgs,
        /// Also write run.gif (an animation of the run).
        #[arg(long)]
        gif: bool,
        /// Also plot the CoM path, joint angles and the CPG parameters the policy chose.
        #[arg(long)]
        plots: bool,
        #[command(flatten)]
        record: RecordArg,
    },
    /// Zero-shot evaluation over random mazes or map start/goal pairs; `--local` runs SPEC §4's local evaluation.
    Eval {
        #[arg(long)]
        local: bool,
        #[arg(long, default_value_t = 100)]
        episodes: usize,
        /// One maze size for every episode (square: N×N).
        #[arg(long, conflicts_with = "sizes", value_name = "NxN", value_parser = |s: &str| flag_value::<slither_plan::MazeSize>("--size", s))]
        size: Option<slither_plan::MazeSize>,
        /// Maze sizes A-B (square, uniform), default 4-8.
        #[arg(long, value_name = "A-B", value_parser = |s: &str| flag_value::<slither_plan::SideRange>("--sizes", s))]
        sizes: Option<slither_plan::SideRange>,
        /// Random start/goal pairs on this map instead of mazes.
        #[arg(long, conflicts_with_all = ["size", "sizes"])]
        map: Option<PathBuf>,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        policy: Option<PathBuf>,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        world: WorldArgs,
        /// Record each episode as ROS 2 topics into DIR/seed_N.mcap, N the episode seed (DIR is created).
        #[arg(long, value_name = "DIR", value_parser = parse_record)]
        record: Option<PathBuf>,
    },
    /// SPEC §10's evaluation suite: fixed tiers T0–T5 with their own seeds, a table per policy.
    Suite {
        /// Policy files, each run through the suite (default: the shipped policy).
        #[arg(long)]
        policy: Vec<PathBuf>,
        /// Tiers to run, comma-separated (default: all, T0 to T5).
        #[arg(long, value_name = "T0,T1,…", value_parser = |s: &str| flag_value::<TierList>("--tiers", s))]
        tiers: Option<TierList>,
        /// Print one JSON object as the last line.
        #[arg(long)]
        json: bool,
    },
    /// RL over CPG parameters vs RL in joint space, same algorithm and budget (paper Fig. 22).
    Compare {
        /// Training wall time per agent, minutes.
        #[arg(long, default_value_t = 30.0)]
        budget_minutes: f64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long, default_value = "slither-out/compare")]
        out: PathBuf,
        /// Evaluations per agent over the budget.
        #[arg(long, default_value_t = 20)]
        evaluations: usize,
        /// Goals per evaluation.
        #[arg(long, default_value_t = 50)]
        eval_episodes: usize,
        /// n of the n-step returns the TD3 agents learn from (1 = plain TD3;
        /// docs/compare was made with 3).
        #[arg(long, default_value_t = 1)]
        n_step: usize,
        /// The CPG agent: `shipped` (the shipped recipe, `slither train`'s
        /// default; its budget includes its own evaluations), `shipped-0.5hz`
        /// (the recipe shipped until 2026-12-24, at the paper's 0.5 Hz) or `td3`
        /// (the same TD3 as the joint-space agent: the paper's same-algorithm
        /// comparison).
        #[arg(long, default_value = "shipped")]
        cpg_agent: CpgAgent,
    },
    /// What training runs' networks do on the same states: the actor's actions and the critic's value of
    /// ω (from each run's resumable state.safetensors).
    Probe {
        /// Training output directories (each with config.toml and state.safetensors).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// States taken from each run's replay data (the same set for every run).
        #[arg(long, default_value_t = 500)]
        states_per_run: usize,
        /// Print one JSON object as the last line.
        #[arg(long)]
        json: bool,
    },
    /// Overlay the learning curves of several `slither train` runs (one run: redraw its learning curve).
    Curves {
        /// Training output directories (each with a metrics.csv), policy files with their
        /// NAME-metrics.csv beside them (e.g. policies/local-nav.safetensors), or CSV files.
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        #[arg(long, default_value = "slither-out/curves.png")]
        out: PathBuf,
        #[arg(long, default_value = "local navigation")]
        title: String,
    },
    /// Every figure group of the paper, remade with the policy: PNG + SVG + figures.json.
    Figures {
        #[arg(long, default_value = "docs/figures")]
        out: PathBuf,
        /// Policy file (default: the shipped policy).
        #[arg(long)]
        policy: Option<PathBuf>,
        /// The RL-CPG vs joint-space run to redraw (written by `slither compare`).
        #[arg(long, default_value = "docs/compare/compare.csv")]
        compare: PathBuf,
        /// Seed of the mazes.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// The robot model for other engines: MJCF (MuJoCo) or URDF, from the simulator config in use.
    Export {
        /// mjcf or urdf.
        format: ExportFormat,
        /// Write here instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Export the robot this policy was trained on (default: the shipped policy's).
        #[arg(long)]
        policy: Option<PathBuf>,
    },
    /// Benchmarks (SPEC §7); `bench compare --baseline OLD` runs one against another binary.
    Bench {
        /// What to time.
        what: BenchWhat,
        /// Print one JSON object as the last line.
        #[arg(long)]
        json: bool,
        /// For `compare`: the other binary, run in alternating rounds with this one.
        #[arg(long)]
        baseline: Option<PathBuf>,
        /// For `compare`: the benchmark both run.
        #[arg(long, value_enum, default_value = "all")]
        of: BenchWhat,
        /// For `compare`: rounds per binary.
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
        rounds: u32,
    },
}

/// The world settings of navigate and eval: walls, params file, ground.
#[derive(Args)]
pub struct WorldArgs {
    /// Height of the simulated walls, m (default 1.0, SPEC §5; a body that gets on top of a wall fails `over_wall`).
    #[arg(long, value_parser = parse_height, allow_hyphen_values = true)]
    pub wall_height: Option<f64>,
    /// Planner, navigator and world settings (TOML; see crates/nav/src/params.rs).
    #[arg(long)]
    pub params: Option<PathBuf>,
    #[command(flatten)]
    terrain: TerrainArg,
    #[command(flatten)]
    knowledge: KnowledgeArg,
    #[command(flatten)]
    cell: CellArg,
    #[command(flatten)]
    clutter: ClutterArg,
    #[command(flatten)]
    realism: RealismArg,
}

impl WorldArgs {
    fn flags(&self) -> WorldFlags {
        WorldFlags {
            wall_height_m: self.wall_height,
            cell_m: self.cell.cell,
            clutter_per_100m2: self.clutter.clutter,
            realism: self.realism.realism.clone(),
            terrain: self.terrain.terrain.clone(),
            knowledge: self.knowledge.knowledge,
        }
    }
}

/// `--record FILE.mcap`: the run as ROS 2 topics (SPEC §11.1).
#[derive(Args)]
struct RecordArg {
    /// Record the run as ROS 2 topics in an MCAP file, for Foxglove, RViz and `ros2 bag play`.
    #[arg(long, value_name = "FILE.mcap", value_parser = parse_record)]
    record: Option<PathBuf>,
}

/// A recording's path, whose folder must exist: checked before the run,
/// so that a long run does not end in a write error.
fn parse_record(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !folder.is_dir() {
        return Err(format!("the folder {} does not exist; create it or record elsewhere", folder.display()));
    }
    Ok(path)
}

/// Sensing errors and latency (SPEC §10).
#[derive(Args)]
struct RealismArg {
    /// `ideal`, `realistic` (IMU σ 0.05 m/s², bias 0.05, attitude σ 0.02 rad, position σ 0.05 m, 50 ms latency)
    /// or KEY=V,… (imu_noise, imu_bias, attitude_noise, position_noise, latency_ms); default: the policy's
    /// training task's (ideal for the shipped policy).
    #[arg(long, value_name = "SPEC", value_parser = parse_realism)]
    realism: Option<slither_task::Realism>,
}

fn parse_realism(s: &str) -> Result<slither_task::Realism, String> {
    let realism: slither_task::Realism = s.parse()?;
    realism.validate(slither_task::LocalNavConfig::default().decision_s)?;
    Ok(realism)
}

/// Rocks on the free floor (SPEC §10).
#[derive(Args)]
struct ClutterArg {
    /// Rocks per 100 m² of free floor (cylinders of radius 0.1–0.4 m, 1 m tall, seeded; none cut a route).
    #[arg(long, value_name = "D", value_parser = parse_clutter, allow_hyphen_values = true)]
    clutter: Option<f64>,
}

fn parse_clutter(s: &str) -> Result<f64, String> {
    let max = slither_nav::world::MAX_CLUTTER_PER_100M2;
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|d| d.is_finite() && (0.0..=max).contains(d))
        .ok_or_else(|| format!("expected 0 to {max} rocks per 100 m² of free floor, got '{s}'"))
}

/// The maze's cell size (SPEC §10).
#[derive(Args)]
struct CellArg {
    /// Side of a maze cell, m (default 3.0; the body is 1.8 m long): a confined maze below that.
    #[arg(long, value_name = "M", value_parser = parse_cell, allow_hyphen_values = true)]
    cell: Option<f64>,
}

/// What the robot knows before it moves (SPEC §9).
#[derive(Args)]
struct KnowledgeArg {
    /// `full` (the true map), `none` (only the world's bounds) or `stale:K` (a map wrong in K places);
    /// unless full, the robot maps with its range sensor as it goes and writes map_built.{yaml,pgm}.
    #[arg(long, value_parser = |s: &str| flag_value::<slither_nav::Knowledge>("--knowledge", s))]
    knowledge: Option<slither_nav::Knowledge>,
}

/// The ground (SPEC §8).
#[derive(Args)]
struct TerrainArg {
    /// Ground shape and friction: `flat`, `slope:DEG[:AZIMUTH_DEG]`, `rough:SIGMA_M[:WAVELENGTH_M]`,
    /// `patches:MU_MIN-MU_MAX`, joined by + (e.g. rough:0.03+patches:0.3-1.0); seeded by --seed.
    #[arg(long, value_parser = |s: &str| flag_value::<slither_sim::TerrainSpec>("--terrain", s))]
    terrain: Option<slither_sim::TerrainSpec>,
}

/// Where to plan or navigate: a maze or a map, start, goal, seed.
#[derive(Args)]
#[command(group = clap::ArgGroup::new("world").required(true).multiple(false).args(["maze", "map"]))]
pub struct Target {
    /// A random Kruskal maze of W×H cells (e.g. 8x8; sides 1 to 200).
    #[arg(long, value_name = "WxH")]
    pub maze: Option<slither_plan::MazeSize>,
    /// A ROS map_server YAML file.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Start x,y in metres (default: first cell's centre, or a random free point on a map).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub start: Option<(f64, f64)>,
    /// Goal x,y in metres (default: last cell's centre, or a random free point on a map).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub goal: Option<(f64, f64)>,
    /// Random seed (maze layout, random start/goal).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

impl Target {
    /// The start and goal given on the command line, which rocks keep clear of.
    pub fn given_ends(&self) -> Vec<(f64, f64)> {
        [self.start, self.goal].into_iter().flatten().collect()
    }
}

#[derive(Clone, Copy, PartialEq, ValueEnum)]
enum CpgAgent {
    /// The shipped recipe (rlpd).
    Shipped,
    /// The recipe shipped until 2026-12-24 (rlpd at 0.5 Hz).
    #[value(name = "shipped-0.5hz")]
    ShippedPaperRate,
    /// TD3, as the joint-space agent.
    Td3,
}

#[derive(Clone, Copy, ValueEnum)]
enum ExportFormat {
    /// MuJoCo's MJCF: bodies, free joint, hinges, motors, IMU site, ground plane.
    Mjcf,
    /// URDF: links, revolute joints, an IMU link (no free joint or ground in URDF).
    Urdf,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BenchWhat {
    /// Physics step time.
    Sim,
    /// Maze generation and A* time.
    Plan,
    /// Learner updates and env decisions per second.
    Learn,
    /// All three, as one JSON object (`sim`, `plan`, `learn`).
    All,
    /// One of them run by this binary and by `--baseline` in alternating rounds: each figure's ratio.
    Compare,
}

/// A wall height in metres: finite and > 0.
fn parse_height(s: &str) -> Result<f64, String> {
    s.trim().parse::<f64>().ok().filter(|h| h.is_finite() && *h > 0.0).ok_or_else(|| format!("expected a height in metres > 0, got '{s}'"))
}

fn parse_cell(s: &str) -> Result<f64, String> {
    let wall = slither_plan::MazeConfig::default().wall_thickness_m;
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|c| c.is_finite() && *c > wall)
        .ok_or_else(|| format!("expected a cell side in metres larger than the {wall} m walls, got '{s}'"))
}

/// Parses "x,y".
fn parse_point(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s.split_once(',').ok_or_else(|| format!("expected x,y in metres, got '{s}'"))?;
    let parse = |v: &str| v.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("'{v}' is not a finite number"));
    Ok((parse(a)?, parse(b)?))
}

/// Prose for people: stdout, or stderr when `json` is set, so that with
/// `--json` stdout holds exactly one JSON object (SPEC §7).
#[macro_export]
macro_rules! say {
    ($json:expr, $($arg:tt)*) => {
        if $json { eprintln!($($arg)*) } else { println!($($arg)*) }
    };
}

/// Progress on stderr: a bar on a terminal, each line printed otherwise.
pub struct Progress(Option<indicatif::ProgressBar>);

impl Progress {
    /// A bar of `len` steps, drawn with indicatif's `template`.
    pub fn new(len: u64, template: &str) -> Progress {
        let style = indicatif::ProgressStyle::with_template(template).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        Progress(std::io::IsTerminal::is_terminal(&std::io::stderr()).then(|| indicatif::ProgressBar::new(len).with_style(style)))
    }

    /// Moves to `position` (one step on for `None`) and shows `line`.
    pub fn show(&self, position: Option<u64>, line: String) {
        match &self.0 {
            Some(bar) => {
                position.map_or_else(|| bar.inc(1), |p| bar.set_position(p));
                bar.set_message(line);
            }
            None if !line.is_empty() => eprintln!("{line}"),
            None => {}
        }
    }
}

impl Progress {
    /// Runs `print` with the bar hidden, so its lines are not drawn over.
    pub fn suspend<R>(&self, print: impl FnOnce() -> R) -> R {
        match &self.0 {
            Some(bar) => bar.suspend(print),
            None => print(),
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}

/// A run whose robot did not reach the goal: exit status 1 (bad input is 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct NavigationFailed(pub String);

/// A flag's value parsed once, at the edge; its error names the flag.
fn flag_value<T: std::str::FromStr<Err: std::fmt::Display>>(flag: &str, text: &str) -> Result<T, String> {
    text.parse().map_err(|e| format!("{flag} expects {e}"))
}

/// `--tiers T0,T2`: one value holding the list (clap takes a `Vec` field
/// for a flag given many times).
#[derive(Clone, Debug)]
struct TierList(Vec<slither_nav::suite::Tier>);

impl std::str::FromStr for TierList {
    type Err = String;

    fn from_str(s: &str) -> Result<TierList, String> {
        slither_nav::suite::parse_tiers(s).map(TierList)
    }
}

/// The command line, or exit: help and version print, bad arguments are one
/// line and exit status 2.
fn parse() -> Cli {
    match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e)
            if matches!(
                e.kind(),
                clap::error::ErrorKind::DisplayHelp
                    | clap::error::ErrorKind::DisplayVersion
                    | clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            e.exit()
        }
        Err(e) => {
            // One line, as for every other bad input; `--help` has the rest.
            // The message is the text before clap's blank line and usage block.
            let text = e.render().to_string();
            let message: Vec<&str> = text.lines().take_while(|l| !l.trim().is_empty()).map(str::trim).collect();
            let message = if message.is_empty() { "bad arguments".to_string() } else { message.join(" ") };
            eprintln!("{message} (see 'slither --help')");
            std::process::exit(2);
        }
    }
}

fn main() {
    let cli = parse();
    FIGURE_EXT.get_or_init(|| match cli.figure_format {
        FigureFormat::Png => "png",
        FigureFormat::Svg => "svg",
    });
    let result = match cli.command {
        Command::Demo { seed, out, policy, json, params, terrain, knowledge, cell, clutter, realism, record } => {
            let flags = WorldFlags {
                cell_m: cell.cell,
                clutter_per_100m2: clutter.clutter,
                realism: realism.realism,
                terrain: terrain.terrain,
                knowledge: knowledge.knowledge,
                ..WorldFlags::default()
            };
            navigation::demo(seed, &out, policy.as_deref(), json, params.as_deref(), &flags, record.record.as_deref())
        }
        Command::Gait { sweep: true, seconds, out, json, .. } => commands::gait_sweep(seconds, &out, json),
        Command::Gait { preset, params, seconds, out, json, terrain, record, .. } => {
            commands::gait(&preset, params, seconds, &out, json, terrain.terrain, record.record.as_deref())
        }
        Command::Plan { target, out, json, params, cell, clutter } => {
            let flags = WorldFlags { cell_m: cell.cell, clutter_per_100m2: clutter.clutter, ..WorldFlags::default() };
            commands::plan(&target, &out, json, params.as_deref(), &flags)
        }
        Command::Train { config, algo, seed, minutes, out, resume } => {
            learning::train(config.as_deref(), algo, seed, minutes, &out, resume)
        }
        Command::Navigate { target, policy, out, json, world, gif, plots, record } => {
            navigation::navigate_cmd(&target, policy.as_deref(), &out, json, &world, gif, plots, record.record.as_deref())
        }
        Command::Eval { local: true, episodes, seed, policy, json, .. } => learning::eval_local(policy.as_deref(), episodes, seed, json),
        Command::Eval { episodes, size, sizes, map, seed, policy, json, world, record, .. } => {
            navigation::eval_cmd(episodes, size, sizes, map.as_deref(), seed, policy.as_deref(), json, &world, record.as_deref())
        }
        Command::Suite { policy, tiers, json } => {
            navigation::suite_cmd(&policy, tiers.as_ref().map_or(&slither_nav::suite::Tier::ALL[..], |t| &t.0), json)
        }
        Command::Compare { budget_minutes, seed, out, evaluations, eval_episodes, n_step, cpg_agent } => {
            let recipe = match cpg_agent {
                CpgAgent::Shipped => Some(slither_train::TrainConfig::default()),
                CpgAgent::ShippedPaperRate => Some(slither_train::TrainConfig::recipe_at_paper_rate()),
                CpgAgent::Td3 => None,
            };
            learning::compare(budget_minutes, seed, &out, evaluations, eval_episodes, n_step, recipe)
        }
        Command::Figures { out, policy, compare, seed } => figures::figures(&out, policy.as_deref(), &compare, seed),
        Command::Export { format, out, policy } => {
            commands::export(matches!(format, ExportFormat::Mjcf), out.as_deref(), policy.as_deref())
        }
        Command::Curves { runs, out, title } => learning::curves(&runs, &out, &title),
        Command::Probe { runs, states_per_run, json } => learning::probe(&runs, states_per_run, json),
        Command::Bench { what: BenchWhat::Compare, json, baseline, of, rounds } => {
            commands::bench_compare(baseline.as_deref(), of, rounds as usize, json)
        }
        Command::Bench { what, json, .. } => commands::bench(what, json),
    };
    if let Err(e) = result {
        eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
        std::process::exit(if e.downcast_ref::<NavigationFailed>().is_some() { 1 } else { 2 });
    }
}
