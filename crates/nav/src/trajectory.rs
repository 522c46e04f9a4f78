//! A run's trajectory: a [`Sample`] every `sample_s`, handed as it is taken
//! to whatever wants every one ([`TrajectoryCsv`] streams `trajectory.csv`
//! to disk, [`TrajectoryRows`] collects Python's rows, a recording writes
//! its topics), and kept in memory only as [`Thinned`]: all of it up to a
//! bound, then an evenly spaced subset. So a run's memory does not grow
//! with its length, apart from the CoM's (x, y) at every sample (16 bytes,
//! kept whole for the path length and its efficiency), a decision's 7
//! parameters at every decision, each plan and replan, and each change of a
//! built map's cells.

use std::io::Write as _;
use std::path::Path;

use serde::Serialize;
use slither_sim::Sim;

use crate::recording::RunObserver;

/// Samples a run keeps in memory, at most: 819 s of a run at the default
/// 0.1 s whole, every second sample of a run twice that long, and so on
/// (about 0.5 kB a sample). The replay page and the GIF are drawn from them.
pub const KEPT_SAMPLES: usize = 8192;

/// One trajectory sample.
#[derive(Clone, Debug, Serialize)]
pub struct Sample {
    /// Simulated time, s.
    pub t: f64,
    /// Centre of mass, m.
    pub com: [f64; 3],
    /// Head position, m.
    pub head: [f64; 3],
    /// Head yaw, pitch, roll (ZYX), rad.
    pub head_ypr: [f64; 3],
    /// Joint angles, rad.
    pub joints: Vec<f64>,
    /// The gait's joint targets (what the PID tracks), rad.
    pub targets: Vec<f64>,
    /// Index of the waypoint being driven to.
    pub waypoint: usize,
    /// Link origins (head first), m: what the replay draws.
    pub links: Vec<[f32; 3]>,
}

impl Sample {
    /// Names of [`Sample::row`]'s values (trajectory.csv's header) for a
    /// body with `joints` joints.
    pub fn columns(joints: usize) -> Vec<String> {
        let pose =
            ["t_s", "com_x_m", "com_y_m", "com_z_m", "head_x_m", "head_y_m", "head_z_m", "head_yaw_rad", "head_pitch_rad", "head_roll_rad"];
        let q = (1..=joints).map(|j| format!("q{j}_rad"));
        let target = (1..=joints).map(|j| format!("q{j}_target_rad"));
        pose.iter().map(|c| c.to_string()).chain(q).chain(target).chain(["waypoint".to_string()]).collect()
    }

    /// The pose and joint values between the time and the waypoint, in
    /// [`Sample::columns`] order: the one place that order is written.
    fn values(&self) -> impl Iterator<Item = &f64> {
        self.com.iter().chain(&self.head).chain(&self.head_ypr).chain(&self.joints).chain(&self.targets)
    }

    /// The sample as one row of numbers, in [`Sample::columns`] order.
    pub fn row(&self) -> Vec<f64> {
        let mut row = vec![self.t];
        row.extend(self.values());
        row.push(self.waypoint as f64);
        row
    }

    /// Writes the sample as a line of `trajectory.csv`: time to the
    /// millisecond, pose and joints to 10 µm / 10 µrad, the waypoint whole.
    pub fn write_csv_line(&self, out: &mut impl std::io::Write) -> std::io::Result<()> {
        write!(out, "{:.3}", self.t)?;
        for v in self.values() {
            write!(out, ",{v:.5}")?;
        }
        writeln!(out, ",{}", self.waypoint)
    }
}

/// The trajectory sample of `sim` now.
fn sample(sim: &Sim, targets: &[f64], waypoint: usize) -> Sample {
    let com = sim.com();
    let s = &sim.state;
    let (roll, pitch, yaw) = s.head_rot.euler_angles();
    Sample {
        t: s.time_s,
        com: [com.x, com.y, com.z],
        head: [s.head_pos.x, s.head_pos.y, s.head_pos.z],
        head_ypr: [yaw, pitch, roll],
        joints: s.joint_pos.clone(),
        targets: targets.to_vec(),
        waypoint,
        links: sim.link_frames().iter().map(|f| [f.pos.x as f32, f.pos.y as f32, f.pos.z as f32]).collect(),
    }
}

/// A stream of values kept as an evenly spaced subset of bounded size:
/// every value while there are at most `capacity`; when the store fills,
/// every second one is dropped and the stride doubles, so what is kept is
/// always every `stride`-th value from the first, plus the latest.
#[derive(Clone, Debug)]
pub struct Thinned<T> {
    kept: Vec<T>,
    /// The latest value, when it is not also the last kept one.
    latest: Option<T>,
    stride: usize,
    taken: usize,
    capacity: usize,
}

impl<T> Thinned<T> {
    /// An empty store of at most `capacity` values (at least 2, rounded up
    /// to even, so that halving keeps the value that overfilled it) and the latest.
    pub fn new(capacity: usize) -> Thinned<T> {
        Thinned { kept: Vec::new(), latest: None, stride: 1, taken: 0, capacity: capacity.max(2).next_multiple_of(2) }
    }

    /// Takes the next value of the stream.
    pub fn push(&mut self, value: T) {
        if self.taken.is_multiple_of(self.stride) {
            self.latest = None;
            self.kept.push(value);
            if self.kept.len() > self.capacity {
                let mut index = 0;
                self.kept.retain(|_| {
                    index += 1;
                    index % 2 == 1
                });
                self.stride *= 2;
            }
        } else {
            self.latest = Some(value);
        }
        self.taken += 1;
    }

