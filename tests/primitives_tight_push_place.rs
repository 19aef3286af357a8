//! Tight push-place (Algorithm 3) in simulation: a bin of exactly the 3 × 3 grid's footprint
//! (27 × 18 cm, compliant walls), eight bars in place, the two beside the last cell leaning into
//! it by a few millimetres. The ninth bar is pushed at the target raised by `H` alongside the
//! walls, pressed into them, lowered and pushed to its target. Acceptance: the bin ends full
//! (nine bars flat, the ninth within 5 mm ADI of its target), where the plain adaptive push
//! finds no room at all.

mod primitives_support;

use primitives_support::{Bench, Noise};
use tightpack_picking::{
    PickMotion, PickParams, StepSpeeds, TransitPlanner, pick_steps, release_tool_pose,
    transfer_steps,
};
use tightpack_pushing::{
    AdaptivePushParams, PushError, PushSpeeds, TightPushPlaceParams, adaptive_push,
    tight_push_place, tight_push_place_steps,
};
use tightpack_sim::reference_scene::{reference_scene, soap_bar};
use tightpack_workcell::metrics::adi;
use tightpack_workcell::motion_sequence::SequenceStatus;
use tightpack_workcell::nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use tightpack_workcell::scene::Scene;
use tightpack_workcell::{Arrangement, FaceAxis, PickPoint, Pose};

/// The reference workcell with a target bin of exactly the grid's footprint, 8 cm walls that
/// give up to 12 mm at the top.
fn tight_scene() -> Scene {
    let mut scene = reference_scene(9);
    if let Some(bin) = scene.bins.iter_mut().find(|b| b.name == "target") {
        bin.inner_size = Vector3::new(0.27, 0.18, 0.08);
        bin.wall_compliance.max_deflection = 0.012;
    }
    scene
}

struct Outcome {
    adi: f64,
    offset: Vector3<f64>,
    leans: (f64, f64),
    flat: usize,
    plain: Result<(), PushError>,
}

fn fill_last_cell(seed: u64) -> Result<Outcome, String> {
    let scene = tight_scene();
    let model = soap_bar();
    let arrangement =
        Arrangement::for_target(&scene, &scene.targets[0]).map_err(|e| e.to_string())?;
    let target_bin = scene.bin("target").cloned().ok_or("no target bin")?;
    let source = scene.bin("source").cloned().ok_or("no source bin")?;
    let bench = Bench::new(scene.clone(), seed);
    let planner = TransitPlanner::new(bench.robot(), &scene);
    let mut noise = Noise::new(seed);
    let lean_7 = noise.uniform(0.001, 0.004);
    let lean_5 = noise.uniform(0.001, 0.004);
    for (k, target) in arrangement.targets.iter().take(8).enumerate() {
        let lean = match k {
            7 => Vector3::new(lean_7, 0.0, 0.0),
            5 => Vector3::new(0.0, lean_5, 0.0),
            _ => Vector3::zeros(),
        };
        bench.add(
            &model,
            &(Translation3::from(lean + Vector3::new(0.0, 0.0, 0.0005)) * target),
        );
    }
    let start = Translation3::from(source.floor_centre().coords + Vector3::new(0.0, 0.0, 0.016));
    let ninth = bench.add(&model, &Pose::from_parts(start, UnitQuaternion::identity()));
    bench.settle(0.5);
    let estimate = bench.pose(ninth);
    let pick = PickPoint {
        position: estimate * Point3::new(0.0, 0.0, model.size.z / 2.0),
        normal: Vector3::z(),
        flat_radius: 0.02,
        score: 1.0,
    };
    let speeds = StepSpeeds::default();
    let motion = PickMotion::new(&pick, 0.0, &PickParams::default());
    match bench.run(pick_steps(&motion, &speeds), 30.0) {
        SequenceStatus::Done => {}
        other => return Err(format!("pick: {other:?}")),
    }
    let object_from_tool = estimate.inverse() * motion.contact;
    let cloud = bench.cloud(&target_bin, 0.003);
    let target_tool = release_tool_pose(
        &model,
        &arrangement.targets[8],
        &object_from_tool,
        &bench.tool(),
        0.0,
    );
    let target = target_tool * object_from_tool.inverse();
    let push = AdaptivePushParams::paper(model.size.z, 0.005);
    let plain = adaptive_push(&cloud, &target, &model, &push).map(|_| ());
    let params = TightPushPlaceParams {
        push,
        container_height: model.size.z + 0.005,
        wall_band: 0.006,
        max_wall_force: None,
    };
    let plan = tight_push_place(&cloud, &target, &model, &target_bin, &params)
        .map_err(|e| format!("plan: {e}"))?;
    let first = plan.high.pre_push * object_from_tool;
    let above = Translation3::new(0.0, 0.0, 0.06) * first;
    let transit_height =
        target_bin.base_from_bin.translation.vector.z + target_bin.inner_size.z + 0.15;
    match bench.run(
        transfer_steps(&planner, &above, transit_height, &speeds),
        60.0,
    ) {
        SequenceStatus::Done => {}
        other => return Err(format!("transfer: {other:?}")),
    }
    match bench.run(
        tight_push_place_steps(&plan, &object_from_tool, 0.06, &PushSpeeds::default()),
        60.0,
    ) {
        SequenceStatus::Done => {}
        other => return Err(format!("tight push-place: {other:?}")),
    }
    bench.settle(1.0);
    let poses: Vec<Pose> = (0..9).map(|k| bench.pose(k)).collect();
    let flat = poses
        .iter()
        .filter(|p| {
            model.up_face(p).axis == FaceAxis::Z && (p.rotation * Vector3::z()).z.abs() > 0.999
        })
        .count();
    Ok(Outcome {
        adi: adi(&model, &poses[ninth], &arrangement.targets[8]),
        offset: poses[ninth].translation.vector - arrangement.targets[8].translation.vector,
        leans: (lean_7, lean_5),
        flat,
        plain,
    })
}

#[test]
fn tight_push_place_fills_a_bin_of_exactly_the_grid_footprint() {
    let seeds = 8u64;
    let mut filled = 0;
    let mut report = Vec::new();
    for seed in 0..seeds {
        match fill_last_cell(seed) {
            Ok(o) => {
                if o.flat == 9 && o.adi <= 0.005 {
                    filled += 1;
                }
                assert!(
                    o.plain.is_err(),
                    "seed {seed}: the plain adaptive push found room"
                );
                report.push(format!(
                    "seed {seed}: ADI {:.2} mm, offset ({:.1}, {:.1}, {:.1}) mm, leans ({:.1}, {:.1}) mm, {} flat, plain push: {:?}",
                    o.adi * 1e3,
                    o.offset.x * 1e3,
                    o.offset.y * 1e3,
                    o.offset.z * 1e3,
                    o.leans.0 * 1e3,
                    o.leans.1 * 1e3,
                    o.flat,
                    o.plain
                ));
            }
            Err(e) => report.push(format!("seed {seed}: {e}")),
        }
    }
    eprintln!(
        "tight push-place: {filled}/{seeds} bins filled\n{}",
        report.join("\n")
    );
    assert!(
        filled as f64 >= 0.9 * seeds as f64,
        "{filled}/{seeds}:\n{}",
        report.join("\n")
    );
}
