//! `AdaptivePush` on the default scene's target camera (the paper's layout: the SR300 beyond
//! the bin, the robot on the other side), for the cells where V1 failed: the cloud must be the
//! one `CaptureBinCloud` takes before `Transfer` brings the arm in, not a capture with the
//! object held over the target (the held bar, the cup and the wrist hide the target's
//! surroundings, and the descent met what the box took for free space).

mod primitives_support;

use primitives_support::Bench;
use tightpack_bt::{ScopeId, Status, TreeLoader};
use tightpack_workcell::metrics::adi;
use tightpack_workcell::nalgebra::{Point3, Translation3, Vector3};
use tightpack_workcell::scene::Scene;
use tightpack_workcell::{Arrangement, Face, ObjectEstimate, PickPoint, PointCloud, Pose};

const TREE: &str = r#"
main: Main
trees:
  Main:
    Sequence:
      children:
        - Pick: { pick_point: "{pick}", object: "{object}", object_from_tool: "{offset}", reason: "{why}" }
        - NextTarget: { objects: "{placed}", target: "{target}", index: "{slot}" }
        CAPTURE
        - Transfer: { target: "{target}", object_from_tool: "{offset}", reason: "{why}" }
        - AdaptivePush: { target: "{target}", object_from_tool: "{offset}", CLOUD reason: "{why}", detail: "{detail}" }
"#;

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

/// Places the first `filled` cells of the default grid, picks a bar from the source bin and
/// pushes it into the next cell; the outcome, the failure's `why` and `detail`, the ADI.
fn place_next(filled: usize, capture_before_transfer: bool) -> (Status, String, f64) {
    let scene = Scene::default_embedded();
    let arrangement = Arrangement::for_target(&scene, &scene.targets[0]).expect("arrangement");
    let model = arrangement.model.clone();
    let source = scene.bin("source").cloned().expect("source bin");
    let bench = Bench::new(scene, 0);
    let mut placed = Vec::new();
    for (k, target) in arrangement.targets.iter().take(filled).enumerate() {
        let pose = Translation3::new(0.0, 0.0, 0.0005) * target;
        bench.add(&model, &pose);
        placed.push(estimate(k as u32, &pose));
    }
    let start = Translation3::from(source.floor_centre().coords + Vector3::new(0.0, 0.0, 0.016));
    let next = bench.add(
        &model,
        &Pose::from_parts(start, source.base_from_bin.rotation),
    );
    bench.settle(0.5);
    let truth = bench.pose(next);
    let pick = PickPoint {
        position: truth * Point3::new(0.0, 0.0, model.size.z / 2.0),
        normal: Vector3::z(),
        flat_radius: 0.02,
        score: 1.0,
    };
    let registry = tightpack::builtin_registry();
    let yaml = if capture_before_transfer {
        TREE.replace(
            "CAPTURE",
            r#"- CaptureBinCloud: { cloud: "{target_cloud}", reason: "{why}" }"#,
        )
        .replace("CLOUD", r#"cloud: "{target_cloud}","#)
    } else {
        TREE.replace("CAPTURE", "").replace("CLOUD", "")
    };
    let mut tree = TreeLoader::new(&registry)
        .load_str(&yaml, "inline.yaml")
        .expect("the tree loads");
    tree.resources_mut().insert(bench.workcell.clone());
    let bb = tree.blackboard_mut();
    bb.set(ScopeId::ROOT, "pick", pick).expect("pick");
    bb.set(ScopeId::ROOT, "object", estimate(9, &truth))
        .expect("object");
    bb.set(ScopeId::ROOT, "placed", placed).expect("placed");
    let outcome = bench.run_tree(&mut tree, 60 * 120);
    let text = |key: &str| {
        tree.blackboard()
            .get::<String>(ScopeId::ROOT, key)
            .unwrap_or_default()
    };
    let why = format!("{}: {}", text("why"), text("detail"));
    (
        outcome,
        why,
        adi(&model, &bench.pose(next), &arrangement.targets[filled]),
    )
}

/// The corner cell 2 (4.5 mm from two walls, its neighbour touching): `AdaptivePush`'s own
/// capture, with the bar held over the target, hides the walls beside it; the walls come
/// from the scene, so the pre-push box stays out of them (V1 seed 0 lowered the bar onto the
/// wall's top edge here).
#[test]
fn a_corner_cell_is_placed_although_the_held_bar_hides_the_walls_beside_it() {
    let (status, why, adi) = place_next(2, false);
    assert_eq!(status, Status::Success, "{why}");
    assert!(adi <= 0.005, "ADI {adi}");
}

/// The centre cell 4 with its neighbour 3 on the robot's side: with the bar held over the
/// target, the wrist hides neighbour 3 from the camera beyond the bin and the descent meets
/// it (V1 seed 0's fifth push); on the capture taken before `Transfer`, the push places it.
#[test]
fn a_push_beside_a_neighbour_the_arm_would_hide_plans_on_the_capture_before_transfer() {
    let (status, why, adi) = place_next(4, true);
    assert_eq!(status, Status::Success, "{why}");
    assert!(adi <= 0.005, "ADI {adi}");
}
