//! The robot's own view of a world it was not given whole (SPEC §9): the
//! range sensor on its head and the map it builds, from the prior that the
//! knowledge mode hands it.

use slither_plan::{MapUpdate, OnlineMap, Plan, PlanError};
use slither_sim::{RangeSensor, Scan, Sim};

use crate::navigator::NavConfig;
use crate::recording::RunObserver;
use crate::trajectory::{KEPT_SAMPLES, Thinned};
use crate::world::World;

/// The sensor and the map it feeds.
pub(crate) struct Sensing {
    /// The map as known now.
    pub(crate) map: OnlineMap,
    sensor: RangeSensor,
    /// What the replay and the GIF draw: the prior and each change (its
    /// `scans` are filled from `scans` at the end).
    record: crate::outcome::KnownRecord,
    /// The scans, as many as the trajectory keeps samples at most.
    scans: Thinned<Scan>,
    /// A scan changed the map since an observer last saw it.
    map_unshown: bool,
    /// When an observer last saw the map, s.
    map_shown_s: Option<f64>,
}

/// The shortest time between two maps shown to an observer during a run
/// (the one at its end may come sooner), s of simulated time:
/// slam_toolbox's `map_update_interval` default. Each is the whole
/// grid (2.25 MB on a 50×50 maze), and showing one at every 5 Hz decision
/// made a 3,000 s run's recording 26 GB.
pub const MAP_INTERVAL_S: f64 = 5.0;

impl Sensing {
    /// The sensing for `cfg.knowledge` in `world` (None under `full`: the
    /// navigator plans on the world itself), its prior's errors drawn from
    /// the sensor's seed, which is the run's.
    pub(crate) fn new(cfg: &NavConfig, world: &World, start: (f64, f64), goal: (f64, f64)) -> crate::Result<Option<Sensing>> {
        let Some(prior) = crate::knowledge::prior(world, cfg.knowledge, cfg.sensor.seed, start, goal)? else {
            return Ok(None);
        };
        let map = OnlineMap::new(&prior, cfg.map.clone(), cfg.plan.clone())?;
        let sensor = RangeSensor::new(cfg.sensor.clone())?;
        let beam_angles_rad = (0..cfg.sensor.beams).map(|k| cfg.sensor.beam_angle_rad(k)).collect();
        let record = crate::outcome::KnownRecord {
            prior,
            changes: Vec::new(),
            scans: Vec::new(),
            beam_angles_rad,
            max_range_m: cfg.sensor.max_range_m,
        };
        Ok(Some(Sensing { map, sensor, record, scans: Thinned::new(KEPT_SAMPLES), map_unshown: true, map_shown_s: None }))
    }

    /// A plan on the map as known, by its incremental search; when that
    /// map closes every route, one that doubts the walls of a given map no
    /// beam has looked at.
    pub(crate) fn plan(&mut self, from: (f64, f64), goal: (f64, f64)) -> Result<Plan, PlanError> {
        self.map.plan(from, goal).or_else(|e| match e {
            PlanError::Unreachable(_) => self.map.plan_doubting_prior(from, goal),
            other => Err(other),
        })
    }

    /// Scans when one is due at `sim`'s time, shows the scan to
    /// `observer` and folds it into the map.
    pub(crate) fn poll(&mut self, sim: &Sim, observer: &mut dyn RunObserver) -> Option<MapUpdate> {
        let scan = self.sensor.poll(sim)?;
        let cfg = self.sensor.config();
        observer.scan(&scan, cfg);
        let update = self.map.integrate(scan.origin, scan.beams(cfg), cfg.max_range_m);
        self.record.changes.extend(update.changes.iter().map(|&(k, state)| (scan.time_s, k as u32, state)));
        self.scans.push(scan);
        self.map_unshown |= update.cells_changed > 0;
        Some(update)
    }

    /// What the run's replay draws of its map: the prior, every change and
    /// an evenly spaced set of its scans.
    pub(crate) fn into_record(self) -> crate::outcome::KnownRecord {
        crate::outcome::KnownRecord { scans: self.scans.into_parts().0, ..self.record }
    }

    /// Shows the map to `observer` at `t_s` if a scan changed it since it
    /// was last shown, and that was [`MAP_INTERVAL_S`] ago or more.
    pub(crate) fn show_map(&mut self, t_s: f64, observer: &mut dyn RunObserver) {
        if self.map_shown_s.is_none_or(|shown| t_s - shown >= MAP_INTERVAL_S) {
            self.show_final_map(t_s, observer);
        }
    }

    /// Shows the map to `observer` at `t_s` if a scan changed it since it
    /// was last shown, however recently: the run is over.
    pub(crate) fn show_final_map(&mut self, t_s: f64, observer: &mut dyn RunObserver) {
        if std::mem::take(&mut self.map_unshown) {
            self.map_shown_s = Some(t_s);
            observer.map(t_s, self.map.grid());
        }
    }
}

/// The part of `path` still ahead of a robot at `at`: from the path point
/// nearest to it on, less the points within `skip_m` of it (the robot's
/// own surroundings, where it is steering already).
pub(crate) fn path_ahead(path: &[(f64, f64)], at: (f64, f64), skip_m: f64) -> &[(f64, f64)] {
    let d = |p: &(f64, f64)| (p.0 - at.0).hypot(p.1 - at.1);
    let nearest = (0..path.len()).min_by(|&a, &b| d(&path[a]).total_cmp(&d(&path[b]))).unwrap_or(0);
    let first = (nearest..path.len()).find(|&k| d(&path[k]) >= skip_m).unwrap_or(path.len());
    &path[first..]
}
