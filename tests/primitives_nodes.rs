//! The primitives' nodes in a tree, on the simulated workcell: `Pick`, `NextTarget`,
//! `Transfer` and `AdaptivePush` place the ninth bar of a grid (Success, counters), a
//! failing push leaves its failure kind on the blackboard for the tree to branch on, the
//! trees' placement subtree returns a bar it could not place to the source bin, their
//! wrong-face edge topples by the pose seen on the cup, an object picked for a topple it
//! does not need stays on the cup for the placement, and a held bar is let go in place over
//! the bin under it (or kept, above the height a drop may start from).

mod primitives_support;

use primitives_support::{Bench, Noise};
use tightpack_bt::{Blackboard, ScopeId, Status, Tree, TreeLoader};
use tightpack_sim::reference_scene::{reference_scene, soap_bar};
use tightpack_workcell::metrics::adi;
use tightpack_workcell::nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use tightpack_workcell::scene::{Bin, Scene};
use tightpack_workcell::{
    Arrangement, CuboidModel, Face, FaceAxis, ObjectEstimate, PickPoint, PointCloud, Pose,
};

fn scene() -> Scene {
    let mut scene = reference_scene(9);
    if let Some(bin) = scene.bins.iter_mut().find(|b| b.name == "target") {
        bin.inner_size = Vector3::new(0.35, 0.26, 0.10);
    }
    scene
}

const TREE: &str = r#"
main: Main
trees:
  Main:
    Sequence:
      children:
        - Pick: { pick_point: "{pick}", object: "{object}", object_from_tool: "{offset}", reason: "{why}" }
        - NextTarget: { objects: "{placed}", target: "{target}", index: "{slot}" }
        - Transfer: { target: "{target}", object_from_tool: "{offset}", reason: "{why}" }
        - AdaptivePush: { target: "{target}", object_from_tool: "{offset}", CLOUD epsilon: "{epsilon}", reason: "{why}", detail: "{detail}" }
"#;

/// A bar dropped onto the source bin's floor and settled; its index.
fn bar_in_source_bin(bench: &Bench, source: &Bin, model: &CuboidModel) -> usize {
    let start = Translation3::from(source.floor_centre().coords + Vector3::new(0.0, 0.0, 0.016));
    let bar = bench.add(model, &Pose::from_parts(start, UnitQuaternion::identity()));
    bench.settle(0.5);
    bar
}

/// Whether the bench's suction cup holds an object.
fn cup_holds(bench: &Bench) -> bool {
    bench
        .workcell
        .suction
        .lock()
        .expect("suction")
        .is_attached()
}

/// After a second of settling, the cup is empty and bar `bar` lies in `bin`.
fn assert_let_go_in(bench: &Bench, bar: usize, bin: &Bin) {
    bench.settle(1.0);
    assert!(!cup_holds(bench), "the bar is still on the cup");
    let at = Point3::from(bench.pose(bar).translation.vector);
    assert!(
        bin.contains(&at, 0.0),
        "the bar is at {at}, not in bin `{}`",
        bin.name
    );
}

/// The pick point at the centre of the top face of a bar lying flat at `pose`.
fn top_pick_point(pose: &Pose, model: &CuboidModel) -> PickPoint {
    PickPoint {
        position: pose * Point3::new(0.0, 0.0, model.size.z / 2.0),
        normal: Vector3::z(),
        flat_radius: 0.02,
        score: 1.0,
    }
}

fn estimate(index: u32, pose: &Pose) -> ObjectEstimate {
    ObjectEstimate {
        model: "soap".into(),
        segment: index,
        base_from_object: *pose,
        up_face: Face::from_name("+z").unwrap_or(Face::ALL[4]),
        confidence: 1.0,
        mean_z: pose.translation.vector.z,
        pixel_count: 1000,
        cloud: PointCloud::default(),
    }
}

