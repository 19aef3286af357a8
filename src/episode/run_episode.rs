//! [`run_episode`]: one tree on one backend, from the first tick to the measured result; the
//! one path behind `tightpack run`, `tightpack eval` and the tests.

use std::sync::{Arc, Mutex};

use tightpack_bt::{Executor, Observer, TraceRecorder, Tree, TreeLoader};
use tightpack_sim::SharedWorld;
use tightpack_workcell::Arrangement;
use tightpack_workcell::hardware::Workcell;

use super::episode_metrics::{
    final_views, packing_state, scene_arrangements, volumetric_error_of_views,
};
use super::episode_result::EpisodeParts;
use super::perceived_metrics::perceived_metrics;
use super::root_entries::{override_root_entry, seed_root_entries};
use super::{
    ActionLabels, EpisodeError, EpisodeMetrics, EpisodeOptions, EpisodeResult, FailureWitness,
    LostObjectWatch, ObserverFanout, Perception, ProgressObserver, Snapshots, episode_metrics,
};
use crate::backend::{Backend, BackendReport, WorkcellDescription, open_backend};
use crate::faults::{
    EpisodeEnd, FaultClock, FaultInjector, FaultyArm, FaultyCamera, SharedInjector, classify_faults,
};

/// Runs `tree` on `backend` as one episode with the settings of `options`, `observers`
/// watching every status change, and measures the result.
///
/// The tree's resources get the backend's [`Workcell`] (cameras wrapped for
/// `options.workcell.snapshots`), the scene and the noise level; the root entries every tree
/// reads are seeded from the scene and the settings, then `options.root_overrides` written
/// over them. After the run the metrics are measured through the workcell (true poses where
/// it has ground truth, a final frame of each target camera for the volumetric error and the
/// poses fitted to it), the backend writes its
/// snapshots and ends the episode.
///
/// Nothing here is global: episodes run in parallel threads (`tightpack eval --jobs`), each
/// on its own backend, and the same tree, backend and settings give the same result (the wall
/// time aside).
pub fn run_episode(
    tree: &mut Tree,
    backend: &mut dyn Backend,
    options: &EpisodeOptions,
    observers: Vec<&mut dyn Observer>,
) -> Result<EpisodeResult, EpisodeError> {
    let config = &options.workcell;
    // The backend's own handles: what the metrics measure through after the run.
    let clean = backend.workcell().clone();
    let mut workcell = clean.clone();
    let injector = start_faults(&mut workcell, backend, tree, options)?;
    let scene = workcell.scene.clone();
    let arrangements = scene_arrangements(&scene)?;
    let snapshots = match &config.snapshots {
        Some(dir) => Some(Snapshots::start(dir, &mut workcell)?),
        None => None,
    };
    prepare_tree(tree, &workcell, options)?;
    // Simulation-only nodes (a placement run's `HandOverObject`) stage objects in the world.
    if let Some(world) = backend.sim_world() {
        tree.resources_mut().insert(world.clone());
    }
    let mut clock = backend.clock()?;

    let executor = executor_for(options);
    let mut recorder = options.record_trace.then(TraceRecorder::new);
    let mut progress = config
        .progress
        .then(|| ProgressObserver::for_workcell(&workcell, &arrangements, config.epsilon));
    let bar = progress.as_ref().map(ProgressObserver::bar);
    let mut witness = FailureWitness::new();
    let mut watch = workcell
        .ground_truth
        .as_ref()
        .map(|truth| LostObjectWatch::new(truth.clone(), &scene));
    let mut labels = match &snapshots {
        Some(s) => Some(ActionLabels::start(
            s.dir(),
            tree,
            &workcell,
            s.frames_taken(),
        )?),
        None => None,
    };
    let mut fault_clock = injector.clone().map(FaultClock);
    let mut all: Vec<&mut dyn Observer> = vec![&mut witness];
    all.extend(fault_clock.as_mut().map(|c| c as &mut dyn Observer));
    all.extend(watch.as_mut().map(|w| w as &mut dyn Observer));
    all.extend(labels.as_mut().map(|l| l as &mut dyn Observer));
    for o in observers {
        all.push(o);
    }
    all.extend(recorder.as_mut().map(|r| r as &mut dyn Observer));
    all.extend(progress.as_mut().map(|p| p as &mut dyn Observer));
    let mut fanout = ObserverFanout(all);
    let observer = (!fanout.0.is_empty()).then_some(&mut fanout as &mut dyn Observer);
    let outcome = executor
        .run(tree, clock.as_mut(), observer)
        .map_err(|e| EpisodeError::Clock(e.0))?;
    drop(fanout);
    if let Some(labels) = labels {
        labels.finish()?;
    }
    if let Some(watch) = &mut watch {
        watch.finish(outcome.ticks, outcome.world_time);
    }

    let wall_time_s = backend.opened_at().elapsed().as_secs_f64();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let (metrics, report) = measure_episode(
        backend,
        (&workcell, &clean),
        &arrangements,
        snapshots.as_ref(),
        config.epsilon,
        wall_time_s,
    )?;
    let lost_objects = watch
        .as_ref()
        .map(|w| w.lost().to_vec())
        .unwrap_or_default();
    let faults = match &injector {
        Some(injector) => injector
            .lock()
            .map_err(|_| EpisodeError::Poisoned("the fault injector"))?
            .faults()
            .to_vec(),
        None => Vec::new(),
    };
    let has_faults = !faults.is_empty();
    let parts = EpisodeParts {
        tree_path: options.tree.display().to_string(),
        metrics,
        backend: backend.name().to_string(),
        backend_report: report.extras,
        trace: recorder.map(|r| r.events().to_vec()),
        failing_node: witness.culprit().map(|(t, p)| (t, p.to_string())),
        lost_objects,
        faults,
    };
    let mut result = EpisodeResult::new(tree, &outcome, config, &scene.name, parts);
    if has_faults {
        classify_episode_faults(&mut result, watch.as_ref());
    }
    Ok(result)
}

