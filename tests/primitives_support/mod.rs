//! Shared bench for the primitives' simulation tests (`tests/primitives_*.rs`): a simulated
//! workcell without a pile, objects placed where a test wants them, step lists run against it
//! while physics steps between polls (as the executor's clock does between ticks), and a
//! top-down cloud of the true scene.
//!
//! The cloud is a *perfect orthographic depth camera*: a grid of vertical rays cast onto the
//! true boxes, the bin floor and the inner wall faces. It stands in for the SR300 renderer so
//! that these tests measure the primitives, not perception; the paper's noise model (poses
//! perturbed while physics runs on the truth) is applied by the tests where they say so.

#![allow(dead_code)]

use std::sync::Arc;

use tightpack_sim::{SharedWorld, SimWorkcell, SimWorld};
use tightpack_workcell::hardware::Workcell;
use tightpack_workcell::motion_sequence::{MotionSequence, MotionStep, SequenceStatus};
use tightpack_workcell::nalgebra::{Point3, Vector3};
use tightpack_workcell::scene::{Bin, Scene};
use tightpack_workcell::{CuboidModel, Pose};

/// Poll period of the step runner, seconds of world time (a 60 Hz tree).
pub const TICK: f64 = 1.0 / 60.0;

/// A simulated workcell and the handles the nodes would get.
pub struct Bench {
    /// The physics world.
    pub world: SharedWorld,
    /// Arm, suction and ground truth over `world`.
    pub workcell: Workcell,
}

impl Bench {
    /// An empty world of `scene` (bins, table, arm at home; no objects), with the simulated
    /// workcell's handles (arm, suction, SR300 cameras, ground truth, counters).
    pub fn new(scene: Scene, seed: u64) -> Bench {
        let world = SimWorld::empty(Arc::new(scene), seed).expect("the scene builds a world");
        let sim = SimWorkcell::from_world(world);
        Bench {
            world: sim.world().clone(),
            workcell: sim.workcell(),
        }
    }

    /// Adds an object at rest; returns its index.
    pub fn add(&self, model: &CuboidModel, pose: &Pose) -> usize {
        self.world.lock().expect("world").add_object(model, pose)
    }

    /// Lets physics run for `seconds`.
    pub fn settle(&self, seconds: f64) {
        self.world.lock().expect("world").step_for(seconds);
    }

    /// The true pose of object `index`.
    pub fn pose(&self, index: usize) -> Pose {
        self.world.lock().expect("world").object_poses()[index]
    }

    /// The world's robot model.
    pub fn robot(&self) -> Arc<tightpack_workcell::robot::RobotModel> {
        self.world.lock().expect("world").robot().clone()
    }

    /// The current tool pose.
    pub fn tool(&self) -> Pose {
        self.world.lock().expect("world").tool_pose()
    }

    /// Runs `steps` to the end (or `timeout` seconds of world time), polling every [`TICK`].
    pub fn run(&self, steps: Vec<MotionStep>, timeout: f64) -> SequenceStatus {
        let mut sequence = MotionSequence::new(steps);
        let start = self.world.lock().expect("world").time();
        loop {
            let now = self.world.lock().expect("world").time();
            let status = sequence.poll(&self.workcell, now);
            if status != SequenceStatus::Running {
                return status;
            }
            if now - start > timeout {
                sequence.halt(&self.workcell);
                return SequenceStatus::Running;
            }
            self.world.lock().expect("world").step_for(TICK);
        }
    }