/// Runs the tree for the ninth bar; returns the outcome, the blackboard's `why` and the ADI.
fn run(
    seed: u64,
    epsilon: f64,
    bias: Vector3<f64>,
    camera: bool,
) -> (Status, Option<String>, f64, u32, u32, u32) {
    let scene = scene();
    let model = soap_bar();
    let arrangement = Arrangement::for_target(&scene, &scene.targets[0]).expect("arrangement");
    let target_bin = scene.bin("target").cloned().expect("target bin");
    let source = scene.bin("source").cloned().expect("source bin");
    let bench = Bench::new(scene, seed);
    let mut noise = Noise::new(seed);
    let mut placed = Vec::new();
    for (k, target) in arrangement.targets.iter().take(8).enumerate() {
        // Neighbours a few millimetres off, away from each other.
        let off = Vector3::new(noise.uniform(0.0, 0.004), noise.uniform(0.0, 0.004), 0.0005);
        let pose = Translation3::from(off * (k as f64 / 8.0 + 0.5)) * target;
        bench.add(&model, &pose);
        placed.push(estimate(k as u32, &pose));
    }
    let ninth = bar_in_source_bin(&bench, &source, &model);
    let truth = bench.pose(ninth);
    let seen = Translation3::from(bias) * truth;
    let pick = top_pick_point(&seen, &model);
    let cloud = PointCloud::from_points(bench.cloud(&target_bin, 0.003));

    let registry = tightpack::builtin_registry();
    // With `camera`, AdaptivePush captures the target bin with its simulated SR300.
    let yaml = TREE.replace("CLOUD", if camera { "" } else { "cloud: \"{cloud}\"," });
    let mut tree = TreeLoader::new(&registry)
        .load_str(&yaml, "inline.yaml")
        .expect("the tree loads");
    tree.resources_mut().insert(bench.workcell.clone());
    let bb = tree.blackboard_mut();
    bb.set(ScopeId::ROOT, "pick", pick).expect("pick");
    bb.set(ScopeId::ROOT, "object", estimate(9, &seen))
        .expect("object");
    bb.set(ScopeId::ROOT, "placed", placed).expect("placed");
    bb.set(ScopeId::ROOT, "cloud", cloud).expect("cloud");
    bb.set(ScopeId::ROOT, "epsilon", epsilon).expect("epsilon");
    let outcome = bench.run_tree(&mut tree, 60 * 120);
    let why = tree.blackboard().get::<String>(ScopeId::ROOT, "why").ok();
    let c = *bench.workcell.counters.lock().expect("counters");
    (
        outcome,
        why,
        adi(&model, &bench.pose(ninth), &arrangement.targets[8]),
        c.picks,
        c.pushes,
        c.transfers,
    )
}

#[test]
fn pick_next_target_transfer_and_adaptive_push_place_the_ninth_bar() {
    let (status, why, adi, picks, pushes, transfers) = run(3, 0.0125, Vector3::zeros(), false);
    assert_eq!(status, Status::Success, "why: {why:?}");
    assert!(adi <= 0.005, "ADI {adi}");
    assert_eq!((picks, pushes, transfers), (1, 1, 1));
}

#[test]
fn adaptive_push_plans_on_the_simulated_sr300_capture() {
    // The target bin's cloud from the rendered depth image (noise, dropouts, the held bar and
    // the cup in view) instead of the bench's ideal cloud.
    let (status, why, adi, _, pushes, transfers) = run(3, 0.0125, Vector3::zeros(), true);
    assert_eq!(status, Status::Success, "why: {why:?}");
    assert!(adi <= 0.005, "ADI {adi}");
    assert_eq!((pushes, transfers), (1, 1));
}

#[test]
fn a_pre_push_collision_is_a_failure_named_collision() {
    // The pose estimate is 1 cm off toward free space and ε = 0: the real bar meets a neighbour.
    let bias = Vector3::new(1.0, 1.0, 0.0).normalize() * 0.01;
    let (status, why, _, _, pushes, transfers) = run(3, 0.0, bias, false);
    assert_eq!(status, Status::Failure);
    assert_eq!(why.as_deref(), Some("collision"));
    // The push ran (its descent met the neighbour): an executed push, not a transfer.
    assert_eq!((pushes, transfers), (1, 0));
}

/// A tree that picks the bar (`pick`, `object`) and then runs `step`, one of the trees' subtrees
/// (`trees/subtrees/`), as the pipeline does after its pick.
fn pick_then(step: &str) -> String {
    format!(
        r#"
main: Main
include: [subtrees/topple.yaml, subtrees/place.yaml]
trees:
  Main:
    Sequence:
      children:
        - Pick: {{ pick_point: "{{pick}}", object: "{{object}}", object_from_tool: "{{object_from_tool}}", reason: "{{reason}}" }}
        - {step}
"#
    )
}