/// What is measured after the tree ended: the packing (true poses where the backend has
/// them), one final frame per target bin (the volumetric error and the fitted poses), the
/// action counters; the backend's snapshots written and its episode ended. `workcell` is the
/// tree's (fault wrappers included), `clean` the backend's own handles.
fn measure_episode(
    backend: &mut dyn Backend,
    (workcell, clean): (&Workcell, &Workcell),
    arrangements: &[Arrangement],
    snapshots: Option<&Snapshots>,
    epsilon: f64,
    wall_time_s: f64,
) -> Result<(EpisodeMetrics, BackendReport), EpisodeError> {
    let state = packing_state(workcell, arrangements, epsilon)?;
    // One final frame per target bin: the volumetric error and the paper's fitted poses both
    // come from it, taken after the tree ended (nothing the tree saw or decided changes).
    let views = final_views(clean, arrangements)?;
    let volumetric = volumetric_error_of_views(arrangements, &views);
    let tool = workcell.tool_pose().ok();
    let perceived = perceived_metrics(
        &workcell.scene,
        arrangements,
        &views,
        tool.as_ref(),
        epsilon,
    );
    let counters = *workcell
        .counters
        .lock()
        .map_err(|_| EpisodeError::Poisoned("the action counters"))?;
    if let Some(snapshots) = snapshots {
        backend.write_snapshots(snapshots.dir())?;
        snapshots.check()?;
    }
    let report = backend.finish()?;
    let targets = arrangements.iter().map(|a| a.len()).sum();
    let metrics = episode_metrics(
        state.as_ref(),
        perceived,
        targets,
        &volumetric,
        &counters,
        report.world_time_s,
        wall_time_s,
    );
    Ok((metrics, report))
}

/// With `--faults`: the injector, its wrappers installed on the arm and the cameras of
/// `workcell`, told the tree's node paths and types (each fault names the node it hit).
fn start_faults(
    workcell: &mut Workcell,
    backend: &dyn Backend,
    tree: &Tree,
    options: &EpisodeOptions,
) -> Result<Option<SharedInjector>, EpisodeError> {
    let config = &options.workcell;
    if config.faults.is_none() {
        return Ok(None);
    }
    let injector = FaultInjector::shared(config.faults, config.seed, options.rate_hz);
    install_faults(workcell, backend.sim_world().cloned(), &injector);
    {
        let mut guard = injector
            .lock()
            .map_err(|_| EpisodeError::Poisoned("the fault injector"))?;
        guard.set_node_paths(tree.node_paths().map(str::to_string).collect());
        guard.set_node_types(
            tree.node_infos()
                .iter()
                .map(|n| n.type_name.to_string())
                .collect(),
        );
    }
    Ok(Some(injector))
}

