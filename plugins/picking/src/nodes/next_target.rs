//! `NextTarget`: the next unfilled pose of the target arrangement `Â_goal`.

use tightpack_bt::{
    BuildError, Input, NodeError, NodeSpec, Output, Port, PortBinder, PortDirection, PortType,
    Status, SyncAction, TickContext,
};
use tightpack_workcell::metrics::Adi;
use tightpack_workcell::nalgebra::Point3;
use tightpack_workcell::{Arrangement, ObjectEstimate, PointCloud, Pose};

use super::workcell_access::{optional, pose_type, workcell};

/// A target counts as occupied when this many sensed points stand inside its footprint,
/// shrunk by [`OCCUPIED_INSET`], more than [`OCCUPIED_LIFT`] above its bottom face.
const OCCUPIED_MIN_POINTS: usize = 50;
/// Inset of the footprint: a neighbour's edge leaning over the line is no obstacle, m.
const OCCUPIED_INSET: f64 = 0.012;
/// Height above the target's bottom face below which points are the floor, m.
const OCCUPIED_LIFT: f64 = 0.008;
/// A target is also filled when its top face shows in the sensed points: squares of this side
/// (m) over its footprint shrunk by ε/√2 less one square, at its height within [`COVERED_HEIGHT_TOLERANCE`],
/// at least [`COVERED_FRACTION`] of them seen.
const COVERED_CELL: f64 = 0.005;
/// See [`COVERED_CELL`], metres.
const COVERED_HEIGHT_TOLERANCE: f64 = 0.006;
/// See [`COVERED_CELL`].
const COVERED_FRACTION: f64 = 0.9;

/// Writes the next target pose of the grid packing `Â_goal` of a target bin, in fill order.
///
/// With `objects` (the objects sensed in the target bin) a target counts as filled when some
/// object is within `epsilon` of it (ADI, Eq. 1), so a misplaced object leaves its target open;
/// without, the next target is the one after the transfers counted so far. A target also
/// counts as filled when the objects' points cover its top face (shrunk by about ε/√2) at its height:
/// touching objects segmented as one get a pose estimate far from both. An unfilled target
/// on which the objects' points show something standing (a misplaced object, two touching
/// objects sensed as one) is passed over: a placement there would land on it.
///
/// With `pose_aware` false (the V5 baseline, which does not reason about where objects are)
/// the objects and the cloud are ignored: the next target is the one after the transfers.
///
/// - **Success**: `target` and `index` are written.
/// - **Failure**: every target is filled (`reason` = `full`), every unfilled one is occupied
///   (`reason` = `blocked`), or the arrangement cannot be built (`reason` = `no_arrangement`).
///
/// ```yaml
/// - NextTarget: { target: "{target}", index: "{slot}" }
/// ```
pub struct NextTarget {
    bin: Input<String>,
    objects: Input<Vec<ObjectEstimate>>,
    epsilon: Input<f64>,
    cloud: Input<PointCloud>,
    pose_aware: Input<bool>,
    target: Output<Pose>,
    index: Output<u64>,
    reason: Output<String>,
}

impl NodeSpec for NextTarget {
    const NAME: &'static str = "NextTarget";
    const DESCRIPTION: &'static str = "Writes the next unfilled target pose of the arrangement";
    fn ports() -> Vec<Port> {
        vec![
            Port::input::<String>("bin")
                .optional()
                .description("the target bin (default: the scene's first target's)"),
            Port::new(
                "objects",
                PortDirection::In,
                PortType::opaque::<Vec<ObjectEstimate>>("Vec<ObjectEstimate>"),
            )
            .optional()
            .description("the objects sensed in the target bin"),
            Port::new(
                "cloud",
                PortDirection::In,
                PortType::opaque::<PointCloud>("PointCloud"),
            )
            .optional()
            .description(
                "the target bin's cloud, base frame (default: the sensed objects' points)",
            ),
            Port::input::<bool>("pose_aware").optional().description(
                "read `objects` and `cloud` (default true); false: the target after the \
                     transfers counted so far, whatever lies in the bin (the pose-unaware V5)",
            ),
            Port::input::<f64>("epsilon")
                .default_value("0.01")
                .description("ADI within which an object fills a target, m (Eq. 1)"),
            Port::new("target", PortDirection::Out, pose_type())
                .description("the next target pose"),
            Port::output::<u64>("index").description("its index in fill order"),
            Port::output::<String>("reason").description("`full`, `blocked` or `no_arrangement`"),
        ]
    }
    fn build(ports: &mut PortBinder<'_>) -> Result<Self, BuildError> {
        Ok(NextTarget {
            bin: ports.input("bin")?,
            objects: ports.input_opaque("objects")?,
            epsilon: ports.input("epsilon")?,
            cloud: ports.input_opaque("cloud")?,
            pose_aware: ports.input("pose_aware")?,
            target: ports.output("target")?,
            index: ports.output("index")?,
            reason: ports.output("reason")?,
        })
    }
}