/// Runs `yaml` (see [`pick_then`]) on the bench for up to two simulated minutes, with the pick
/// of the bar at `truth` as estimated by `object`, the entries every red edge reads (the model,
/// the source bin's pose) and those `entries` adds; the outcome and the tree.
fn run_after_pick(
    bench: &Bench,
    yaml: &str,
    truth: &Pose,
    object: ObjectEstimate,
    source: &Bin,
    entries: impl FnOnce(&mut Blackboard),
) -> (Status, Tree) {
    let registry = tightpack::builtin_registry();
    // Named as a file of `trees/`, so that its includes resolve.
    let name = concat!(env!("CARGO_MANIFEST_DIR"), "/trees/red_edge_test.yaml");
    let mut tree = TreeLoader::new(&registry)
        .load_str(yaml, name)
        .expect("the tree loads");
    tree.resources_mut().insert(bench.workcell.clone());
    let bb = tree.blackboard_mut();
    bb.set(ScopeId::ROOT, "pick", top_pick_point(truth, &soap_bar()))
        .expect("pick");
    bb.set(ScopeId::ROOT, "object", object).expect("object");
    bb.set(ScopeId::ROOT, "model", "soap".to_string())
        .expect("model");
    bb.set(ScopeId::ROOT, "source_bin_pose", source.base_from_bin)
        .expect("source pose");
    entries(bb);
    let outcome = bench.run_tree(&mut tree, 60 * 120);
    (outcome, tree)
}

/// Eight bars on the first eight targets of the grid (seed 3) and a ninth settled in the
/// source bin.
struct OccupiedGrid {
    bench: Bench,
    arrangement: Arrangement,
    source: Bin,
    target_bin: Bin,
    bar: usize,
    truth: Pose,
}

fn occupied_grid() -> OccupiedGrid {
    let scene = scene();
    let model = soap_bar();
    let arrangement = Arrangement::for_target(&scene, &scene.targets[0]).expect("arrangement");
    let source = scene.bin("source").cloned().expect("source bin");
    let target_bin = scene.bin("target").cloned().expect("target bin");
    let bench = Bench::new(scene, 3);
    for target in arrangement.targets.iter().take(8) {
        bench.add(&model, target);
    }
    let bar = bar_in_source_bin(&bench, &source, &model);
    let truth = bench.pose(bar);
    OccupiedGrid {
        bench,
        arrangement,
        source,
        target_bin,
        bar,
        truth,
    }
}

/// A bar carried to an occupied target finds no room: the subtree fails with the push's
/// reason, and the bar is back in the source bin, off the cup (before this edge the bar stayed
/// on the cup while the next attempt sensed the source bin).
#[test]
fn a_placement_that_finds_no_room_returns_the_bar_to_the_source_bin() {
    let OccupiedGrid {
        bench,
        arrangement,
        source,
        bar,
        truth,
        ..
    } = occupied_grid();
    let yaml = pick_then("SubTree: { tree: PlaceWithPush, _autoremap: true }");
    let (outcome, tree) =
        run_after_pick(&bench, &yaml, &truth, estimate(9, &truth), &source, |bb| {
            // The first target, where a bar already lies.
            bb.set(ScopeId::ROOT, "target", arrangement.targets[0])
                .expect("target");
            bb.set(ScopeId::ROOT, "target_bin", "target".to_string())
                .expect("bin");
            bb.set(ScopeId::ROOT, "push_epsilon", 0.0125).expect("ε");
            bb.set(ScopeId::ROOT, "push_h_fraction", 0.25).expect("h");
        });
    let reason = tree
        .blackboard()
        .get::<String>(ScopeId::ROOT, "reason")
        .ok();
    assert_eq!(outcome, Status::Failure);
    assert_eq!(reason.as_deref(), Some("no_room"));
    assert_let_go_in(&bench, bar, &source);
    let c = *bench.workcell.counters.lock().expect("counters");
    // One push planned, none executed: a plan that found no room moves nothing.
    assert_eq!((c.pushes_planned, c.pushes, c.transfers), (1, 0, 0));
}

