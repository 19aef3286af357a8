//! The simulated workcell behind a tree: the rapier world of `tightpack-sim`, its hardware
//! handles in the tree's resources, its clock stepping physics, and the episode's metrics at
//! the end.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use tightpack_bt::observer::TraceEvent;
use tightpack_bt::{RunEnd, RunOutcome, ScopeId, Status, Tree};
use tightpack_sensing::nodes::SensingMode;
use tightpack_sim::{SimClock, SimWorkcell, SimWorld};
use tightpack_workcell::hardware::{Camera, Shared, TrueObject, Workcell};
use tightpack_workcell::scene::Scene;
use tightpack_workcell::{Arrangement, PerceptionNoise};

use super::episode_metrics::{final_volumetric_error, scene_arrangements};
use super::{
    EpisodeError, EpisodeMetrics, EpisodeResult, PackingState, Perception, ProgressObserver,
    SnapshotCamera, WorkcellConfig, episode_metrics, write_top_down_views,
};

/// Root blackboard entry with the sensing nodes' `mode` (`camera` or `oracle`); trees read it
/// as `mode: "{@perception}"`.
pub const PERCEPTION_ENTRY: &str = "perception";
/// Root blackboard entry with the noise level (`none`, `low`, `high`): `noise: "{@noise}"`.
pub const NOISE_ENTRY: &str = "noise";
/// Root blackboard entry with the episode seed: `seed: "{@seed}"`.
pub const SEED_ENTRY: &str = "seed";
/// Root blackboard entries with the scene's first target: its object model (`model`, a string),
/// its bin (`target_bin`) and the face class the objects rest on (`face`, a `FaceAxis`). The
/// trees pass them to every node that takes a model, bin or face, so a demo with several
/// targets overrides them per SubTree (`model: toothpaste`).
pub const TARGET_ENTRIES: [&str; 3] = ["model", "target_bin", "face"];
/// Root blackboard entry with the adaptive push's expansion `ε`, metres: the paper's 1.25 × the
/// noise level's largest translation, and at least [`MIN_PUSH_EPSILON`] (the sensed poses and
/// the compliant pick err by millimetres even without injected noise): `epsilon: "{@push_epsilon}"`.
pub const PUSH_EPSILON_ENTRY: &str = "push_epsilon";
/// The smallest `ε` the backend seeds, metres (the paper's 1.25 × the low level's 1 cm).
pub const MIN_PUSH_EPSILON: f64 = 0.0125;
/// Root blackboard entry with the adaptive push's pre-push height `h` as a fraction of the
/// object's height, seeded [`DEFAULT_PUSH_H_FRACTION`]: `h_fraction: "{@push_h_fraction}"`.
pub const PUSH_H_FRACTION_ENTRY: &str = "push_h_fraction";
/// The paper's best `h`: a quarter of the object's height.
pub const DEFAULT_PUSH_H_FRACTION: f64 = 0.25;
/// Root blackboard entry with an empty object list (`Vec<ObjectEstimate>`): what `NextTarget`
/// gets when the target camera sees nothing (an empty bin makes `SenseObjects` fail and write
/// no list): `objects: "{@no_objects}"`.
pub const NO_OBJECTS_ENTRY: &str = "no_objects";
/// Root blackboard entry with the source bin's floor centre (a `Pose`, the bin's frame): where
/// V4 drops an object it picked by the wrong face (`DropAbove: {target: "{@source_bin_pose}"}`).
pub const SOURCE_BIN_POSE_ENTRY: &str = "source_bin_pose";

/// A simulated workcell for one episode.
///
/// [`SimWorkcellBackend::new`] throws the pile (seeded); [`SimWorkcellBackend::prepare`] puts
/// the [`Workcell`] handles, the [`Scene`] and the [`PerceptionNoise`] into the tree's
/// resources, seeds the root entries [`PERCEPTION_ENTRY`], [`NOISE_ENTRY`], [`SEED_ENTRY`],
/// [`PUSH_EPSILON_ENTRY`], [`PUSH_H_FRACTION_ENTRY`], [`TARGET_ENTRIES`], [`NO_OBJECTS_ENTRY`]
/// and [`SOURCE_BIN_POSE_ENTRY`],
/// and returns the [`SimClock`] the executor advances (each advance steps physics);
/// [`SimWorkcellBackend::finish`] measures the metrics.
pub struct SimWorkcellBackend {
    config: WorkcellConfig,
    scene: Arc<Scene>,
    sim: SimWorkcell,
    workcell: Workcell,
    arrangements: Vec<Arrangement>,
    snapshot_error: Arc<Mutex<Option<String>>>,
    progress_bar: Option<indicatif::ProgressBar>,
    started: Instant,
}

