//! `--params FILE.toml`: the planner, navigator and world settings in one
//! file (like a Nav2 params file), over the defaults and the local task the
//! policy was trained on. A setting that contradicts the policy or an
//! explicit command-line flag is refused, never silently overridden.
//!
//! ```toml
//! switch_m = 0.6          # the navigator's fields (NavConfig) at the top level
//! max_replans = 8
//! [plan]                  # the planner (PlanConfig): inflation, cost, search, waypoints
//! margin_m = 0.25
//! waypoint_max_m = 2.0
//! [world]
//! wall_height_m = 1.0
//! cell_m = 2.0            # SPEC §10: maze cells (default 3.0 m; the body is 1.8 m long)
//! clutter = 4.0           # SPEC §10: rocks per 100 m² of free floor (default 0)
//! realism = "realistic"   # SPEC §10: sensing errors and latency (default "ideal")
//! terrain = "rough:0.03"  # SPEC §8 (the policy copes with it; the planner ignores it)
//! knowledge = "none"      # SPEC §9: full, none or stale:K (the robot maps as it goes)
//! [sensor]                # the range sensor (RangeSensorConfig), used unless knowledge is full
//! max_range_m = 4.0
//! [map]                   # the map built from its scans (MapConfig)
//! unknown_cost = 42
//! ```

use std::path::Path;

use slither_learn::checkpoint::Policy;
use slither_sim::TerrainSpec;

use crate::knowledge::Knowledge;
use crate::navigator::NavConfig;
use crate::shipped::nav_config_for;
use crate::world::WorldSettings;