impl SyncAction for NextTarget {
    fn tick(&mut self, ctx: &mut TickContext<'_>) -> Result<Status, NodeError> {
        let workcell = workcell(ctx)?;
        let scene = &workcell.scene;
        let bin = optional(ctx, &self.bin)?;
        let spec = scene
            .targets
            .iter()
            .find(|t| bin.as_ref().is_none_or(|b| &t.bin == b));
        let arrangement = match spec.map(|s| Arrangement::for_target(scene, s)) {
            Some(Ok(a)) => a,
            _ => {
                self.reason.set(ctx, "no_arrangement".to_string())?;
                return Ok(Status::Failure);
            }
        };
        let pose_aware = self.pose_aware.get_if_written(ctx)?.unwrap_or(true);
        let objects = match pose_aware {
            true => optional(ctx, &self.objects)?,
            false => None,
        };
        let next = match objects {
            Some(objects) => {
                let poses: Vec<Pose> = objects
                    .iter()
                    .filter(|o| o.model == arrangement.model.name)
                    .map(|o| o.base_from_object)
                    .collect();
                // The whole bin's cloud when the tree captured one: a segment dropped by
                // sensing's filters (too small, unsure) still shows what stands there.
                let points: Vec<Point3<f64>> = match optional(ctx, &self.cloud)? {
                    Some(cloud) => cloud.points,
                    None => objects
                        .iter()
                        .flat_map(|o| o.cloud.points.iter().copied())
                        .collect(),
                };
                let epsilon = self.epsilon.get(ctx)?;
                let open = arrangement.next_open(
                    &Adi::new(&arrangement.model),
                    &poses,
                    epsilon,
                    |i| {
                        arrangement.is_covered(
                            i,
                            &points,
                            epsilon / std::f64::consts::SQRT_2 - COVERED_CELL,
                            COVERED_HEIGHT_TOLERANCE,
                            COVERED_CELL,
                            COVERED_FRACTION,
                        )
                    },
                    |i| {
                        arrangement.is_occupied(
                            i,
                            &points,
                            OCCUPIED_INSET,
                            OCCUPIED_LIFT,
                            OCCUPIED_MIN_POINTS,
                        )
                    },
                );
                match open {
                    Ok(next) => next,
                    Err(blocked) => {
                        let detail = format!(
                            "every unfilled target ({}) is occupied by an object not within ε of it",
                            blocked
                                .iter()
                                .map(usize::to_string)
                                .collect::<Vec<_>>()
                                .join(", ")
                        );
                        ctx.explain_failure("blocked", &detail);
                        self.reason.set(ctx, "blocked".to_string())?;
                        return Ok(Status::Failure);
                    }
                }
            }
            None => {
                let placed = workcell
                    .counters
                    .lock()
                    .map(|c| c.transfers as usize)
                    .unwrap_or(0);
                arrangement.targets.get(placed).map(|t| (placed, *t))
            }
        };
        match next {
            Some((index, pose)) => {
                self.target.set(ctx, pose)?;
                self.index.set(ctx, index as u64)?;
                Ok(Status::Success)
            }
            None => {
                self.reason.set(ctx, "full".to_string())?;
                Ok(Status::Failure)
            }
        }
    }
}