    /// A top-down cloud of `bin` at `spacing`: the highest surface under each ray (object
    /// tops and sides seen from above, the floor), plus the inner faces of the walls.
    pub fn cloud(&self, bin: &Bin, spacing: f64) -> Vec<Point3<f64>> {
        let world = self.world.lock().expect("world");
        let poses = world.object_poses();
        let models: Vec<CuboidModel> = world.object_models().into_iter().cloned().collect();
        drop(world);
        let h = bin.inner_size / 2.0;
        let mut points = Vec::new();
        let nx = (bin.inner_size.x / spacing).floor() as i64;
        let ny = (bin.inner_size.y / spacing).floor() as i64;
        for i in 0..=nx {
            for j in 0..=ny {
                let local = Point3::new(-h.x + i as f64 * spacing, -h.y + j as f64 * spacing, 0.0);
                let p = bin.base_from_bin * local;
                let top = poses
                    .iter()
                    .zip(&models)
                    .filter_map(|(pose, m)| ray_entry(pose, &m.half_extents(), p.x, p.y))
                    .fold(p.z, f64::max);
                points.push(Point3::new(p.x, p.y, top));
            }
        }
        let nz = (bin.inner_size.z / spacing).floor() as i64;
        for k in 0..=nz {
            let z = k as f64 * spacing;
            for i in 0..=nx {
                let x = -h.x + i as f64 * spacing;
                points.push(bin.base_from_bin * Point3::new(x, h.y, z));
                points.push(bin.base_from_bin * Point3::new(x, -h.y, z));
            }
            for j in 0..=ny {
                let y = -h.y + j as f64 * spacing;
                points.push(bin.base_from_bin * Point3::new(h.x, y, z));
                points.push(bin.base_from_bin * Point3::new(-h.x, y, z));
            }
        }
        points
    }
}

/// Where a vertical ray coming down at `(x, y)` enters the box at `pose` (slab method).
pub fn ray_entry(pose: &Pose, half: &Vector3<f64>, x: f64, y: f64) -> Option<f64> {
    let origin = pose.inverse_transform_point(&Point3::new(x, y, 10.0));
    let direction = pose.inverse_transform_vector(&Vector3::new(0.0, 0.0, -1.0));
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..3 {
        if direction[k].abs() < 1e-12 {
            if origin[k].abs() > half[k] {
                return None;
            }
            continue;
        }
        let a = (-half[k] - origin[k]) / direction[k];
        let b = (half[k] - origin[k]) / direction[k];
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t0 <= t1 && t1 >= 0.0).then_some(10.0 - t0)
}

/// A small deterministic generator for test noise (SplitMix64), uniform in `[lo, hi)`.
pub struct Noise(u64);

impl Noise {
    /// A generator for `seed`.
    pub fn new(seed: u64) -> Noise {
        Noise(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03)
    }

    /// The next value in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// A planar offset uniform in the disc of radius `r`.
    pub fn disc(&mut self, r: f64) -> Vector3<f64> {
        loop {
            let (x, y) = (self.uniform(-r, r), self.uniform(-r, r));
            if x * x + y * y <= r * r {
                return Vector3::new(x, y, 0.0);
            }
        }
    }
}

impl Bench {
    /// Ticks `tree` at 60 Hz for at most `max_ticks`, physics stepping between ticks (the
    /// tree's run as the simulated backend executes it for the CLI).
    pub fn run_tree(&self, tree: &mut tightpack_bt::Tree, max_ticks: u64) -> tightpack_bt::Status {
        let start = self.world.lock().expect("world").time();
        let mut clock = BenchClock {
            world: self.world.clone(),
            start,
        };
        tightpack_bt::Executor::new()
            .rate_hz(60.0)
            .max_ticks(max_ticks)
            .run(tree, &mut clock, None)
            .expect("the clock runs")
            .status
    }
}

/// A clock that steps the bench's physics between ticks (what the simulated backend's clock
/// does for the CLI).
pub struct BenchClock {
    /// The world it steps.
    pub world: SharedWorld,
    /// World time when the run started.
    pub start: f64,
}

impl tightpack_bt::Clock for BenchClock {
    fn now(&self) -> std::time::Duration {
        let t = self.world.lock().expect("world").time() - self.start;
        std::time::Duration::from_secs_f64(t.max(0.0))
    }

    fn advance(&mut self, period: std::time::Duration) -> Result<(), tightpack_bt::ClockError> {
        self.world
            .lock()
            .expect("world")
            .step_for(period.as_secs_f64());
        Ok(())
    }
}