/// Regression: a push was counted before it was planned, so a plan that found no pre-push
/// pose counted as a collision-free push (ε = 0 or h = 0 read as 100 % collision-free with no
/// push run). A push whose plan fails moves nothing and counts only as planned; one that runs
/// counts as executed.
#[test]
fn a_push_whose_plan_fails_is_not_executed_and_not_counted_as_a_push() {
    let OccupiedGrid {
        bench,
        arrangement,
        target_bin,
        truth,
        ..
    } = occupied_grid();
    let model = soap_bar();
    // The target bin seen before the transfer, as the trees capture it.
    let cloud = PointCloud::from_points(bench.cloud(&target_bin, 0.003));
    let registry = tightpack::builtin_registry();
    let load = |yaml: &str| {
        let mut tree = TreeLoader::new(&registry)
            .load_str(yaml, "inline.yaml")
            .expect("the tree loads");
        tree.resources_mut().insert(bench.workcell.clone());
        tree
    };
    // Carried over the first target, where a bar already lies.
    let mut carry = load(
        r#"
main: Main
trees:
  Main:
    Sequence:
      children:
        - Pick: { pick_point: "{pick}", object: "{object}", object_from_tool: "{offset}", reason: "{why}" }
        - Transfer: { target: "{target}", object_from_tool: "{offset}", reason: "{why}" }
"#,
    );
    let bb = carry.blackboard_mut();
    bb.set(ScopeId::ROOT, "pick", top_pick_point(&truth, &model))
        .expect("pick");
    bb.set(ScopeId::ROOT, "object", estimate(9, &truth))
        .expect("object");
    bb.set(ScopeId::ROOT, "target", arrangement.targets[0])
        .expect("target");
    assert_eq!(bench.run_tree(&mut carry, 60 * 120), Status::Success);
    let offset: Pose = carry
        .blackboard()
        .get(ScopeId::ROOT, "offset")
        .expect("offset");
    let before = bench.tool();
    let mut push = load(
        r#"
main: Main
trees:
  Main:
    AdaptivePush: { target: "{target}", object_from_tool: "{offset}", cloud: "{cloud}", reason: "{why}" }
"#,
    );
    let bb = push.blackboard_mut();
    bb.set(ScopeId::ROOT, "target", arrangement.targets[0])
        .expect("target");
    bb.set(ScopeId::ROOT, "offset", offset).expect("offset");
    bb.set(ScopeId::ROOT, "cloud", cloud).expect("cloud");
    assert_eq!(bench.run_tree(&mut push, 60 * 120), Status::Failure);
    let why = push.blackboard().get::<String>(ScopeId::ROOT, "why").ok();
    assert_eq!(why.as_deref(), Some("no_room"));
    // Not executed: the arm stands where the transfer left it, the bar still on the cup.
    let moved = (bench.tool().translation.vector - before.translation.vector).norm();
    assert!(moved < 1e-6, "the arm moved {moved} m");
    assert!(cup_holds(&bench));
    let c = *bench.workcell.counters.lock().expect("counters");
    assert_eq!((c.pushes_planned, c.pushes, c.push_collisions), (1, 0, 0));
}

/// The pick's estimate had the bar standing on its narrow side (the y face up, the one the
/// placement needs) while it lay flat; the check on the cup saw the flat face (`held_object`).
/// Toppling tips by what the check saw: it decides a topple, and the bar leaves the cup, tipped
/// or let go over the source bin. (Toppling by the pick's offset found nothing to do and kept
/// the bar on the cup while the next attempt sensed the bin for it.)
#[test]
fn after_a_wrong_face_the_bar_is_toppled_by_the_pose_seen_on_the_cup() {
    let scene = scene();
    let model = soap_bar();
    let source = scene.bin("source").cloned().expect("source bin");
    let bench = Bench::new(scene, 5);
    let bar = bar_in_source_bin(&bench, &source, &model);
    let truth = bench.pose(bar);
    let standing =
        truth * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
    assert_eq!(model.up_face(&standing).axis, FaceAxis::Y);
    // The trees' red edge "picked by the wrong face" (`ToppleHeld`), after the pick.
    let yaml =
        pick_then("ForceFailure: { child: { SubTree: { tree: ToppleHeld, _autoremap: true } } }");
    let (outcome, _) = run_after_pick(
        &bench,
        &yaml,
        &truth,
        estimate(0, &standing),
        &source,
        |bb| {
            // What CheckGraspFace writes when it sees the flat face on the cup.
            bb.set(ScopeId::ROOT, "held_object", estimate(0, &truth))
                .expect("held object");
            bb.set(ScopeId::ROOT, "wrong_face", true)
                .expect("wrong face");
            bb.set(ScopeId::ROOT, "face", FaceAxis::Y).expect("face");
        },
    );
    assert_eq!(outcome, Status::Failure, "the edge ends back in Sensing");
    assert_let_go_in(&bench, bar, &source);
    let c = *bench.workcell.counters.lock().expect("counters");
    // The topple is decided; here no plan is found and the bar is let go over the bin: a
    // topple planned, none executed (it used to count as a topple).
    assert_eq!((c.picks, c.topples_planned, c.topples), (1, 1, 0));
}