/// The executor of `options`: its rate, tick cap and halt flag.
fn executor_for(options: &EpisodeOptions) -> Executor {
    let mut executor = Executor::new().rate_hz(options.rate_hz);
    if let Some(max) = options.max_ticks {
        executor = executor.max_ticks(max);
    }
    if let Some(flag) = &options.halt_flag {
        executor = executor.halt_flag(flag.clone());
    }
    executor
}

/// Each fault's outcome from how the episode ended and where its object rests.
fn classify_episode_faults(result: &mut EpisodeResult, watch: Option<&LostObjectWatch>) {
    let end = EpisodeEnd {
        succeeded: result.succeeded(),
        failure_has_reason: result.failure.is_some(),
        lost_objects: &result.lost_objects,
    };
    // Where each fault's object rests at the end, as the lost-object watch names places.
    let place_now = |i: usize| watch.and_then(|w| w.place_now(i));
    let mut faults = std::mem::take(&mut result.faults);
    let moved_on_after = |tick: u64| watch.is_some_and(|w| w.moved_into_a_bin_after(tick));
    classify_faults(&mut faults, &end, place_now, moved_on_after);
    result.faults = faults;
}

/// Wraps the arm and the cameras of `workcell` in the fault wrappers of `injector`; a slip
/// moves the held object in `world` (the simulated backends').
fn install_faults(workcell: &mut Workcell, world: Option<SharedWorld>, injector: &SharedInjector) {
    workcell.arm = Arc::new(Mutex::new(FaultyArm::new(
        workcell.arm.clone(),
        workcell.suction.clone(),
        workcell.ground_truth.clone(),
        world,
        injector.clone(),
    )));
    for camera in workcell.cameras.values_mut() {
        *camera = Arc::new(Mutex::new(FaultyCamera::new(
            camera.clone(),
            injector.clone(),
        )));
    }
}

/// The tree's resources (the workcell, its scene, the noise level) and root entries.
fn prepare_tree(
    tree: &mut Tree,
    workcell: &Workcell,
    options: &EpisodeOptions,
) -> Result<(), EpisodeError> {
    let config = &options.workcell;
    if config.perception == Perception::Sensed && !config.noise.is_none() {
        // SenseObjects perturbs only the oracle's poses (its `noise` port); camera
        // estimates carry the sensing's own errors.
        tracing::warn!(
            "--noise {} has no effect with --perception sensed: the sensing nodes perturb \
             only oracle poses",
            config.noise.name().unwrap_or("custom")
        );
    }
    let resources = tree.resources_mut();
    resources.insert(workcell.clone());
    resources.insert(workcell.scene.clone());
    resources.insert(config.noise);
    seed_root_entries(tree, &workcell.scene, config)?;
    // An evaluation's parameter overrides replace what was seeded.
    for (key, value) in &options.root_overrides {
        override_root_entry(tree, key, *value)?;
    }
    Ok(())
}

/// Loads `options.tree`, opens the workcell `options` describe (the simulated one of its
/// scene and seed without a workcell file), and runs the episode ([`run_episode`]).
///
/// ```no_run
/// use tightpack::episode::{EpisodeOptions, run_episode_file};
///
/// let result = run_episode_file(&EpisodeOptions::new("trees/v1_full.yaml").seed(3))?;
/// println!("{}", result.to_json()); // status, ticks, world_time_s, blackboard, metrics, ...
/// assert!(result.metrics.placed <= Some(result.metrics.targets));
/// # Ok::<(), tightpack::episode::EpisodeError>(())
/// ```
pub fn run_episode_file(options: &EpisodeOptions) -> Result<EpisodeResult, EpisodeError> {
    let mut tree = load_tree(options)?;
    let mut backend = open_backend(&WorkcellDescription::from_config(&options.workcell)?)?;
    run_episode(&mut tree, backend.as_mut(), options, Vec::new())
}

/// Loads the tree file of `options` (with its `plugins:` and `include:`s) against the built-in
/// registry.
pub fn load_tree(options: &EpisodeOptions) -> Result<Tree, EpisodeError> {
    let registry = crate::builtin_registry();
    let mut loader = TreeLoader::new(&registry);
    for dir in &options.plugin_dirs {
        loader = loader.plugin_dir(dir);
    }
    loader
        .load_file(&options.tree)
        .map_err(|errors| EpisodeError::TreeInvalid {
            diagnostics: errors
                .diagnostics()
                .iter()
                .map(ToString::to_string)
                .collect(),
        })
}