/// The first key (dotted path) at which `over` sets a value other than `base`'s.
fn first_difference(prefix: &str, base: &toml::Table, over: &toml::Table) -> Option<(String, String, String)> {
    for (key, value) in over {
        let path = format!("{prefix}{key}");
        match (base.get(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => {
                if let Some(d) = first_difference(&format!("{path}."), b, o) {
                    return Some(d);
                }
            }
            (Some(b), o) if b != o => return Some((path, o.to_string(), b.to_string())),
            (None, o) => return Some((path, o.to_string(), "nothing".into())),
            _ => {}
        }
    }
    None
}

/// World settings given on the command line (`--wall-height`, `--cell`,
/// `--clutter`, `--terrain`, `--knowledge`).
#[derive(Clone, Debug, Default)]
pub struct WorldFlags {
    /// Wall height, m.
    pub wall_height_m: Option<f64>,
    /// Maze cell side, m (SPEC §10).
    pub cell_m: Option<f64>,
    /// Rocks per 100 m² of free floor (SPEC §10).
    pub clutter_per_100m2: Option<f64>,
    /// Sensing errors and latency (SPEC §10).
    pub realism: Option<slither_task::Realism>,
    /// Terrain (SPEC §8).
    pub terrain: Option<TerrainSpec>,
    /// What the robot knows before it moves (SPEC §9).
    pub knowledge: Option<Knowledge>,
}

/// What a navigation run starts from (navigate, demo, eval, figures): the
/// policy and where it came from, the navigator's settings and the world's
/// (wall height, cell size), the terrain seeded by the run's seed.
pub struct RunSetup {
    /// The local policy.
    pub policy: slither_learn::checkpoint::Policy,
    /// Where it came from (provenance).
    pub source: crate::PolicySource,
    /// Planner, navigator and local-task settings.
    pub cfg: NavConfig,
    /// Walls and maze cells.
    pub world: WorldSettings,
}

impl RunSetup {
    /// Loads the policy (the shipped one for `None`), then the settings as
    /// [`load_params`] does; the terrain takes `seed`.
    pub fn load(policy: Option<&Path>, params: Option<&Path>, flags: &WorldFlags, seed: u64) -> crate::Result<RunSetup> {
        let (policy, source) = crate::load_policy_with_source(policy)?;
        let (cfg, world) = seeded(load_params(params, &policy, flags)?, seed);
        Ok(RunSetup { policy, source, cfg, world })
    }
}

/// The settings for a policy that is not a file (a Python callable): the
/// default task, then the params file and flags as [`load_params`] applies
/// them; the terrain takes `seed`.
pub fn callable_settings(params: Option<&Path>, flags: &WorldFlags, seed: u64) -> crate::Result<(NavConfig, WorldSettings)> {
    Ok(seeded(load_settings(params, NavConfig::default(), flags)?, seed))
}

/// Settings with the run's seed as the terrain's and the sensor's.
fn seeded((mut cfg, world): (NavConfig, WorldSettings), seed: u64) -> (NavConfig, WorldSettings) {
    cfg.seed_run(seed);
    (cfg, world)
}

/// The navigator settings and wall height for a run with `policy`: the
/// defaults, the policy's local task, then the params file at `path`, then
/// explicit flags (a flag that contradicts the file is refused). The
/// terrain ends up in `local.sim.terrain` (its seed is the run's). Errors
/// are one line naming the file and key.
pub fn load_params(path: Option<&Path>, policy: &Policy, flags: &WorldFlags) -> crate::Result<(NavConfig, WorldSettings)> {
    load_settings(path, nav_config_for(policy)?, flags)
}

/// [`load_params`] over `base` instead of a policy's task (a policy that is
/// not a file, such as a Python callable, runs on the default task).
pub fn load_settings(path: Option<&Path>, base: NavConfig, flags: &WorldFlags) -> crate::Result<(NavConfig, WorldSettings)> {
    let (mut cfg, file) = load_file(path, base)?;
    let name = path.map(|p| p.display().to_string()).unwrap_or_default();
    let defaults = WorldSettings::default();
    let world = WorldSettings {
        wall_height_m: one_of(flags.wall_height_m, file.wall_height_m, |flag, file| {
            format!("wall height {flag} m contradicts world.wall_height_m = {file} in params file {name}; give one")
        })?
        .unwrap_or(defaults.wall_height_m),
        cell_m: one_of(flags.cell_m, file.cell_m, |flag, file| {
            format!("cell {flag} m contradicts world.cell_m = {file} in params file {name}; give one")
        })?
        .unwrap_or(defaults.cell_m),
        clutter_per_100m2: one_of(flags.clutter_per_100m2, file.clutter_per_100m2, |flag, file| {
            format!("clutter {flag} contradicts world.clutter = {file} in params file {name}; give one")
        })?
        .unwrap_or(defaults.clutter_per_100m2),
    };
    world.validate()?;
    let terrain = one_of(flags.terrain.clone(), file.terrain, |flag, file| {
        format!("terrain {flag} contradicts world.terrain = \"{file}\" in the params file; give one")
    })?;
    if let Some(spec) = terrain {
        cfg.local.sim.terrain = spec;
    }
    if let Some(realism) = one_of(flags.realism.clone(), file.realism, |flag, file| {
        format!("realism {flag} contradicts world.realism = \"{file}\" in the params file; give one")
    })? {
        realism.validate(cfg.local.decision_s).map_err(crate::NavError::Input)?;
        cfg.local.realism = realism;
    }
    cfg.knowledge = one_of(flags.knowledge, file.knowledge, |flag, file| {
        format!("knowledge {flag} contradicts world.knowledge = \"{file}\" in the params file; give one")
    })?
    .unwrap_or_default();
    // Knowledge is final only now: a params file's guidance is checked against it here, once.
    cfg.check_guidance().map_err(crate::NavError::Input)?;
    Ok((cfg, world))
}

/// The flag's value or the file's; both and different is refused with `contradiction`'s line.
fn one_of<T: PartialEq>(flag: Option<T>, file: Option<T>, contradiction: impl Fn(&T, &T) -> String) -> crate::Result<Option<T>> {
    match (flag, file) {
        (Some(flag), Some(file)) if flag != file => Err(crate::NavError::Input(contradiction(&flag, &file))),
        (flag, file) => Ok(flag.or(file)),
    }
}

/// The `[world]` keys of a params file.
#[derive(Default)]
struct FileWorld {
    wall_height_m: Option<f64>,
    cell_m: Option<f64>,
    clutter_per_100m2: Option<f64>,
    realism: Option<slither_task::Realism>,
    terrain: Option<TerrainSpec>,
    knowledge: Option<Knowledge>,
}

/// A params file's `[world]` table, each key checked.
fn parse_world(name: &str, world: toml::Table) -> crate::Result<FileWorld> {
    let mut found = FileWorld::default();
    for (key, value) in world {
        let number = value.as_float().or_else(|| value.as_integer().map(|i| i as f64));
        match (key.as_str(), number) {
            ("wall_height_m", Some(h)) if h.is_finite() && h > 0.0 => found.wall_height_m = Some(h),
            ("wall_height_m", _) => {
                return Err(crate::error::input!("params file {name}: world.wall_height_m must be a number > 0, got {value}"));
            }
            ("cell_m", Some(c)) => found.cell_m = Some(c),
            ("cell_m", _) => return Err(crate::error::input!("params file {name}: world.cell_m must be a number, got {value}")),
            ("clutter", Some(d)) => found.clutter_per_100m2 = Some(d),
            ("clutter", _) => {
                return Err(crate::error::input!("params file {name}: world.clutter must be a number of rocks per 100 m², got {value}"));
            }
            ("realism", _) => match value.as_str().map(str::parse::<slither_task::Realism>) {
                Some(Ok(r)) => found.realism = Some(r),
                Some(Err(e)) => return Err(crate::error::input!("params file {name}: world.realism expects {e}")),
                None => {
                    return Err(crate::error::input!(
                        "params file {name}: world.realism must be a string such as \"realistic\" or \"latency_ms=50\", got {value}"
                    ));
                }
            },
            ("terrain", _) => match value.as_str() {
                Some(spec) => found.terrain = Some(spec.parse().map_err(|e| crate::error::input!("params file {name}: world.{e}"))?),
                None => {
                    return Err(crate::error::input!(
                        "params file {name}: world.terrain must be a string such as \"rough:0.03\", got {value}"
                    ));
                }
            },
            ("knowledge", _) => {
                let parsed = value.as_str().map(str::parse::<Knowledge>);
                found.knowledge = Some(match parsed {
                    Some(Ok(k)) => k,
                    Some(Err(e)) => return Err(crate::error::input!("params file {name}: world.knowledge expects {e}")),
                    None => {
                        return Err(crate::error::input!(
                            "params file {name}: world.knowledge must be a string (full, none or stale:K), got {value}"
                        ));
                    }
                });
            }
            (other, _) => {
                return Err(crate::error::input!(
                    "params file {name}: unknown key world.{other} (known: wall_height_m, cell_m, clutter, realism, terrain, knowledge)"
                ));
            }
        }
    }
    Ok(found)
}

fn load_file(path: Option<&Path>, base: NavConfig) -> crate::Result<(NavConfig, FileWorld)> {
    let Some(path) = path else {
        return Ok((base, FileWorld::default()));
    };
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|cause| crate::NavError::Io { path: format!("params file {name}"), cause })?;
    let mut file: toml::Table =
        toml::from_str(&text).map_err(|e| crate::error::input!("params file {name}: {}", slither_io::toml_error(&text, &e)))?;
    let found = match file.remove("world") {
        Some(toml::Value::Table(world)) => parse_world(&name, world)?,
        Some(_) => return Err(crate::error::input!("params file {name}: [world] must be a table")),
        None => FileWorld::default(),
    };
    let mut table = toml::Table::try_from(&base).map_err(|e| crate::error::input!("serialising the navigator config: {e}"))?;
    if let (Some(toml::Value::Table(local)), Some(toml::Value::Table(trained))) = (file.get("local"), table.get("local"))
        && let Some((key, set, had)) = first_difference("local.", trained, local)
    {
        return Err(crate::error::input!(
            "params file {name}: {key} = {set}, but the policy was trained with {had}; the local task comes from the policy (remove it, or retrain)"
        ));
    }
    slither_io::merge_toml(&mut table, &file);
    let cfg: NavConfig = table.try_into().map_err(|e: toml::de::Error| crate::error::input!("params file {name}: {}", e.message()))?;
    cfg.validate().map_err(|e| crate::error::input!("params file {name}: {e}"))?;
    Ok((cfg, found))
}