/// What `TopplePicked` left: the outcome, `tipped`, whether the cup still holds the bar,
/// where the bar is, and the (picks, topples planned, topples executed) counters.
struct ToppleOutcome {
    outcome: Status,
    tipped: Option<bool>,
    attached: bool,
    at: Point3<f64>,
    counters: (u32, u32, u32),
}

/// Picks a bar lying flat in the source bin and runs `TopplePicked`, the placement needing
/// `face`.
fn topple_chosen(face: FaceAxis, seed: u64) -> ToppleOutcome {
    let scene = scene();
    let model = soap_bar();
    let source = scene.bin("source").cloned().expect("source bin");
    let bench = Bench::new(scene, seed);
    let bar = bar_in_source_bin(&bench, &source, &model);
    let truth = bench.pose(bar);
    // `ToppleChosen` of the trees' red edge "no object shows the target face", after its pick.
    let yaml = pick_then("SubTree: { tree: TopplePicked, _autoremap: true }");
    let (outcome, tree) =
        run_after_pick(&bench, &yaml, &truth, estimate(0, &truth), &source, |bb| {
            bb.set(ScopeId::ROOT, "face", face).expect("face");
        });
    let tipped = tree.blackboard().get::<bool>(ScopeId::ROOT, "tipped").ok();
    bench.settle(1.0);
    let attached = cup_holds(&bench);
    let at = Point3::from(bench.pose(bar).translation.vector);
    let c = *bench.workcell.counters.lock().expect("counters");
    ToppleOutcome {
        outcome,
        tipped,
        attached,
        at,
        counters: (c.picks, c.topples_planned, c.topples),
    }
}

/// Selection sends an object to toppling when none is pickable, the highest first, even one
/// that shows the target face tilted past the alignment threshold (or seems to, under pose
/// noise). On the cup it needs no topple: the subtree succeeds with the bar held by that face,
/// for the grasp check and the placement (it used to fail with the bar on the cup, where the
/// next attempt's sensing of the bin could not find it).
#[test]
fn an_object_picked_for_toppling_that_needs_none_stays_on_the_cup_for_the_placement() {
    let ToppleOutcome {
        outcome,
        tipped,
        attached,
        counters,
        ..
    } = topple_chosen(FaceAxis::Z, 6);
    assert_eq!(outcome, Status::Success);
    assert_eq!(tipped, Some(false));
    assert!(attached, "the bar should be on the cup");
    assert_eq!(counters, (1, 0, 0));
}

/// The same bar for a placement on its narrow face: the topple is needed, planned and either
/// tipped (the subtree fails back to Sensing) or refused (the bar is let go over the bin); the
/// cup is empty and the bar in the source bin either way.
#[test]
fn an_object_picked_for_toppling_leaves_the_cup_whatever_the_topple_does() {
    let source = scene().bin("source").cloned().expect("source bin");
    let ToppleOutcome {
        outcome,
        tipped,
        attached,
        at,
        counters,
    } = topple_chosen(FaceAxis::Y, 6);
    assert_eq!(outcome, Status::Failure, "back to Sensing");
    assert!(!attached, "the bar is still on the cup");
    assert!(source.contains(&at, 0.0), "the bar is at {at}");
    // Planned once; executed only if a plan was found and the arm ran it.
    assert_eq!(counters, (1, 1, u32::from(tipped == Some(true))));
}

/// What a `ReleaseInPlace` after a pick left: the outcome, the tree, the bench, the bar and
/// the source bin it was picked from.
struct InPlaceOutcome {
    outcome: Status,
    tree: Tree,
    bench: Bench,
    bar: usize,
    source: Bin,
}

