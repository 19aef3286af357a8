//! `ReleaseInPlace`: let go of the held object where the arm is, over a bin.

use tightpack_bt::{BuildError, Input, NodeError, NodeSpec, Port, PortBinder, TickContext};
use tightpack_workcell::BinChoice;
use tightpack_workcell::hardware::Workcell;
use tightpack_workcell::motion_sequence::{
    FailureOutputs, MotionPlan, MotionPrimitive, MotionSequence,
};
use tightpack_workcell::{HeldObjectInputs, Pose};

use crate::{StepSpeeds, check_release_in_place, release_in_place_steps};

/// Turns the vacuum off where the arm is, when the held object hangs over `bin` (the source
/// bin by default) inside its walls by `inset` and at most `max_height` above its floor, and
/// waits for it to fall (the arm stays: the tree's next motion takes it away): the last resort when the object can be carried nowhere (a drop
/// above the pile and the transit there both refused), so that it falls back into the pile
/// instead of being carried home on the cup.
///
/// - **Success**: the object left the cup over the bin (no transfer is counted).
/// - **Failure**: `reason` is `not_over_bin` or `too_high` (nothing happened),
///   `not_attached` (nothing was held), `still_attached` or `hardware`.
/// - **Running**: while the object falls.
///
/// # Halting
/// Nothing to stop (the arm does not move); the vacuum stays as it was switched.
///
/// ```yaml
/// - ReleaseInPlace: { bin: "{source_bin}", object_from_tool: "{object_from_tool}" }
/// ```
pub struct ReleaseInPlace {
    bin: Input<String>,
    held: HeldObjectInputs,
    inset: Input<f64>,
    max_height: Input<f64>,
    failure: FailureOutputs,
}

impl NodeSpec for ReleaseInPlace {
    const NAME: &'static str = "ReleaseInPlace";
    const DESCRIPTION: &'static str =
        "Lets go of the held object where the arm is, when it hangs over the bin";
    fn ports() -> Vec<Port> {
        let [held_object, object_from_tool] = HeldObjectInputs::ports();
        vec![
            Port::input::<String>("bin")
                .optional()
                .description("the bin the object must hang over (default: the source bin)"),
            held_object,
            object_from_tool,
            Port::input::<f64>("inset")
                .default_value("0.02")
                .description("how far inside the walls the object's centre must be, m"),
            Port::input::<f64>("max_height")
                .default_value("0.3")
                .description("highest the object's centre may be above the bin's floor, m"),
            Port::output::<String>("reason").description("why the release failed"),
            Port::output::<String>("detail").description("the failure in a sentence"),
        ]
    }
    fn build(ports: &mut PortBinder<'_>) -> Result<Self, BuildError> {
        Ok(ReleaseInPlace {
            bin: ports.input("bin")?,
            held: HeldObjectInputs::bind(ports)?,
            inset: ports.input("inset")?,
            max_height: ports.input("max_height")?,
            failure: FailureOutputs::bind(ports)?,
        })
    }
}

impl MotionPrimitive for ReleaseInPlace {
    fn failure_outputs(&self) -> &FailureOutputs {
        &self.failure
    }

    fn plan(&mut self, ctx: &mut TickContext<'_>) -> Result<MotionPlan, NodeError> {
        let workcell = Workcell::of(ctx)?;
        let bin = workcell.bin(self.bin.get_optional(ctx)?, BinChoice::Source)?;
        let tool = workcell.tool_pose()?;
        // Without an offset the cup itself is judged (the pose-unaware baseline knows none).
        let object_from_tool = if self.held.is_unset(ctx)? {
            Pose::identity()
        } else {
            self.held.offset(ctx, workcell)?
        };
        if let Err(refusal) = check_release_in_place(
            &bin,
            &tool,
            &object_from_tool,
            self.inset.get(ctx)?,
            self.max_height.get(ctx)?,
        ) {
            return self.failure.fail_plan(ctx, refusal.kind(), refusal);
        }
        let speeds = StepSpeeds::default();
        let steps = release_in_place_steps(&speeds);
        Ok(MotionPlan::Run(MotionSequence::new(steps)))
    }
}