impl SimWorkcellBackend {
    /// Builds the world of `config`'s scene with the pile of its seed.
    pub fn new(config: WorkcellConfig) -> Result<SimWorkcellBackend, EpisodeError> {
        // The wall time of an episode includes throwing and settling its pile.
        let started = Instant::now();
        let scene = config.scene.load()?;
        let mut backend =
            SimWorkcellBackend::from_world(config.clone(), SimWorld::new(scene, config.seed)?)?;
        backend.started = started;
        Ok(backend)
    }

    /// Uses an already built world (a test that arranges the pile itself); `config`'s scene
    /// and seed are ignored in favour of the world's.
    pub fn from_world(
        config: WorkcellConfig,
        world: SimWorld,
    ) -> Result<SimWorkcellBackend, EpisodeError> {
        let started = Instant::now();
        let scene = world.scene().clone();
        let arrangements = scene_arrangements(&scene)?;
        let sim = SimWorkcell::from_world(world);
        let mut workcell = sim.workcell();
        let snapshot_error = Arc::new(Mutex::new(None));
        if let Some(dir) = &config.snapshots {
            std::fs::create_dir_all(dir).map_err(|e| EpisodeError::Write {
                path: dir.clone(),
                message: e.to_string(),
            })?;
            let sequence = Arc::new(Mutex::new(0));
            workcell.cameras = workcell
                .cameras
                .into_iter()
                .map(|(name, inner)| {
                    let camera: Shared<dyn Camera> = Arc::new(Mutex::new(SnapshotCamera::new(
                        inner,
                        name.clone(),
                        dir,
                        sequence.clone(),
                        snapshot_error.clone(),
                    )));
                    (name, camera)
                })
                .collect::<BTreeMap<_, _>>();
        }
        Ok(SimWorkcellBackend {
            config,
            scene,
            sim,
            workcell,
            arrangements,
            snapshot_error,
            progress_bar: None,
            started,
        })
    }

    /// Fills the tree's resources and root entries; returns the clock to run it on.
    pub fn prepare(&mut self, tree: &mut Tree) -> Result<SimClock, EpisodeError> {
        if self.config.perception == Perception::Sensed && !self.config.noise.is_none() {
            // SenseObjects perturbs only the oracle's poses (its `noise` port); camera
            // estimates carry the sensing's own errors.
            tracing::warn!(
                "--noise {} has no effect with --perception sensed: the sensing nodes perturb \
                 only oracle poses",
                self.config.noise.name().unwrap_or("custom")
            );
        }
        let resources = tree.resources_mut();
        resources.insert(self.workcell.clone());
        resources.insert(self.scene.clone());
        resources.insert(self.config.noise);
        let mode = match self.config.perception {
            Perception::Sensed => SensingMode::Camera,
            Perception::Oracle => SensingMode::Oracle,
        };
        // The entries' types are the sensing ports' (`SensingMode`, `PerceptionNoise`, u64); a
        // tree that uses them with a conflicting type gets the engine's message.
        let blackboard = tree.blackboard_mut();
        let results = [
            blackboard.set(ScopeId::ROOT, PERCEPTION_ENTRY, mode),
            blackboard.set(ScopeId::ROOT, NOISE_ENTRY, self.config.noise),
            blackboard.set(ScopeId::ROOT, SEED_ENTRY, self.config.seed),
        ];
        let mut results = results.to_vec();
        let epsilon = (1.25 * self.config.noise.max_translation).max(MIN_PUSH_EPSILON);
        results.push(blackboard.set(ScopeId::ROOT, PUSH_EPSILON_ENTRY, epsilon));
        results.push(blackboard.set(
            ScopeId::ROOT,
            PUSH_H_FRACTION_ENTRY,
            DEFAULT_PUSH_H_FRACTION,
        ));
        results.push(blackboard.set(
            ScopeId::ROOT,
            NO_OBJECTS_ENTRY,
            Vec::<tightpack_workcell::ObjectEstimate>::new(),
        ));
        if let Some(target) = self.scene.targets.first() {
            let [model, bin, face] = TARGET_ENTRIES;
            results.push(blackboard.set(ScopeId::ROOT, model, target.model.clone()));
            results.push(blackboard.set(ScopeId::ROOT, bin, target.bin.clone()));
            results.push(blackboard.set(ScopeId::ROOT, face, target.face));
        }
        if let Some(bin) = self.scene.bin(&self.scene.source_bin) {
            results.push(blackboard.set(ScopeId::ROOT, SOURCE_BIN_POSE_ENTRY, bin.base_from_bin));
        }
        let diagnostics: Vec<String> = results.into_iter().filter_map(Result::err).collect();
        if !diagnostics.is_empty() {
            return Err(EpisodeError::TreeInvalid { diagnostics });
        }
        Ok(self.sim.clock())
    }