/// Picks a bar lying flat in the source bin and runs `ReleaseInPlace` with `ports` added to
/// its own (the held offset, `reason`, `detail`).
fn release_in_place_after_pick(ports: &str) -> InPlaceOutcome {
    let scene = scene();
    let model = soap_bar();
    let source = scene.bin("source").cloned().expect("source bin");
    let bench = Bench::new(scene, 5);
    let bar = bar_in_source_bin(&bench, &source, &model);
    let truth = bench.pose(bar);
    let yaml = pick_then(&format!(
        r#"ReleaseInPlace: {{ object_from_tool: "{{object_from_tool}}", {ports}reason: "{{reason}}", detail: "{{detail}}" }}"#
    ));
    let (outcome, tree) =
        run_after_pick(&bench, &yaml, &truth, estimate(0, &truth), &source, |_| {});
    InPlaceOutcome {
        outcome,
        tree,
        bench,
        bar,
        source,
    }
}

/// The last resort of `DropHeld`: the bar just picked hangs over the source bin, and
/// `ReleaseInPlace` lets it go there. It falls back into the bin, the cup is empty, and no
/// transfer is counted (the bar never left the source bin).
#[test]
fn release_in_place_lets_a_held_bar_fall_back_into_the_bin_under_it() {
    let InPlaceOutcome {
        outcome,
        tree,
        bench,
        bar,
        source,
    } = release_in_place_after_pick("");
    let reason = tree
        .blackboard()
        .get::<String>(ScopeId::ROOT, "reason")
        .ok();
    assert_eq!(outcome, Status::Success, "reason: {reason:?}");
    assert_let_go_in(&bench, bar, &source);
    let c = *bench.workcell.counters.lock().expect("counters");
    assert_eq!((c.picks, c.transfers), (1, 0));
}

/// Above the height a drop may start from, `ReleaseInPlace` refuses with `too_high` and the
/// exact sentence, and the bar stays on the cup (nothing is let go where it may bounce out).
#[test]
fn release_in_place_refuses_above_its_height_and_keeps_the_bar() {
    let InPlaceOutcome {
        outcome,
        tree,
        bench,
        ..
    } = release_in_place_after_pick("max_height: 0.01, ");
    assert_eq!(outcome, Status::Failure);
    let bb = tree.blackboard();
    assert_eq!(
        bb.get::<String>(ScopeId::ROOT, "reason").ok().as_deref(),
        Some("too_high")
    );
    let detail = bb
        .get::<String>(ScopeId::ROOT, "detail")
        .expect("the detail is written");
    assert!(
        detail.starts_with("the held object's centre is ")
            && detail.ends_with(" m above bin `source`'s floor, higher than 0.010 m"),
        "{detail}"
    );
    bench.settle(0.5);
    assert!(cup_holds(&bench), "the bar was let go");
}

const V5_TREE: &str = r#"
main: Main
trees:
  Main:
    Sequence:
      children:
        - LocallyGraspablePoint: { cloud: "{source_cloud}", pick_point: "{pick}" }
        - Pick: { pick_point: "{pick}", reason: "{why}" }
        - NextTarget: { target: "{target}" }
        - Transfer: { target: "{target}", reason: "{why}" }
        - DropAbove: { target: "{target}", reason: "{why}" }
"#;

/// Runs `V5_TREE` on `bench` with `source_cloud` for at most `max_ticks` at 60 Hz; returns the
/// outcome and the blackboard's `why` (written by the pick, transfer or drop on a failure).
fn run_v5_tree(
    bench: &Bench,
    source_cloud: PointCloud,
    max_ticks: u64,
) -> (Status, Option<String>) {
    let registry = tightpack::builtin_registry();
    let mut tree = TreeLoader::new(&registry)
        .load_str(V5_TREE, "v5.yaml")
        .expect("the tree loads");
    tree.resources_mut().insert(bench.workcell.clone());
    tree.blackboard_mut()
        .set(ScopeId::ROOT, "source_cloud", source_cloud)
        .expect("cloud");
    let outcome = bench.run_tree(&mut tree, max_ticks);
    let why = tree.blackboard().get::<String>(ScopeId::ROOT, "why").ok();
    (outcome, why)
}

