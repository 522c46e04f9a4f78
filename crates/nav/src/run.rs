//! One navigation run as every front end starts it — `slither navigate`,
//! `slither demo` and Python's `slither.navigate` — so the same arguments
//! give the same run and the same `summary.json`.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use crate::navigator::{LocalPolicy, NavConfig, navigate, navigate_observed};
use crate::outcome::NavOutcome;
use crate::provenance::{PolicySource, Provenance};
use crate::recording::RunObserver;
use crate::world::{World, WorldSettings};

/// A run ready to drive: the settings, the world, start and goal, and
/// what provenance records.
#[derive(Clone, Debug)]
pub struct NavRun {
    /// Planner, navigator and local-task settings.
    pub cfg: NavConfig,
    /// The policy that will drive, as provenance records it.
    pub source: PolicySource,
    /// Where.
    pub world: World,
    /// The seed given (maze layout, random endpoints, terrain).
    pub seed: u64,
    /// Start, m.
    pub start: (f64, f64),
    /// Goal, m.
    pub goal: (f64, f64),
}

impl NavRun {
    /// A run in `world`: start and goal as given, else by
    /// [`World::endpoints`]' rule (a maze's corners, a map's random pair).
    pub fn new(
        world: World,
        cfg: NavConfig,
        source: PolicySource,
        seed: u64,
        start: Option<(f64, f64)>,
        goal: Option<(f64, f64)>,
    ) -> crate::Result<NavRun> {
        let ends = world.endpoints(seed, &cfg.plan, start, goal, true)?;
        Ok(NavRun { cfg, source, world, seed, start: ends.start, goal: ends.goal })
    }

    /// `slither demo`'s run: a random maze of 4–6 cells a side, a random
    /// start and goal in it, all drawn from `seed`.
    pub fn demo(cfg: NavConfig, source: PolicySource, seed: u64, settings: &WorldSettings) -> crate::Result<NavRun> {
        let mut rng = StdRng::seed_from_u64(seed);
        let (width, height) = (rng.random_range(4..=6), rng.random_range(4..=6));
        let world =
            World::maze_with(width, height, seed, settings.maze()).with_clutter(settings.clutter_per_100m2, seed, &cfg.plan, &[])?;
        let ends = world.random_endpoints(seed, &cfg.plan)?;
        Ok(NavRun { cfg, source, world, seed, start: ends.start, goal: ends.goal })
    }

    /// Drives the run with `policy`.
    pub fn drive(&self, policy: &dyn LocalPolicy) -> crate::Result<NavOutcome> {
        navigate(&self.cfg, &self.world, self.start, self.goal, policy)
    }

    /// [`NavRun::drive`], telling `observer` about the run as it goes
    /// (`trajectory.csv` streamed to disk: [`crate::TrajectoryCsv`]; a
    /// recording: [`crate::recording::Ros2Recorder`]; both: a pair of them).
    pub fn drive_observed(&self, policy: &dyn LocalPolicy, observer: &mut dyn RunObserver) -> crate::Result<NavOutcome> {
        navigate_observed(&self.cfg, &self.world, self.start, self.goal, policy, observer)
    }

    /// `summary.json`: the outcome's summary with this run's provenance.
    pub fn summary_json(&self, outcome: &NavOutcome) -> serde_json::Value {
        Provenance::of_world(self.seed, &self.world, self.source.clone(), &self.cfg).attach(&outcome.summary_json())
    }
}