    /// The progress line for this episode's targets (cleared by [`SimWorkcellBackend::finish`]).
    pub fn progress_observer(&mut self) -> ProgressObserver {
        let (world, scene) = (self.sim.world().clone(), self.scene.clone());
        let (arrangements, epsilon) = (self.arrangements.clone(), self.config.epsilon);
        let observer = ProgressObserver::new(
            self.arrangements.iter().map(Arrangement::len).sum(),
            self.workcell.counters.clone(),
            Box::new(move || match world.lock() {
                Ok(w) => {
                    PackingState::measure(&scene, &arrangements, &resting_objects(&w), epsilon)
                        .placed
                }
                Err(_) => 0,
            }),
        );
        self.progress_bar = Some(observer.bar());
        observer
    }

    /// The hardware handles the tree drives.
    pub fn workcell(&self) -> &Workcell {
        &self.workcell
    }

    /// The simulated workcell (its world, for tests that inspect it).
    pub fn sim(&self) -> &SimWorkcell {
        &self.sim
    }

    /// The targets `Â_goal` of the scene, in scene order.
    pub fn arrangements(&self) -> &[Arrangement] {
        &self.arrangements
    }

    /// The perception noise of the episode.
    pub fn noise(&self) -> PerceptionNoise {
        self.config.noise
    }

    /// The packing now, measured on the true poses.
    pub fn packing_state(&self) -> Result<PackingState, EpisodeError> {
        let world = self
            .sim
            .world()
            .lock()
            .map_err(|_| EpisodeError::Poisoned("the physics world"))?;
        Ok(PackingState::measure(
            &self.scene,
            &self.arrangements,
            &resting_objects(&world),
            self.config.epsilon,
        ))
    }

    /// Measures the episode's metrics after the run and writes the top-down views of the
    /// target bins when snapshots were asked for.
    pub fn finish(&mut self) -> Result<EpisodeMetrics, EpisodeError> {
        let wall_time_s = self.started.elapsed().as_secs_f64();
        if let Some(bar) = self.progress_bar.take() {
            bar.finish_and_clear();
        }
        let state = self.packing_state()?;
        let volumetric = final_volumetric_error(&self.workcell, &self.arrangements)?;
        let counters = *self
            .workcell
            .counters
            .lock()
            .map_err(|_| EpisodeError::Poisoned("the action counters"))?;
        let world = self
            .sim
            .world()
            .lock()
            .map_err(|_| EpisodeError::Poisoned("the physics world"))?;
        if let Some(dir) = &self.config.snapshots {
            write_top_down_views(&world, dir)?;
            let first = self.snapshot_error.lock().ok().and_then(|e| e.clone());
            if let Some(message) = first {
                return Err(EpisodeError::Write {
                    path: dir.clone(),
                    message,
                });
            }
        }
        Ok(episode_metrics(
            &state,
            &volumetric,
            &counters,
            world.time(),
            wall_time_s,
        ))
    }

    /// Finishes the episode ([`SimWorkcellBackend::finish`]) and assembles its result: the
    /// engine's keys from `tree` and `outcome`, the metrics, and the settings; `tree_path`
    /// names the tree file.
    pub fn result(
        &mut self,
        tree_path: &str,
        tree: &Tree,
        outcome: &RunOutcome,
        trace: Option<Vec<TraceEvent>>,
    ) -> Result<EpisodeResult, EpisodeError> {
        let metrics = self.finish()?;
        let cut_short = match outcome.end {
            RunEnd::Finished if outcome.status == Status::Skipped => Some("the root was skipped"),
            RunEnd::Finished => None,
            RunEnd::TickLimit => Some("tick limit reached; tree halted"),
            RunEnd::Halted => Some("interrupted; tree halted"),
        };
        Ok(EpisodeResult {
            status: if outcome.succeeded() {
                "success"
            } else {
                "failure"
            }
            .to_string(),
            ticks: outcome.ticks,
            world_time_s: outcome.world_time.as_secs_f64(),
            blackboard: tree.root_entries(),
            metrics,
            tree: tree_path.to_string(),
            scene: self.scene.name.clone(),
            seed: self.config.seed,
            perception: self.config.perception.name().to_string(),
            noise: self.config.noise.name().unwrap_or("custom").to_string(),
            cut_short: cut_short.map(str::to_string),
            trace,
            node_paths: tree.node_paths().map(str::to_string).collect(),
            node_errors: tree
                .errors()
                .iter()
                .map(|e| format!("tick {} {}: {}", e.tick, e.node, e.message))
                .collect(),
        })
    }
}

/// The true objects less the one on the cup: an object still held over a target bin when the
/// episode ends is neither transferred nor placed.
pub fn resting_objects(world: &SimWorld) -> Vec<TrueObject> {
    let held = world.held_object();
    world
        .objects()
        .into_iter()
        .filter(|o| Some(o.index) != held)
        .collect()
}