#[test]
fn the_v5_baseline_picks_pose_unaware_and_drops_into_the_target_bin() {
    let scene = scene();
    let model = soap_bar();
    let source = scene.bin("source").cloned().expect("source bin");
    let target_bin = scene.bin("target").cloned().expect("target bin");
    let bench = Bench::new(scene, 11);
    let start = Translation3::from(source.floor_centre().coords + Vector3::new(0.03, -0.02, 0.016));
    let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4);
    let bar = bench.add(&model, &Pose::from_parts(start, yaw));
    bench.settle(0.5);
    let source_cloud = PointCloud::from_points(bench.cloud(&source, 0.003));
    let (status, why) = run_v5_tree(&bench, source_cloud, 60 * 120);
    assert_eq!(status, Status::Success, "why: {why:?}");
    bench.settle(1.0);
    let end = bench.pose(bar);
    assert!(
        target_bin.contains(&Point3::from(end.translation.vector), 0.0),
        "the bar ended at {end:?}"
    );
    let c = *bench.workcell.counters.lock().expect("counters");
    assert_eq!((c.picks, c.failed_picks, c.transfers), (1, 0, 1));
}

/// The bin's floor is flat, horizontal and larger than any object: it is still no graspable
/// point. In an empty bin the node fails with `no_graspable_point` and nothing is picked.
#[test]
fn an_empty_bin_has_no_locally_graspable_point() {
    let scene = scene();
    let source = scene.bin("source").cloned().expect("source bin");
    let bench = Bench::new(scene, 11);
    bench.settle(0.1);
    let floor = PointCloud::from_points(bench.cloud(&source, 0.003));
    assert!(!floor.points.is_empty(), "the floor is in the cloud");
    let (status, why) = run_v5_tree(&bench, floor, 600);
    assert_eq!(status, Status::Failure);
    assert_eq!(why, None, "the Pick never ran");
    let c = *bench.workcell.counters.lock().expect("counters");
    assert_eq!(c.picks, 0);
}

const PLACE_TREE: &str = r#"
main: Main
trees:
  Main:
    Sequence:
      children:
        - Pick: { pick_point: "{pick}", object: "{object}", object_from_tool: "{offset}", reason: "{why}" }
        - Transfer: { target: "{target}", object_from_tool: "{offset}", reason: "{why}" }
        - PLACER
"#;

/// Picks a bar in the source bin and places it at the empty grid's target `slot` with the
/// placement node `placer` (YAML); returns the status, `why` and the ADI.
fn place_alone(placer: &str, slot: usize) -> (Status, Option<String>, f64, u32) {
    place_into(scene(), 0, placer, slot)
}

/// As [`place_alone`] in `scene`, with the first `neighbours` targets already filled.
fn place_into(
    scene: Scene,
    neighbours: usize,
    placer: &str,
    slot: usize,
) -> (Status, Option<String>, f64, u32) {
    let model = soap_bar();
    let arrangement = Arrangement::for_target(&scene, &scene.targets[0]).expect("arrangement");
    let source = scene.bin("source").cloned().expect("source bin");
    let target_bin = scene.bin("target").cloned().expect("target bin");
    let bench = Bench::new(scene, 4);
    for target in arrangement.targets.iter().take(neighbours) {
        bench.add(&model, &(Translation3::new(0.0, 0.0, 0.0005) * target));
    }
    let bar = bar_in_source_bin(&bench, &source, &model);
    let truth = bench.pose(bar);
    let pick = top_pick_point(&truth, &model);
    let cloud = PointCloud::from_points(bench.cloud(&target_bin, 0.003));
    let yaml = PLACE_TREE.replace("PLACER", placer);
    let registry = tightpack::builtin_registry();
    let mut tree = TreeLoader::new(&registry)
        .load_str(&yaml, "place.yaml")
        .expect("the tree loads");
    tree.resources_mut().insert(bench.workcell.clone());
    let bb = tree.blackboard_mut();
    bb.set(ScopeId::ROOT, "pick", pick).expect("pick");
    bb.set(ScopeId::ROOT, "object", estimate(0, &truth))
        .expect("object");
    bb.set(ScopeId::ROOT, "target", arrangement.targets[slot])
        .expect("target");
    bb.set(ScopeId::ROOT, "cloud", cloud).expect("cloud");
    let outcome = bench.run_tree(&mut tree, 60 * 120);
    let why = tree.blackboard().get::<String>(ScopeId::ROOT, "why").ok();
    bench.settle(1.0);
    let transfers = bench.workcell.counters.lock().expect("counters").transfers;
    (
        outcome,
        why,
        adi(&model, &bench.pose(bar), &arrangement.targets[slot]),
        transfers,
    )
}