    /// Values taken so far.
    pub fn taken(&self) -> usize {
        self.taken
    }

    /// The values kept, in order, ending with the latest; and the stride
    /// between them (1: every value was kept).
    pub fn into_parts(self) -> (Vec<T>, usize) {
        let mut kept = self.kept;
        kept.extend(self.latest);
        (kept, self.stride)
    }
}

/// What a run keeps of its samples as it goes: a bounded, evenly spaced
/// [`Thinned`] set of whole samples and the CoM's (x, y) at every one.
pub(crate) struct Trace {
    kept: Thinned<Sample>,
    com_xy: Vec<(f64, f64)>,
}

impl Trace {
    pub(crate) fn new() -> Trace {
        Trace { kept: Thinned::new(KEPT_SAMPLES), com_xy: Vec::new() }
    }

    /// Samples `sim` now, shows the sample to `observer` and keeps what is kept of it.
    pub(crate) fn take(&mut self, sim: &Sim, targets: &[f64], waypoint: usize, observer: &mut dyn RunObserver) {
        let sample = sample(sim, targets, waypoint);
        observer.sample(sim, &sample);
        self.com_xy.push((sample.com[0], sample.com[1]));
        self.kept.push(sample);
    }

    /// Moves what was kept into `record`.
    pub(crate) fn finish(self, record: &mut crate::outcome::NavRecord) {
        record.trajectory = self.kept.into_parts().0;
        record.com_xy = self.com_xy;
    }
}

/// Writes `trajectory.csv` as the run goes, a line per sample, through a
/// [`slither_io::AtomicFile`]: a reader never sees half a file, and a run
/// that fails leaves none. A write error (a full disk) stops the writing
/// and is reported by [`TrajectoryCsv::finish`]; the run goes on.
pub struct TrajectoryCsv {
    file: slither_io::AtomicFile,
    error: Option<std::io::Error>,
}

impl TrajectoryCsv {
    /// Starts `path` (its folder must exist) with the header of a body
    /// with `joints` joints.
    pub fn create(path: &Path, joints: usize) -> crate::Result<TrajectoryCsv> {
        let mut csv = TrajectoryCsv { file: slither_io::AtomicFile::create(path)?, error: None };
        csv.write(|out| writeln!(out, "{}", Sample::columns(joints).join(",")));
        Ok(csv)
    }

    /// One write; the first failure stops the writing.
    fn write(&mut self, write: impl FnOnce(&mut slither_io::AtomicFile) -> std::io::Result<()>) {
        if self.error.is_none()
            && let Err(e) = write(&mut self.file)
        {
            self.error = Some(e);
        }
    }

    /// Flushes and renames the file into place; the first write error, if any.
    pub fn finish(self) -> crate::Result<()> {
        match self.error {
            Some(source) => Err(self.file.error(source).into()),
            None => Ok(self.file.finish()?),
        }
    }
}

impl RunObserver for TrajectoryCsv {
    fn sample(&mut self, _sim: &Sim, sample: &Sample) {
        self.write(|out| sample.write_csv_line(out));
    }
}

/// Every sample as a row of numbers ([`Sample::row`]), in memory: what
/// Python's `navigate(..., trajectory=True)` returns.
#[derive(Default)]
pub struct TrajectoryRows(pub Vec<Vec<f64>>);

impl RunObserver for TrajectoryRows {
    fn sample(&mut self, _sim: &Sim, sample: &Sample) {
        self.0.push(sample.row());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_every_stride_th_value_and_the_latest() {
        // An odd capacity is rounded up: halving 3 + 1 values would drop the last.
        for (capacity, kept_at_most) in [(8, 8), (3, 4)] {
            for n in [0usize, 1, 2, 3, 4, 5, 7, 8, 9, 17, 100, 1000, 1025] {
                let mut t = Thinned::new(capacity);
                (0..n).for_each(|k| t.push(k));
                assert_eq!(t.taken(), n);
                let (kept, stride) = t.into_parts();
                assert!(kept.len() <= kept_at_most + 1, "{n}: {} kept", kept.len());
                if n == 0 {
                    assert!(kept.is_empty());
                    continue;
                }
                assert_eq!(*kept.last().unwrap(), n - 1, "{n}: the latest is kept");
                let spaced: Vec<usize> = (0..n).step_by(stride).collect();
                let body = if spaced.last() == Some(&(n - 1)) { &kept[..] } else { &kept[..kept.len() - 1] };
                assert_eq!(body, &spaced[..], "{n}: every {stride}-th from the first");
                if n <= kept_at_most {
                    assert_eq!(stride, 1, "{n} values fit whole");
                } else {
                    assert!(kept.len() > kept_at_most / 2, "{n}: at least half the store is used ({} kept)", kept.len());
                }
            }
        }
    }

    #[test]
    fn a_trajectory_file_has_its_header_without_samples_and_no_leftover_when_dropped() {
        let dir = std::env::temp_dir().join(format!("slither-trajectory-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trajectory.csv");
        TrajectoryCsv::create(&path, 2).unwrap().finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.trim_end(), Sample::columns(2).join(","));
        std::fs::remove_file(&path).unwrap();
        drop(TrajectoryCsv::create(&path, 2).unwrap());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "an unfinished file leaves nothing");
        std::fs::remove_dir_all(&dir).ok();
    }
}