#[test]
fn release_places_a_bar_at_an_empty_target() {
    let (status, why, adi, transfers) = place_alone(
        r#"Release: { target: "{target}", object_from_tool: "{offset}", reason: "{why}" }"#,
        0,
    );
    assert_eq!(status, Status::Success, "{why:?}");
    assert!(adi <= 0.005, "ADI {adi}");
    assert_eq!(transfers, 1);
}

#[test]
fn constant_push_places_a_bar_from_its_fixed_offset() {
    let (status, why, adi, transfers) = place_alone(
        r#"ConstantPush: { target: "{target}", object_from_tool: "{offset}", offset_x: 0.02, offset_y: 0.02, reason: "{why}" }"#,
        4,
    );
    assert_eq!(status, Status::Success, "{why:?}");
    assert!(adi <= 0.005, "ADI {adi}");
    assert_eq!(transfers, 1);
}

#[test]
fn tight_push_place_fills_the_last_cell_of_a_bin_without_clearance() {
    let mut tight = reference_scene(9);
    if let Some(bin) = tight.bins.iter_mut().find(|b| b.name == "target") {
        bin.inner_size = Vector3::new(0.27, 0.18, 0.08);
        bin.wall_compliance.max_deflection = 0.012;
    }
    let (status, why, adi, transfers) = place_into(
        tight,
        8,
        r#"TightPushPlace: { target: "{target}", object_from_tool: "{offset}", cloud: "{cloud}", reason: "{why}", detail: "{detail}" }"#,
        8,
    );
    assert_eq!(status, Status::Success, "{why:?}");
    assert!(adi <= 0.005, "ADI {adi}");
    assert_eq!(transfers, 1);
}

/// A bar standing on its narrow side along a wall of the default scene's source bin, its side
/// 4 mm from the wall: square to its top face the cup's 20 mm tube lands on the wall's top edge
/// 4 cm above the face and the pick fails (`not_attached`), as it did in V1's piles; `Pick`
/// tilts the cup away from the wall within the seal's tolerance and moves it the 1.5 mm the
/// face leaves, and the bar comes up on the cup.
#[test]
fn a_bar_against_a_wall_is_picked_with_the_cup_tilted_away_from_it() {
    let pick_with = |max_tilt_deg: f64| {
        let scene = Scene::default_embedded();
        let source = scene.bin("source").cloned().expect("source bin");
        let model = soap_bar();
        let bench = Bench::new(scene, 0);
        // Long side along the bin's y, the 60 mm side up, the 30 mm across the wall's normal.
        let standing =
            UnitQuaternion::from_basis_unchecked(&[Vector3::y(), Vector3::z(), Vector3::x()]);
        let half_width = model.size.z / 2.0;
        let in_bin = Pose::from_parts(
            Translation3::new(
                source.inner_size.x / 2.0 - 0.004 - half_width,
                -0.045,
                model.size.y / 2.0 + 0.001,
            ),
            standing,
        );
        let bar = bench.add(&model, &(source.base_from_bin * in_bin));
        bench.settle(0.5);
        let pose = bench.pose(bar);
        let pick = PickPoint {
            position: pose * Point3::new(0.0, model.size.y / 2.0, 0.0),
            normal: Vector3::z(),
            // What sensing measures on this face: 1.5 mm of room around the 12 mm lip.
            flat_radius: 0.0135,
            score: 1.0,
        };
        let registry = tightpack::builtin_registry();
        let yaml = format!(
            "main: Main\ntrees:\n  Main:\n    Sequence:\n      children:\n        - Pick: {{ pick_point: \"{{pick}}\", max_tilt_deg: \"{max_tilt_deg}\", reason: \"{{why}}\" }}\n"
        );
        let mut tree = TreeLoader::new(&registry)
            .load_str(&yaml, "inline.yaml")
            .expect("the tree loads");
        tree.resources_mut().insert(bench.workcell.clone());
        tree.blackboard_mut()
            .set(ScopeId::ROOT, "pick", pick)
            .expect("pick");
        let outcome = bench.run_tree(&mut tree, 60 * 120);
        let why = tree.blackboard().get::<String>(ScopeId::ROOT, "why").ok();
        (outcome, why, cup_holds(&bench))
    };
    assert_eq!(
        pick_with(0.0),
        (Status::Failure, Some("not_attached".to_string()), false)
    );
    let (outcome, why, held) = pick_with(10.0);
    assert_eq!((outcome, held), (Status::Success, true), "{why:?}");
}
